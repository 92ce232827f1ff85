// Test support: percept.mocap_probe, a consumer of mocap::MocapFrame registered straight
// into a Runtime's registry (no plugin file). During a run it keeps every frame posted on
// its `input` channel, with the tick it came in, in a list the test holds, so a test can
// compare what two runs published frame for frame and value for value.
//
// The kept frames own their channel names: a MocapFrame's names are a shared_ptr made by
// the producing plugin, whose deleter is that plugin's code, and the list outlives the run
// (and the plugin's library).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "selfsim/mocap/mocap_frame.hpp"
#include "selfsim/registry/registry.hpp"

namespace selfsim::test_support {

// One MocapFrame as a consumer saw it.
struct CapturedFrame {
  std::uint64_t tick = 0;  // the tick it was posted in
  double t = 0.0;          // the frame's own time
  std::string source;
  std::shared_ptr<const std::vector<std::string>> channels;  // the probe's copy, shared while unchanged
  std::vector<double> values;
};

// Keeps MocapFrames as CapturedFrames, copying the channel names only when they change.
class FrameCapture {
 public:
  void add(std::uint64_t tick, const mocap::MocapFrame& frame) {
    if (frame.channels != seen_channels_) {
      seen_channels_ = frame.channels;
      copy_ = std::make_shared<const std::vector<std::string>>(frame.channels ? *frame.channels
                                                                              : std::vector<std::string>{});
    }
    frames_.push_back(CapturedFrame{tick, frame.t, frame.source, copy_, frame.values});
  }
  // Drops the producer's names (call before the producer's plugin may go).
  void forget_producer() { seen_channels_.reset(); }
  [[nodiscard]] const std::vector<CapturedFrame>& frames() const { return frames_; }

 private:
  std::shared_ptr<const std::vector<std::string>> seen_channels_;
  std::shared_ptr<const std::vector<std::string>> copy_;
  std::vector<CapturedFrame> frames_;
};

// Registers percept.mocap_probe (parameter `input`, default "mocap"); every probe made from
// it adds what it receives to `capture`. Its stop() lets go of the producer's names.
inline void register_mocap_probe(Registry& registry, std::shared_ptr<FrameCapture> capture) {
  class MocapProbe final : public Component {
   public:
    MocapProbe(std::string input, std::shared_ptr<FrameCapture> capture)
        : input_(std::move(input)), capture_(std::move(capture)) {}
    void configure(Setup& setup) override { in_ = setup.consume<mocap::MocapFrame>(input_); }
    void tick(TickContext& tick) override {
      for (const auto& frame : in_.events()) capture_->add(tick.index(), frame);
    }
    void stop() override { capture_->forget_producer(); }

   private:
    std::string input_;
    std::shared_ptr<FrameCapture> capture_;
    Subscriber<mocap::MocapFrame> in_;
  };
  TypeInfo info{"percept.mocap_probe",
                "Keeps every MocapFrame posted on its input channel for the test (tests only)",
                std::nullopt,
                {ParamSpec::String("input", "mocap", "Channel of MocapFrame values")},
                [capture](const ComponentArgs& args) -> std::unique_ptr<Component> {
                  return std::make_unique<MocapProbe>(args.params.get_string("input"), capture);
                }};
  registry.commit(PluginInfo{"mocap_probe", "1.0.0", "", "", "", {info.name}}, nullptr, {info});
}

}  // namespace selfsim::test_support
