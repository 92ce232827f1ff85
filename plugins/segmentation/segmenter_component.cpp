// segmenter.pause (stage segment): the person's end effectors (`input`, the body map's
// mapping::OtherEffectors) cut at pauses by a segmentation::PauseSegmenter. Every tick the
// person moves, the ongoing chunk is published and posted on `output` (a
// segmentation::MotionChunk; once more when the pause completes it), and the segmenter's options are shared as a
// declared service named after `output`, so that a matcher following the chunks cuts the
// robot's own movements the same way.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pause_params.hpp"
#include "selfsim/mapping/other_body.hpp"
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/segmentation/pause_segmenter.hpp"

namespace {

namespace seg = selfsim::segmentation;
using selfsim::ComponentArgs;
using selfsim::ParamSpec;

class PauseSegmenterComponent final : public selfsim::Component {
 public:
  static std::vector<ParamSpec> params() {
    auto p = selfsim::segmentation_plugin::pause_params();
    p.push_back(
        ParamSpec::String("input", "human.effectors", "Channel of the person's end effectors (OtherEffectors)"));
    p.push_back(ParamSpec::String("output", "human.motion", "Channel the ongoing and completed chunks go out on"));
    p.push_back(ParamSpec::Int("report_every", 100,
                               "Emit segmentation_dropped for the first rejected sample and then every Nth")
                    .range(1, 1e9));
    return p;
  }

  explicit PauseSegmenterComponent(const ComponentArgs& args)
      : options_(std::make_shared<seg::PauseOptions>(selfsim::segmentation_plugin::pause_options(args.params))),
        segmenter_(*options_),
        input_(args.params.get_string("input")),
        output_(args.params.get_string("output")),
        report_every_(static_cast<std::size_t>(args.params.get_int("report_every"))) {}

  void configure(selfsim::Setup& setup) override {
    in_ = setup.consume<selfsim::mapping::OtherEffectors>(input_);
    out_ = setup.produce<seg::MotionChunk>(output_);
    setup.provide<seg::PauseOptions>(options_, output_);
  }

  void tick(selfsim::TickContext& tick) override {
    bool changed = false;
    for (const auto& e : in_.events()) {
      seg::EffectorSample s;
      s.time = e.time;
      s.points = {e.right_hand, e.left_hand, e.head};
      const auto step = segmenter_.add(s);
      const auto& chunk = segmenter_.chunk();
      switch (step) {
        case seg::SegmentStep::Rejected:
          if (segmenter_.rejected() % report_every_ == 1 || report_every_ == 1) {
            tick.emit("segmentation_dropped", {{"problem", segmenter_.problem()}, {"dropped", segmenter_.rejected()}});
          }
          break;
        case seg::SegmentStep::Started:
          tick.emit("motion_started", {{"chunk", chunk.id}, {"start", chunk.start}});
          changed = true;
          break;
        case seg::SegmentStep::Moving:
          changed = true;
          break;
        case seg::SegmentStep::Paused:
          tick.emit("motion_paused", {{"chunk", chunk.id},
                                      {"start", chunk.start},
                                      {"end", chunk.end},
                                      {"duration", chunk.duration()},
                                      {"samples", chunk.count}});
          // The completed chunk goes out now: the next sample may begin another.
          send(chunk);
          changed = false;
          break;
        case seg::SegmentStep::Still:
          break;
      }
    }
    if (changed) send(segmenter_.chunk());
  }

 private:
  void send(const seg::MotionChunk& chunk) {
    out_.publish(chunk);
    out_.post(chunk);
  }

  std::shared_ptr<seg::PauseOptions> options_;
  seg::PauseSegmenter segmenter_;
  std::string input_, output_;
  std::size_t report_every_;
  selfsim::Subscriber<selfsim::mapping::OtherEffectors> in_;
  selfsim::Publisher<seg::MotionChunk> out_;
};

}  // namespace

SELFSIM_PLUGIN(segmentation, "0.1.0") {
  registrar.add<PauseSegmenterComponent>("segmenter.pause",
                                         "The person's end effectors cut into motion chunks at pauses (thesis 3.2.4)");
}
