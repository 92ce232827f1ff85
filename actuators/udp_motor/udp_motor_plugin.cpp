// The udp_motor plugin: actuator.udp_motor, the real-hardware motor path over UDP.
#include "selfsim/plugin/plugin.hpp"
#include "udp_motor_driver.hpp"

SELFSIM_PLUGIN(udp_motor, "1.0.0") {
  using selfsim::actuators::UdpMotorDriver;
  registrar.add<UdpMotorDriver>(
      "actuator.udp_motor",
      "Sends guarded joint commands to a motor controller over UDP, upsampled within the checked segments");
}
