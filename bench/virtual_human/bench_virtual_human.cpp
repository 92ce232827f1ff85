// The virtual human's cost per tick (issue 6: under 50 microseconds): the performer's step
// (the scenario, minimum-jerk hand path, the arm's inverse kinematics and the body's
// forward kinematics), the suit's distorted noisy reading, and the face tracker's points.
// Reported per tick at 100 Hz over a long run of the button scenario, and while imitating a
// moving robot.
#include <benchmark/benchmark.h>

#include "performer.hpp"
#include "suit.hpp"

namespace {

namespace vh = selfsim::virtual_human;

std::map<std::string, vh::ObjectTarget> buttons() {
  return {{"green", {{0.36, -0.30, 0.03}, 0.025}},
          {"blue", {{0.34, -0.17, 0.03}, 0.025}},
          {"red", {{0.27, -0.06, 0.03}, 0.025}}};
}

vh::Scenario scenario(const std::string& steps) {
  return vh::Scenario::parse("repeat: 1000\nsteps:\n" + steps, "bench.yaml", ".");
}

void BM_VirtualHumanTick(benchmark::State& state) {
  const vh::Body body{vh::BodyProportions{}};
  vh::Performer performer(body,
                          scenario("  - {press: red}\n  - {press: blue, slip: 0.05}\n  - {press: green}\n"
                                   "  - {wave: 3}\n  - {point: blue}\n  - {press_air: [0.55, 0.05, 0.10]}\n"),
                          vh::PerformerOptions{}, buttons(), {}, 7);
  vh::Suit suit(body.channel_names(), vh::SuitOptions{}, 7);
  std::vector<double> reading;
  const Eigen::VectorXd no_robot;
  double t = 0.0;
  for (auto _ : state) {
    performer.step(t, no_robot);
    suit.read(performer.values(), reading);
    benchmark::DoNotOptimize(reading.data());
    t += 0.01;
  }
  state.SetLabel("press, slip, wave, point, press_air; " + std::to_string(t) + " s simulated");
}
BENCHMARK(BM_VirtualHumanTick);

void BM_VirtualHumanImitating(benchmark::State& state) {
  const vh::Body body{vh::BodyProportions{}};
  vh::PerformerOptions options;
  std::vector<std::string> joints = {"right_shoulder_pitch", "right_elbow", "torso_pitch", "neck_yaw"};
  options.imitation = {{"right_shoulder_pitch", "right_shoulder.Xrotation", -57.3, 0.0, "right_arm"},
                       {"right_elbow", "right_elbow.Xrotation", -57.3, 0.0, "right_arm"},
                       {"torso_pitch", "hips.Xrotation", 57.3, 0.0, "torso"},
                       {"neck_yaw", "neck.Yrotation", 57.3, 0.0, "head"}};
  vh::Performer performer(body, scenario("  - {imitate: 1000000, distraction_rate: 0.1}\n"), options, buttons(), joints,
                          7);
  vh::Suit suit(body.channel_names(), vh::SuitOptions{}, 7);
  std::vector<double> reading;
  Eigen::VectorXd robot = Eigen::VectorXd::Zero(4);
  double t = 0.0;
  for (auto _ : state) {
    robot[0] = 0.5 * std::sin(t);
    robot[1] = 0.8 + 0.4 * std::sin(1.3 * t);
    performer.step(t, robot);
    suit.read(performer.values(), reading);
    benchmark::DoNotOptimize(reading.data());
    t += 0.01;
  }
}
BENCHMARK(BM_VirtualHumanImitating);

void BM_FaceFrame(benchmark::State& state) {
  const vh::Body body{vh::BodyProportions{}};
  vh::Performer performer(body, scenario("  - {face: smile, seconds: 2}\n  - {face: surprise, seconds: 2}\n"),
                          vh::PerformerOptions{}, buttons(), {}, 7);
  double t = 0.0;
  for (auto _ : state) {
    performer.step(t, Eigen::VectorXd());
    auto frame = performer.face(t, "bench");
    benchmark::DoNotOptimize(frame.points.data());
    t += 0.01;
  }
}
BENCHMARK(BM_FaceFrame);

}  // namespace

BENCHMARK_MAIN();
