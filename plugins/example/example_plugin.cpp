// The example plugin: three small components that show how a plugin is written and
// exercise the core (bus, events, parameters, stages, motor-path isolation). The demo
// config (configs/demo.yaml) wires them together.
#include <cmath>
#include <random>

#include "selfsim/plugin/plugin.hpp"

namespace {

using selfsim::ComponentArgs;
using selfsim::ParamSpec;

// sensor.example_sine: a noisy sine wave on a bus channel.
class SineSensor final : public selfsim::Component {
 public:
  static std::vector<ParamSpec> params() {
    return {ParamSpec::String("channel", "signal", "Bus channel to publish the value on"),
            ParamSpec::Double("hz", 0.5, "Frequency in hertz").range(0.0, 1000.0),
            ParamSpec::Double("amplitude", 1.0, "Peak value").at_least(0.0),
            ParamSpec::Double("noise", 0.02, "Standard deviation of Gaussian noise").at_least(0.0)};
  }

  explicit SineSensor(const ComponentArgs& args)
      : channel_(args.params.get_string("channel")),
        hz_(args.params.get_double("hz")),
        amplitude_(args.params.get_double("amplitude")),
        noise_(0.0, args.params.get_double("noise")),
        rng_(args.seed) {}

  void configure(selfsim::Setup& setup) override { out_ = setup.produce<double>(channel_); }

  void tick(selfsim::TickContext& tick) override {
    const double value = amplitude_ * std::sin(2.0 * M_PI * hz_ * tick.t()) + noise_(rng_);
    out_.publish(value);
  }

 private:
  std::string channel_;
  double hz_;
  double amplitude_;
  std::normal_distribution<double> noise_;
  std::mt19937_64 rng_;
  selfsim::Publisher<double> out_;
};

// percept.example_threshold: an event each time a signal crosses a level (with hysteresis).
class ThresholdPercept final : public selfsim::Component {
 public:
  static std::vector<ParamSpec> params() {
    return {
        ParamSpec::String("channel", "signal", "Bus channel to watch; publishes CHANNEL.crossings"),
        ParamSpec::Double("level", 0.5, "The level"),
        ParamSpec::Double("hysteresis", 0.05, "Half-width of the band that must be left to cross again").at_least(0.0)};
  }

  explicit ThresholdPercept(const ComponentArgs& args)
      : channel_(args.params.get_string("channel")),
        level_(args.params.get_double("level")),
        hysteresis_(args.params.get_double("hysteresis")) {}

  void configure(selfsim::Setup& setup) override {
    in_ = setup.consume<double>(channel_);
    crossings_ = setup.produce<int>(channel_ + ".crossings");
  }

  void tick(selfsim::TickContext& tick) override {
    const double* value = in_.latest();
    if (!value) return;
    if (!above_ && *value > level_ + hysteresis_) {
      above_ = true;
      ++count_;
      tick.emit("threshold_crossed", {{"direction", "up"}, {"value", *value}, {"count", count_}});
    } else if (above_ && *value < level_ - hysteresis_) {
      above_ = false;
      tick.emit("threshold_crossed", {{"direction", "down"}, {"value", *value}, {"count", count_}});
    }
    crossings_.publish(count_);
  }

 private:
  std::string channel_;
  double level_;
  double hysteresis_;
  bool above_ = false;
  int count_ = 0;
  selfsim::Subscriber<double> in_;
  selfsim::Publisher<int> crossings_;
};

// actuator.example_counter_display: a motor-path stand-in that "shows" the crossing count,
// and can be told to fail at a given time to demonstrate isolation and holding the pose.
class CounterDisplay final : public selfsim::Component {
 public:
  static std::vector<ParamSpec> params() {
    return {ParamSpec::String("channel", "signal.crossings", "Bus channel with the count"),
            ParamSpec::Double("fail_at_s", -1.0, "Throw from tick() at this run time (negative: never)")};
  }

  explicit CounterDisplay(const ComponentArgs& args)
      : channel_(args.params.get_string("channel")), fail_at_s_(args.params.get_double("fail_at_s")) {}

  void configure(selfsim::Setup& setup) override { in_ = setup.consume<int>(channel_); }

  void tick(selfsim::TickContext& tick) override {
    if (fail_at_s_ >= 0.0 && tick.t() >= fail_at_s_) throw std::runtime_error("simulated driver fault");
    if (const int* count = in_.latest(); count && *count != shown_) {
      shown_ = *count;
      tick.emit("display", {{"count", shown_}});
    }
  }

  void hold_last_safe_pose() override { holding_ = true; }

 private:
  std::string channel_;
  double fail_at_s_;
  int shown_ = 0;
  bool holding_ = false;
  selfsim::Subscriber<int> in_;
};

}  // namespace

SELFSIM_PLUGIN(example, "1.0.0") {
  registrar.add<SineSensor>("sensor.example_sine", "A noisy sine wave published on a bus channel");
  registrar.add<ThresholdPercept>("percept.example_threshold", "Emits threshold_crossed when a signal crosses a level");
  registrar.add<CounterDisplay>("actuator.example_counter_display",
                                "Shows a crossing count; can simulate a driver fault");
}
