// The bvh plugin: sensor.bvh_file and sensor.bvh_stream.
#include "bvh_sensors.hpp"
#include "selfsim/plugin/plugin.hpp"

SELFSIM_PLUGIN(bvh, "1.0.0") {
  using selfsim::sensors::BvhFileSensor;
  using selfsim::sensors::BvhStreamSensor;
  registrar.add<BvhFileSensor>("sensor.bvh_file", "Plays a BVH motion-capture file as suit readings");
  registrar.add<BvhStreamSensor>("sensor.bvh_stream",
                                 "Reads BVH frames over TCP (header, then one frame per line) as suit readings");
}
