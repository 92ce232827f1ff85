// The smallest useful plugin: says its greeting once.
#include "selfsim/plugin/plugin.hpp"

namespace {
class Hello final : public selfsim::Component {
 public:
  explicit Hello(const selfsim::ComponentArgs& args) : greeting_(args.params.get_string("greeting")) {}
  void tick(selfsim::TickContext& tick) override {
    if (tick.index() == 0) tick.emit("greeted", {{"greeting", greeting_}});
  }

 private:
  std::string greeting_;
};
}  // namespace

SELFSIM_PLUGIN(hello, "0.3.0") {
  registrar.add<Hello>("sensor.hello_world", "Greets once",
                       {selfsim::ParamSpec::String("greeting", "hello", "What to say")});
}
