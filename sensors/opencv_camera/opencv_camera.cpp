// sensor.opencv_camera: a real camera (a device number) or a video file through
// cv::VideoCapture, one frame every rate_divisor-th tick, published as a CameraFrame for
// percept.vision. The calibration file gives the image size the frames must have; a
// frame of another size or type is dropped and counted (camera_frame_rejected).
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "selfsim/perception_system/camera_frame.hpp"
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/vision/calibration.hpp"
#include "selfsim/vision/vision_chain.hpp"

namespace {

namespace ps = selfsim::perception_system;
namespace vision = selfsim::vision;
using selfsim::ComponentArgs;
using selfsim::ParamSpec;

class OpenCvCamera final : public selfsim::Component {
 public:
  static std::vector<ParamSpec> params() {
    return {ParamSpec::Path("calibration", "", "The camera's calibration (OpenCV YAML, see plugins/vision/README.md)")
                .required(),
            ParamSpec::Int("device", -1, "Camera device number (e.g. 0 for /dev/video0); -1: read 'file'").at_least(-1),
            ParamSpec::Path("file", "", "A video file to read instead of a device"),
            ParamSpec::Bool("loop", false, "Video file: start again at the end (otherwise camera_ended, then nothing)"),
            ParamSpec::String("channel", "camera.image", "Channel to publish each CameraFrame on"),
            ParamSpec::Int("rate_divisor", 1, "Read a frame every Nth tick").range(1, 1e6)};
  }

  explicit OpenCvCamera(const ComponentArgs& args)
      : name_(args.name),
        device_(args.params.get_int("device")),
        file_(args.params.get_string("file")),
        loop_(args.params.get_bool("loop")),
        channel_(args.params.get_string("channel")),
        rate_divisor_(static_cast<std::uint64_t>(args.params.get_int("rate_divisor"))),
        calibration_(vision::load_calibration(args.params.get_string("calibration"))) {
    if ((device_ >= 0) == !file_.empty()) {
      throw selfsim::Error("sensor.opencv_camera '" + name_ +
                           "': give either 'device' (a camera number) or 'file' (a video), not both or neither");
    }
  }

  void configure(selfsim::Setup& setup) override { out_ = setup.produce<ps::CameraFrame>(channel_); }

  void start() override {
    bool opened = false;
    try {
      // Named backends: FFmpeg for files, V4L2 for devices. Left to choose, OpenCV also
      // probes GStreamer, image sequences and FireWire, which print errors of their own and
      // leak (GStreamer's plugins, libusb) when the source cannot be opened.
      opened =
          file_.empty() ? capture_.open(static_cast<int>(device_), cv::CAP_V4L2) : capture_.open(file_, cv::CAP_FFMPEG);
    } catch (const cv::Exception&) {
      opened = false;
    }
    if (!opened || !capture_.isOpened()) throw selfsim::Error(source() + " cannot be opened" + hint());
  }

  void tick(selfsim::TickContext& tick) override {
    if (ended_ || tick.index() % rate_divisor_ != 0) return;
    if (!capture_.read(image_) || image_.empty()) {
      if (loop_ && !file_.empty() && capture_.set(cv::CAP_PROP_POS_FRAMES, 0) && capture_.read(image_) &&
          !image_.empty()) {
        // rewound: fall through with the first frame
      } else {
        ended_ = true;
        tick.emit("camera_ended",
                  {{"camera", name_}, {"frames", frames_}, {"reason", source() + " has no more frames"}});
        return;
      }
    }
    if (image_.type() != CV_8UC3 || image_.cols != calibration_.width || image_.rows != calibration_.height) {
      ++rejected_;
      tick.emit("camera_frame_rejected",
                {{"camera", name_},
                 {"reason", source() + " gave a " + std::to_string(image_.cols) + "x" + std::to_string(image_.rows) +
                                " frame with " + std::to_string(image_.channels()) + " channels; the calibration '" +
                                calibration_.source + "' is " + std::to_string(calibration_.width) + "x" +
                                std::to_string(calibration_.height) + " BGR"},
                 {"rejected", rejected_}});
      return;
    }
    ++frames_;
    out_.publish(vision::to_frame(image_, tick.t(), name_));
  }

  void stop() override { capture_.release(); }

 private:
  std::string source() const {
    return "sensor.opencv_camera '" + name_ +
           "': " + (file_.empty() ? "camera device " + std::to_string(device_) : "video file '" + file_ + "'");
  }
  std::string hint() const {
    if (file_.empty()) return " (is it connected, and is /dev/video" + std::to_string(device_) + " readable?)";
    if (!std::filesystem::exists(file_)) return " (it does not exist)";
    return " (not a video OpenCV can decode)";
  }

  std::string name_;
  std::int64_t device_;
  std::string file_;
  bool loop_;
  std::string channel_;
  std::uint64_t rate_divisor_;
  vision::Calibration calibration_;
  cv::VideoCapture capture_;
  cv::Mat image_;
  selfsim::Publisher<ps::CameraFrame> out_;
  bool ended_ = false;
  std::uint64_t frames_ = 0;
  std::uint64_t rejected_ = 0;
};

}  // namespace

SELFSIM_PLUGIN(opencv_camera, "0.1.0") {
  registrar.add<OpenCvCamera>(
      "sensor.opencv_camera",
      "A camera device or a video file through cv::VideoCapture, as CameraFrame values for percept.vision");
}
