// The vision chain per 640x480 frame of the button scene (target: under 5 ms), and the
// overhead renderer per frame, on one core (OpenCV's own threads off).
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "../../tests/support/button_scene.hpp"
#include "selfsim/vision/overhead_renderer.hpp"
#include "selfsim/vision/vision_chain.hpp"

namespace {

using namespace selfsim;
namespace scene = selfsim::test_support::scene;

void BM_VisionChainPerFrame(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto calibration = vision::load_calibration(scene::calibration_path());
  vision::OverheadRenderer renderer(calibration, {3.0, std::nullopt}, 1);
  cv::Mat image;
  renderer.render(scene::state(), scene::obstacles(), image);
  vision::VisionChain chain(calibration, {});
  std::size_t found = 0;
  for (auto _ : state) {
    auto result = chain.process(image, 0.0, "camera");
    found = result.percepts.size();
    benchmark::DoNotOptimize(result);
  }
  state.counters["percepts"] = static_cast<double>(found);
}
BENCHMARK(BM_VisionChainPerFrame)->Unit(benchmark::kMillisecond);

void BM_RenderPerFrame(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto calibration = vision::load_calibration(scene::calibration_path());
  vision::OverheadRenderer renderer(calibration, {state.range(0) ? 3.0 : 0.0, std::nullopt}, 1);
  const auto world = scene::state();
  const auto obstacles = scene::obstacles();
  cv::Mat image;
  for (auto _ : state) {
    renderer.render(world, obstacles, image);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_RenderPerFrame)->Arg(0)->Arg(1)->ArgName("noise")->Unit(benchmark::kMillisecond);

// The chain's stages on the same frame, to see where the time goes.
void BM_Stage(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto calibration = vision::load_calibration(scene::calibration_path());
  vision::OverheadRenderer renderer(calibration, {3.0, std::nullopt}, 1);
  cv::Mat image, hsv, mask, labels, stats, centroids;
  renderer.render(scene::state(), scene::obstacles(), image);
  cv::cvtColor(image, hsv, cv::COLOR_BGR2HSV);
  cv::inRange(hsv, cv::Scalar(97, 153, 64), cv::Scalar(120, 255, 255), mask);
  for (auto _ : state) {
    switch (state.range(0)) {
      case 0:
        cv::cvtColor(image, hsv, cv::COLOR_BGR2HSV);
        break;
      case 1:
        cv::inRange(hsv, cv::Scalar(97, 153, 64), cv::Scalar(120, 255, 255), mask);
        break;
      default:
        cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
        break;
    }
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Stage)->Arg(0)->Arg(1)->Arg(2)->ArgName("cvtColor_inRange_components")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
