// A plugin built only for bench_core's load benchmark: the same source is compiled
// 20 times (bench/core/CMakeLists.txt), each time with -DBENCH_PLUGIN_NAME=bench_N, into
// ${CMAKE_BINARY_DIR}/bench_plugins/selfsim_bench_N.so. Each copy registers three types
// (sensor./percept./actuator.bench_N_...) with a few parameters, the size of a small
// real plugin, so that the load benchmark measures dlopen + manifest check + register +
// commit for distinct plugins the registry accepts side by side.
#include "selfsim/plugin/plugin.hpp"

#ifndef BENCH_PLUGIN_NAME
#error "define BENCH_PLUGIN_NAME (a bare identifier such as bench_3)"
#endif

#define BENCH_STRINGIFY_(x) #x
#define BENCH_STRINGIFY(x) BENCH_STRINGIFY_(x)
#define BENCH_PLUGIN_NAME_STRING BENCH_STRINGIFY(BENCH_PLUGIN_NAME)
// SELFSIM_PLUGIN pastes NAME into identifiers; expanding it through a second macro makes
// BENCH_PLUGIN_NAME be replaced by its value (bench_3) before the paste.
#define BENCH_DECLARE_PLUGIN(NAME, VERSION) SELFSIM_PLUGIN(NAME, VERSION)

namespace {

using selfsim::ComponentArgs;
using selfsim::ParamSpec;

std::string type_name(const char* role, const char* what) {
  return std::string(role) + "." BENCH_PLUGIN_NAME_STRING "_" + what;
}

// Never ticked by the benchmark; present so each type has a real factory.
class Source final : public selfsim::Component {
 public:
  explicit Source(const ComponentArgs& args) : rate_(args.params.get_double("rate_hz")) {}
  void tick(selfsim::TickContext& /*tick*/) override { value_ += rate_; }

 private:
  double rate_;
  double value_ = 0.0;
};

class Filter final : public selfsim::Component {
 public:
  explicit Filter(const ComponentArgs& args) : gain_(args.params.get_double("gain")) {}
  void tick(selfsim::TickContext& /*tick*/) override { state_ *= gain_; }

 private:
  double gain_;
  double state_ = 1.0;
};

class Sink final : public selfsim::Component {
 public:
  explicit Sink(const ComponentArgs& /*args*/) {}
  void tick(selfsim::TickContext& /*tick*/) override { ++ticks_; }

 private:
  long ticks_ = 0;
};

}  // namespace

BENCH_DECLARE_PLUGIN(BENCH_PLUGIN_NAME, "1.0.0") {
  registrar.add<Source>(
      type_name("sensor", "source"), "Benchmark source (never run)",
      {ParamSpec::String("channel", "bench.signal", "Bus channel"),
       ParamSpec::Double("rate_hz", 100.0, "Rate").range(0.0, 10000.0), ParamSpec::Int("seed", 7, "Seed")});
  registrar.add<Filter>(
      type_name("percept", "filter"), "Benchmark filter (never run)",
      {ParamSpec::String("input", "bench.signal", "Bus channel to read"),
       ParamSpec::Double("gain", 0.5, "Gain").range(0.0, 1.0), ParamSpec::Bool("enabled", true, "Whether it filters"),
       ParamSpec::String("mode", "low", "Filter mode").one_of({"low", "high", "band"})});
  registrar.add<Sink>(type_name("actuator", "sink"), "Benchmark sink (never run)",
                      {ParamSpec::String("input", "bench.filtered", "Bus channel to read"),
                       ParamSpec::Double("limit", 1.0, "Limit").at_least(0.0)});
}
