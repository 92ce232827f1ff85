// percept.video_recorder (tests only): writes every new CameraFrame on its input channel
// to a video file with cv::VideoWriter (MJPG), so a run can be played back through
// sensor.opencv_camera.
#include <opencv2/videoio.hpp>

#include "selfsim/perception_system/camera_frame.hpp"
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/vision/vision_chain.hpp"

namespace {

namespace ps = selfsim::perception_system;

class VideoRecorder final : public selfsim::Component {
 public:
  explicit VideoRecorder(const selfsim::ComponentArgs& args)
      : input_(args.params.get_string("input")),
        file_(args.params.get_string("file")),
        fps_(args.params.get_double("fps")) {}

  void configure(selfsim::Setup& setup) override { in_ = setup.consume<ps::CameraFrame>(input_); }

  void tick(selfsim::TickContext& tick) override {
    if (!in_.has_value() || in_.version() == seen_) return;
    seen_ = in_.version();
    const ps::CameraFrame& frame = *in_.latest();
    if (!writer_.isOpened()) {
      writer_.open(file_, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps_, cv::Size(frame.width, frame.height));
      if (!writer_.isOpened()) throw selfsim::Error("percept.video_recorder: cannot write '" + file_ + "'");
    }
    writer_.write(selfsim::vision::as_mat(frame));
    tick.emit("frame_recorded", {{"frames", ++frames_}});
  }

  void stop() override { writer_.release(); }

 private:
  std::string input_;
  std::string file_;
  double fps_;
  selfsim::Subscriber<ps::CameraFrame> in_;
  cv::VideoWriter writer_;
  std::uint64_t seen_ = 0;
  std::uint64_t frames_ = 0;
};

}  // namespace

SELFSIM_PLUGIN(camera_recorder, "0.1.0") {
  registrar.add<VideoRecorder>(
      "percept.video_recorder", "Writes CameraFrame values to a video file (tests)",
      {selfsim::ParamSpec::String("input", "camera.image", "Channel of CameraFrame values"),
       selfsim::ParamSpec::Path("file", "", "The video file to write").required(),
       selfsim::ParamSpec::Double("fps", 10.0, "Frame rate written in the file").at_least(0.1)});
}
