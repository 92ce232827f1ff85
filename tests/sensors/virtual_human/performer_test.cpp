// The virtual human's performer, stepped at 100 Hz on the buttons of worlds/buttons.yaml:
// the hand is still in the pauses around each motion (where a segmenter cuts) and moves in
// bell-shaped minimum-jerk segments; a press pushes the cap down by press_depth, a slip
// only touches it and slides off, a press in the air stops above nothing; motions are
// announced in started/ended pairs; timing is reproducible from the seed and varies
// between repetitions; imitation follows only the robot's moving zone after the reaction
// delay, with distractions that imitate nothing; and unreachable targets are refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "performer.hpp"
#include "selfsim/config/yaml_reader.hpp"
#include "selfsim/util/error.hpp"

using namespace selfsim;
using namespace selfsim::virtual_human;
using ::testing::HasSubstr;

namespace {

constexpr double kDt = 0.01;  // 100 Hz

// The three buttons of worlds/buttons.yaml: caps' tops 3 cm above the table, radius 2.5 cm.
std::map<std::string, ObjectTarget> buttons() {
  return {{"green", ObjectTarget{{0.36, -0.30, 0.03}, 0.025}},
          {"blue", ObjectTarget{{0.34, -0.17, 0.03}, 0.025}},
          {"red", ObjectTarget{{0.27, -0.06, 0.03}, 0.025}}};
}

Scenario scenario(const std::string& text) { return Scenario::parse(text, "test.yaml", "."); }

struct Sample {
  double t = 0;
  world::HumanTruth truth;
  std::vector<double> values;
  HandPose hand;
};

struct TickEvent {
  std::size_t tick = 0;
  PerformerEvent event;
};

struct Recording {
  std::vector<Sample> samples;
  std::vector<TickEvent> events;
  std::size_t finished_at = 0;  // the first tick at which finished() was true (0: never)
};

using RobotFeed = std::function<Eigen::VectorXd(double)>;

// Steps until the scenario is over (and `after` seconds more) or `max_t`.
Recording play(Performer& performer, double max_t, const RobotFeed& robot = {}, double after = 1.0) {
  Recording run;
  double end = max_t;
  for (std::size_t k = 0;; ++k) {
    const double t = static_cast<double>(k) * kDt;
    if (t > end) break;
    performer.step(t, robot ? robot(t) : Eigen::VectorXd());
    for (auto& e : performer.take_events()) run.events.push_back({k, std::move(e)});
    run.samples.push_back({t, performer.truth(), performer.values(), performer.segments().right_hand});
    if (performer.finished() && run.finished_at == 0) {
      run.finished_at = k;
      end = std::min(max_t, t + after);
    }
  }
  return run;
}

Performer press_performer(const std::string& text, std::uint64_t seed = 3) {
  return Performer(Body{BodyProportions{}}, scenario(text), PerformerOptions{}, buttons(), {}, seed);
}

// The hand's speed (m/s) from tick k-1 to tick k (0 at the first tick).
std::vector<double> speeds(const Recording& run) {
  std::vector<double> v(run.samples.size(), 0.0);
  for (std::size_t k = 1; k < run.samples.size(); ++k) {
    v[k] = (run.samples[k].truth.hand - run.samples[k - 1].truth.hand).norm() / kDt;
  }
  return v;
}

// How far the palm's underside is below the cap's top (m).
double depth_below(const Sample& s, const Eigen::Vector3d& top) {
  return top.z() - (s.truth.hand.z() - BodyProportions{}.hand_thickness / 2);
}

// Where the fingers' pads are: 4 cm behind the fingertips, along the fingers.
Eigen::Vector3d pads(const Sample& s) { return s.hand.palm + s.hand.axes.col(0) * (BodyProportions{}.hand / 2 - 0.04); }

std::vector<const Sample*> in_contact(const Recording& run) {
  std::vector<const Sample*> out;
  for (const auto& s : run.samples) {
    if (s.truth.contact) out.push_back(&s);
  }
  return out;
}

// Local maxima of the speed above `floor`.
std::vector<std::size_t> peaks(const std::vector<double>& v, double floor) {
  std::vector<std::size_t> out;
  for (std::size_t k = 1; k + 1 < v.size(); ++k) {
    if (v[k] > v[k - 1] && v[k] >= v[k + 1] && v[k] > floor) out.push_back(k);
  }
  return out;
}

TEST(Performer, HandIsStillInThePausesAndBellShapedInEachMove) {
  Performer p = press_performer("steps:\n  - press: green\n");
  const Recording run = play(p, 20.0);
  ASSERT_GT(run.finished_at, 0u);
  const std::vector<double> v = speeds(run);
  const double top = *std::max_element(v.begin(), v.end());
  ASSERT_GT(top, 0.3) << "the hand crosses the table in about a second";

  const double start = run.samples[1].truth.motion_start, end = run.samples[1].truth.motion_end;
  int still_before = 0, still_after = 0;
  for (std::size_t k = 1; k < run.samples.size(); ++k) {
    const bool moving = run.samples[k].truth.moving || run.samples[k - 1].truth.moving;
    if (moving) continue;
    EXPECT_LT(v[k], 1e-6) << "t = " << run.samples[k].t << ": the hand moves in a pause";
    (run.samples[k].t < start ? still_before : still_after) += 1;
  }
  // pause_min is 0.35 s: enough still ticks on both sides for a segmenter.
  EXPECT_GE(still_before, 30);
  EXPECT_GE(still_after, 30);

  // Approach, push down, lift, return: four minimum-jerk segments, each with one peak in
  // its middle and near-zero speed between them.
  const std::vector<std::size_t> found = peaks(v, 0.05 * top);
  ASSERT_EQ(found.size(), 4u);
  for (std::size_t i = 0; i < found.size(); ++i) {
    const std::size_t k = found[i];
    const double peak = v[k];
    EXPECT_TRUE(run.samples[k].truth.moving);
    EXPECT_GT(run.samples[k].t, start);
    EXPECT_LT(run.samples[k].t, end);
    // The segment's edges: where the speed falls below 1 % of its peak on either side.
    std::size_t left = k, right = k;
    while (left > 0 && v[left] > 0.01 * peak) --left;
    while (right + 1 < v.size() && v[right] > 0.01 * peak) ++right;
    EXPECT_NEAR(run.samples[k].t, (run.samples[left].t + run.samples[right].t) / 2, 0.015)
        << "segment " << i << ": a minimum-jerk move peaks halfway";
    if (i + 1 < found.size()) {
      const double dip =
          *std::min_element(v.begin() + static_cast<long>(k), v.begin() + static_cast<long>(found[i + 1]));
      EXPECT_LT(dip, 0.05 * std::min(peak, v[found[i + 1]])) << "between segments " << i << " and " << i + 1;
    }
  }
}

TEST(Performer, APressPushesTheCapDownByPressDepth) {
  Performer p = press_performer("steps:\n  - press: green\n");
  const Recording run = play(p, 20.0);
  const PerformerOptions defaults;
  const Eigen::Vector3d top = buttons().at("green").top;
  const auto contact = in_contact(run);
  ASSERT_GE(contact.size(), 10u) << "the hand stays on the cap for a moment";
  for (const Sample* s : contact) {
    EXPECT_NEAR(depth_below(*s, top), defaults.press_depth, 1e-6) << "t = " << s->t;
    const Eigen::Vector3d on = pads(*s);
    EXPECT_LT(Eigen::Vector2d(on.x() - top.x(), on.y() - top.y()).norm(), 0.025) << "the fingers land on the cap";
    EXPECT_EQ(s->truth.motion, "press");
    EXPECT_EQ(s->truth.object, "green");
    EXPECT_TRUE(s->truth.moving);
    EXPECT_FALSE(s->truth.slipped);
  }
  double deepest = -1;
  for (const auto& s : run.samples) deepest = std::max(deepest, depth_below(s, top));
  EXPECT_NEAR(deepest, defaults.press_depth, 1e-6) << "the palm goes no lower than the pressed cap";
}

TEST(Performer, ASlipOnlyTouchesTheCapAndSlidesAlongTheFingers) {
  Performer p = press_performer("steps:\n  - press: blue\n    slip: 0.05\n");
  const Recording run = play(p, 20.0);
  const PerformerOptions defaults;
  const Eigen::Vector3d top = buttons().at("blue").top;
  const auto contact = in_contact(run);
  ASSERT_GE(contact.size(), 10u);
  for (const Sample* s : contact) {
    EXPECT_NEAR(depth_below(*s, top), defaults.slip_depth, 1e-6) << "t = " << s->t;
    EXPECT_TRUE(s->truth.slipped);
  }
  double deepest = -1;
  for (const auto& s : run.samples) deepest = std::max(deepest, depth_below(s, top));
  EXPECT_NEAR(deepest, defaults.slip_depth, 1e-6) << "a slipping hand never pushes the cap to press_depth";

  const Eigen::Vector3d slid = contact.back()->truth.hand - contact.front()->truth.hand;
  const Eigen::Vector3d fingers = contact.front()->hand.axes.col(0);
  EXPECT_NEAR(slid.dot(fingers), 0.05, 0.002) << "the hand slides by 'slip' along its fingers";
  EXPECT_LT((slid - slid.dot(fingers) * fingers).norm(), 1e-3);
  const Eigen::Vector3d left_at = pads(*contact.back());
  EXPECT_GT(Eigen::Vector2d(left_at.x() - top.x(), left_at.y() - top.y()).norm(), 0.025)
      << "the fingers end beyond the cap's edge";

  bool ended = false;
  for (const auto& e : run.events) {
    if (e.event.type != "human_motion_ended") continue;
    ended = true;
    EXPECT_EQ(e.event.payload["slipped"], true);
    EXPECT_EQ(e.event.payload["object"], "blue");
  }
  EXPECT_TRUE(ended);
}

TEST(Performer, APressInTheAirStopsAboveNothing) {
  Performer p = press_performer("steps:\n  - press_air: [0.55, 0.05, 0.10]\n");
  const Recording run = play(p, 20.0);
  // Where the hand holds still inside the motion: at the end of its push.
  const std::vector<double> v = speeds(run);
  std::vector<const Sample*> pushed;
  for (std::size_t k = 1; k + 1 < run.samples.size(); ++k) {
    if (run.samples[k].truth.moving && v[k] < 1e-9 && v[k + 1] < 1e-9) pushed.push_back(&run.samples[k]);
  }
  ASSERT_GE(pushed.size(), 10u);
  for (const Sample* s : pushed) {
    const Eigen::Vector3d on = pads(*s);
    EXPECT_NEAR(on.x(), 0.55, 1e-6);
    EXPECT_NEAR(on.y(), 0.05, 1e-6);
    EXPECT_NEAR(s->truth.hand.z() - BodyProportions{}.hand_thickness / 2, 0.10, 1e-6);
    EXPECT_EQ(s->truth.motion, "press_air");
    EXPECT_EQ(s->truth.object, "");
    for (const auto& [id, button] : buttons()) {
      // Not above any cap: the hand (9 cm wide) is clear of every button.
      EXPECT_GT(Eigen::Vector2d(on.x() - button.top.x(), on.y() - button.top.y()).norm(), button.radius + 0.045) << id;
      EXPECT_GT(s->truth.hand.z(), button.top.z() + 0.05) << id;
    }
  }
}

TEST(Performer, MotionsAreAnnouncedInPairsAndTheEndOnce) {
  const Scenario buttons_scenario =
      Scenario::load(std::filesystem::path(SELFSIM_SOURCE_DIR) / "configs/scenarios/buttons.yaml");
  Performer p(Body{BodyProportions{}}, buttons_scenario, PerformerOptions{}, buttons(), {}, 5);
  const Recording run = play(p, 120.0, {}, 3.0);
  ASSERT_GT(run.finished_at, 0u) << "the scenario ends";
  const std::size_t n = buttons_scenario.steps.size();
  ASSERT_EQ(run.events.size(), 2 * n + 1);
  for (std::size_t i = 0; i < n; ++i) {
    const TickEvent& started = run.events[2 * i];
    const TickEvent& ended = run.events[2 * i + 1];
    EXPECT_EQ(started.event.type, "human_motion_started");
    EXPECT_EQ(ended.event.type, "human_motion_ended");
    EXPECT_EQ(started.event.payload["step"], static_cast<int>(i));
    EXPECT_EQ(ended.event.payload["step"], static_cast<int>(i));
    EXPECT_EQ(started.event.payload["motion"], to_string(buttons_scenario.steps[i].kind));
    EXPECT_EQ(ended.event.payload["motion"], to_string(buttons_scenario.steps[i].kind));
    EXPECT_EQ(started.event.payload["object"], buttons_scenario.steps[i].object);
    EXPECT_LT(started.tick, ended.tick);
    EXPECT_LE(started.event.payload["start"].get<double>(), started.event.payload["planned_end"].get<double>());
    // A step ends at the tick the next one starts.
    if (i + 1 < n) {
      EXPECT_EQ(ended.tick, run.events[2 * i + 2].tick);
    }
  }
  const TickEvent& last = run.events.back();
  EXPECT_EQ(last.event.type, "human_scenario_finished");
  EXPECT_EQ(last.event.payload["repetitions"], 1);
  EXPECT_EQ(last.tick, run.finished_at);
  EXPECT_EQ(run.events[2 * n - 1].tick, run.finished_at);

  for (std::size_t k = 0; k < run.samples.size(); ++k) {
    const world::HumanTruth& truth = run.samples[k].truth;
    EXPECT_EQ(truth.finished, k >= run.finished_at) << "t = " << run.samples[k].t;
    if (truth.finished) {
      EXPECT_EQ(truth.step, -1);
      EXPECT_EQ(truth.motion, "rest");
      EXPECT_FALSE(truth.moving);
    }
  }
  EXPECT_GT(run.samples.back().t, run.samples[run.finished_at].t + 2.5) << "played on after the end";

  // Across the whole scenario the hand is still whenever the script says it is not moving.
  const std::vector<double> v = speeds(run);
  for (std::size_t k = 1; k < run.samples.size(); ++k) {
    if (run.samples[k].truth.moving || run.samples[k - 1].truth.moving) continue;
    EXPECT_LT(v[k], 1e-6) << "t = " << run.samples[k].t << " in " << run.samples[k].truth.motion;
  }
}

// The planned duration of every motion, by (repetition, step).
std::map<std::pair<int, int>, double> durations(const Recording& run) {
  std::map<std::pair<int, int>, double> out;
  for (const auto& s : run.samples) {
    if (s.truth.step < 0) continue;
    out[{s.truth.repetition, s.truth.step}] = s.truth.motion_end - s.truth.motion_start;
  }
  return out;
}

constexpr const char* kTimedScenario =
    "repeat: 2\nsteps:\n  - press: red\n  - wave: 2\n  - point: blue\n  - press: green\n";

TEST(Performer, TheSameSeedPlaysTheSameRun) {
  Performer a = press_performer(kTimedScenario, 7), b = press_performer(kTimedScenario, 7);
  const Recording ra = play(a, 120.0), rb = play(b, 120.0);
  ASSERT_GT(ra.finished_at, 0u);
  ASSERT_EQ(ra.samples.size(), rb.samples.size());
  for (std::size_t k = 0; k < ra.samples.size(); ++k) {
    ASSERT_EQ(ra.samples[k].values, rb.samples[k].values) << "t = " << ra.samples[k].t;
    ASSERT_EQ(ra.samples[k].truth.motion_start, rb.samples[k].truth.motion_start);
    ASSERT_EQ(ra.samples[k].truth.motion_end, rb.samples[k].truth.motion_end);
    ASSERT_EQ(ra.samples[k].truth.contact, rb.samples[k].truth.contact);
  }
}

TEST(Performer, AnotherSeedOtherDurations) {
  Performer a = press_performer(kTimedScenario, 7), b = press_performer(kTimedScenario, 8);
  const auto da = durations(play(a, 120.0)), db = durations(play(b, 120.0));
  ASSERT_EQ(da.size(), 8u);
  ASSERT_EQ(db.size(), 8u);
  for (const auto& [key, seconds] : da) {
    EXPECT_NE(seconds, db.at(key)) << "repetition " << key.first << " step " << key.second;
  }
}

TEST(Performer, RepetitionsOfAStepVaryWithinThirtyPercent) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Performer p = press_performer(kTimedScenario, seed);
    const auto d = durations(play(p, 120.0));
    ASSERT_EQ(d.size(), 8u);
    for (int step = 0; step < 4; ++step) {
      const double first = d.at({0, step}), second = d.at({1, step});
      EXPECT_NE(first, second) << "seed " << seed << " step " << step << ": a person never repeats a motion exactly";
      EXPECT_LE(std::abs(second / first - 1.0), 0.30) << "seed " << seed << " step " << step;
    }
  }
}

// Imitation: a made-up robot with four joints, one per link, in three zones.
const std::vector<std::string> kRobotJoints = {"r_shoulder", "r_elbow", "l_shoulder", "neck_yaw"};
constexpr double kDeg = 57.29577951308232;

PerformerOptions imitation_options() {
  PerformerOptions o;
  o.imitation = {{"r_shoulder", "right_shoulder.Xrotation", -kDeg, 0.0, "right_arm"},
                 {"r_elbow", "right_elbow.Xrotation", -kDeg, 0.0, "right_arm"},
                 {"l_shoulder", "left_shoulder.Xrotation", -kDeg, 0.0, "left_arm"},
                 {"neck_yaw", "neck.Yrotation", kDeg, 0.0, "head"}};
  return o;
}

double left_arm_swing(double t) { return 0.3 * std::sin(2 * M_PI * 0.25 * t); }

Eigen::VectorXd robot_at(double t, bool left_arm_moves) {
  Eigen::VectorXd q(4);
  q << 0.2, 1.0, left_arm_moves ? left_arm_swing(t) : 0.3, 0.0;
  return q;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a[i] / n;
    mb += b[i] / n;
  }
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

// An imitate step of 20 s with the given reaction delay, the robot swinging its left arm.
Recording imitate_swing(double delay) {
  Performer p(Body{BodyProportions{}},
              scenario("steps:\n  - imitate: 20\n    delay: " + format_number(delay) + "\n    distraction_rate: 0\n"),
              imitation_options(), buttons(), kRobotJoints, 9);
  return play(p, 30.0, [](double t) { return robot_at(t, true); });
}

// The person's channel against the robot's swing seen `lag` seconds late, once settled.
double correlation_at(const Recording& run, std::size_t channel, double lag) {
  std::vector<double> person, robot;
  for (const auto& s : run.samples) {
    if (s.t < 4.0 || s.truth.motion != "imitate") continue;
    person.push_back(s.values[channel]);
    robot.push_back(-kDeg * left_arm_swing(s.t - lag));
  }
  return correlation(person, robot);
}

double best_lag(const Recording& run, std::size_t channel) {
  double lag = 0, best = -2;
  for (int ms = 0; ms <= 2500; ms += 10) {
    if (const double c = correlation_at(run, channel, ms / 1000.0); c > best) {
      best = c;
      lag = ms / 1000.0;
    }
  }
  return lag;
}

TEST(Performer, ImitationFollowsTheMovingZoneAfterTheDelay) {
  const Body body{BodyProportions{}};
  const Recording run = imitate_swing(0.4);
  ASSERT_GT(run.finished_at, 0u);
  const std::size_t channel = *body.channel("left_shoulder.Xrotation");
  const std::vector<double>& rest = run.samples.front().values;

  const double delayed = correlation_at(run, channel, 0.4), immediate = correlation_at(run, channel, 0.0);
  EXPECT_GT(delayed, 0.8) << "the person follows the robot's swing";
  EXPECT_GT(delayed, immediate + 0.1) << "after the reaction delay, not at once";
  // The best match is the delay plus the lag of a person's smooth tracking (about 0.4 s
  // at this swing's 0.25 Hz), never ahead of the robot.
  const double lag = best_lag(run, channel);
  EXPECT_GE(lag, 0.4 + 0.2);
  EXPECT_LE(lag, 0.4 + 0.6);
  double swing = 0;
  for (const auto& s : run.samples) {
    if (s.truth.motion == "imitate" && s.t > 4.0) swing = std::max(swing, std::abs(s.values[channel] - rest[channel]));
  }
  EXPECT_GT(swing, 8.0) << "degrees: the swing is imitated, not just a twitch (the robot swings 17 degrees)";

  for (const auto& s : run.samples) {
    if (s.truth.motion != "imitate") continue;
    for (std::size_t c = 0; c < s.values.size(); ++c) {
      if (c != channel) {
        ASSERT_NEAR(s.values[c], rest[c], 1e-9) << body.channel_names()[c] << " at t = " << s.t;
      }
    }
    EXPECT_FALSE(s.truth.distraction);
    if (s.t > 2.0) {
      EXPECT_EQ(s.truth.imitated_zones, std::vector<std::string>{"left_arm"}) << "t = " << s.t;
    }
    for (const auto& zone : s.truth.imitated_zones) EXPECT_EQ(zone, "left_arm");
  }
  EXPECT_TRUE(run.samples.front().truth.imitated_zones.empty()) << "nothing is seen before the delay";
}

TEST(Performer, ALongerDelayFollowsLater) {
  const std::size_t channel = *Body{BodyProportions{}}.channel("left_shoulder.Xrotation");
  const double quick = best_lag(imitate_swing(0.4), channel), slow = best_lag(imitate_swing(1.0), channel);
  EXPECT_NEAR(slow - quick, 0.6, 0.05) << "the step's delay shifts the person's following by as much";
}

TEST(Performer, DistractionsMoveAZoneTheRobotDoesNotMove) {
  const Body body{BodyProportions{}};
  const PerformerOptions options = imitation_options();
  Performer p(body, scenario("steps:\n  - imitate: 10\n    distraction_rate: 5\n"), options, buttons(), kRobotJoints,
              4);
  const Recording run = play(p, 20.0, [](double t) { return robot_at(t, false); });
  std::vector<std::size_t> linked;
  for (const auto& link : options.imitation) linked.push_back(*body.channel(link.channel));
  const std::vector<double>& rest = run.samples.front().values;

  int distracted = 0;
  double moved = 0;
  bool seen_distraction = false;
  for (const auto& s : run.samples) {
    if (s.truth.motion != "imitate") continue;
    distracted += s.truth.distraction;
    seen_distraction = seen_distraction || s.truth.distraction;
    EXPECT_TRUE(s.truth.imitated_zones.empty()) << "the robot stands still: nothing to imitate";
    for (std::size_t c = 0; c < s.values.size(); ++c) {
      const double off = std::abs(s.values[c] - rest[c]);
      if (std::find(linked.begin(), linked.end(), c) == linked.end()) {
        ASSERT_NEAR(off, 0.0, 1e-9) << body.channel_names()[c] << " moves, though no link drives it";
      } else {
        moved = std::max(moved, off);
        if (!seen_distraction) {
          ASSERT_NEAR(off, 0.0, 1e-9) << "still until the first distraction";
        }
      }
    }
  }
  EXPECT_GT(distracted, 50) << "ticks of distraction at 5 per second";
  EXPECT_GT(moved, 2.0) << "degrees: a distraction is a visible movement";
}

// Motor babbling: the robot moves its left arm to a pose and holds it for seconds, then
// moves its right arm. The person holds the imitated left-arm pose through the whole
// hold, and drops the left arm once the robot shows the right one.
TEST(Performer, AHeldPoseStaysImitatedUntilTheRobotMovesAnotherZone) {
  const Body body{BodyProportions{}};
  Performer p(body, scenario("steps:\n  - imitate: 20\n    delay: 0.4\n    distraction_rate: 0\n"), imitation_options(),
              buttons(), kRobotJoints, 9);
  const auto robot = [](double t) {
    Eigen::VectorXd q(4);
    const double left = t < 1.0 ? 0.3 : (t < 2.0 ? 0.3 + 0.5 * (t - 1.0) : 0.8);  // to 0.8 rad, then held
    const double right = t < 10.0 ? 0.2 : std::min(0.2 + 0.5 * (t - 10.0), 0.7);
    q << right, 1.0, left, 0.0;
    return q;
  };
  const Recording run = play(p, 14.0, robot);
  const std::size_t left = *body.channel("left_shoulder.Xrotation");
  for (const auto& s : run.samples) {
    if (s.t > 5.0 && s.t < 10.0) {
      ASSERT_EQ(s.truth.imitated_zones, std::vector<std::string>{"left_arm"}) << "t = " << s.t;
      EXPECT_NEAR(s.values[left], -kDeg * 0.8, 1.0) << "t = " << s.t << ": the held pose, imitated";
    }
    if (s.t > 12.0) {
      ASSERT_EQ(s.truth.imitated_zones, std::vector<std::string>{"right_arm"}) << "t = " << s.t;
    }
  }
  EXPECT_NEAR(run.samples.back().values[left], run.samples.front().values[left], 1.0)
      << "the left arm goes back to rest once the robot shows the right arm";
}

TEST(Performer, WithoutRobotDataThePersonStaysStill) {
  const Body body{BodyProportions{}};
  for (const bool knows_the_robot : {false, true}) {
    SCOPED_TRACE(knows_the_robot ? "robot joints known, no JointState yet" : "no robot at all");
    Performer p(body, scenario("steps:\n  - imitate: 40\n"), imitation_options(), buttons(),
                knows_the_robot ? kRobotJoints : std::vector<std::string>{}, 2);
    const Recording run = play(p, 45.0);
    ASSERT_GT(run.finished_at, 0u);
    const std::vector<double>& rest = run.samples.front().values;
    for (const auto& s : run.samples) {
      if (s.truth.motion != "imitate") continue;
      ASSERT_EQ(s.values, rest) << "t = " << s.t;
      ASSERT_FALSE(s.truth.distraction) << "t = " << s.t;
      ASSERT_TRUE(s.truth.imitated_zones.empty());
    }
  }
}

TEST(Performer, RefusesAnObjectOutOfReachAtItsStep) {
  auto objects = buttons();
  objects["far"] = ObjectTarget{{-0.5, 0.0, 0.03}, 0.025};
  try {
    Performer p(Body{BodyProportions{}}, scenario("steps:\n  - press: red\n  - pause: 1\n  - press: far\n"),
                PerformerOptions{}, objects, {}, 1);
    FAIL() << "a button behind the robot was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("test.yaml:4:5: press on 'far' is out of the virtual human's reach"));
    EXPECT_THAT(e.what(), HasSubstr("stand_at"));
    EXPECT_THAT(e.what(), ::testing::Not(HasSubstr("'red'")));
  }
  try {
    Performer p(Body{BodyProportions{}}, scenario("steps:\n  - press_air: [-0.5, 0.0, 0.1]\n"), PerformerOptions{},
                objects, {}, 1);
    FAIL() << "a point behind the robot was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("test.yaml:2:5: press_air at [-0.5, 0, 0.1] is out of the virtual human's reach"));
  }
}

TEST(Performer, BadOptionsAreRefused) {
  const Body body{BodyProportions{}};
  PerformerOptions pauses;
  pauses.pause_min = 0.8;
  pauses.pause_max = 0.5;
  EXPECT_THROW(Performer(body, scenario("steps:\n  - wave: 1\n"), pauses, buttons(), {}, 1), Error);

  PerformerOptions rest;
  rest.rest_palm = {-0.5, 0.0, 0.1};
  try {
    Performer p(body, scenario("steps:\n  - wave: 1\n"), rest, buttons(), {}, 1);
    FAIL() << "a rest behind the robot was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("rest_palm is out of its reach"));
  }

  PerformerOptions typo = imitation_options();
  typo.imitation[2].robot_joint = "l_shoulderr";
  try {
    Performer p(body, scenario("steps:\n  - imitate: 5\n"), typo, buttons(), kRobotJoints, 1);
    FAIL() << "an imitation of a joint the robot does not have was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("the robot joint 'l_shoulderr', which the robot model does not have"));
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'l_shoulder'?"));
  }

  PerformerOptions channel = imitation_options();
  channel.imitation[0].channel = "right_shoulder.Xrot";
  try {
    Performer p(body, scenario("steps:\n  - imitate: 5\n"), channel, buttons(), kRobotJoints, 1);
    FAIL() << "an imitation of a channel the body does not have was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("the body channel 'right_shoulder.Xrot', which its skeleton does not have"));
  }
}

}  // namespace

namespace {

// The sliding door of worlds/buttons_and_door.yaml: a 5 x 4 x 5 cm panel, top-face centre
// at (0.25, -0.26, 0.05), sliding open toward +y; its back face is at y = -0.28.
std::map<std::string, ObjectTarget> buttons_and_door() {
  auto objects = buttons();
  objects["door"] = ObjectTarget{{0.25, -0.26, 0.05}, 0.02, {0, 1, 0}, {0.05, 0.04, 0.05}};
  return objects;
}

Performer slide_performer(const std::string& text) {
  return Performer(Body{BodyProportions{}}, scenario(text), PerformerOptions{}, buttons_and_door(), {}, 3);
}

// The hand's side toward the door (its +y edge) and its underside, per sample.
double leading_side(const Sample& s) { return s.truth.hand.y() + BodyProportions{}.hand_width / 2; }
double underside(const Sample& s) { return s.truth.hand.z() - BodyProportions{}.hand_thickness / 2; }

}  // namespace

TEST(Performer, ASlidePushesTheDoorsBackFaceTheWayItOpensAboveTheButtons) {
  Performer performer = slide_performer("steps: [{slide: door, distance: 0.10}]\n");
  const Recording run = play(performer, 10.0);
  const auto contact = in_contact(run);
  ASSERT_GT(contact.size(), 20u);
  // It comes down beside the back face, with the 8 mm gap, and pushes it 10 cm.
  EXPECT_NEAR(leading_side(*contact.front()), -0.28 - 0.008, 0.002);
  EXPECT_NEAR(leading_side(*contact.back()), -0.28 + 0.10, 0.01);
  for (const Sample* s : contact) {
    // Low on the panel (its top is at 5 cm), but above the buttons' caps (3 cm) it passes over.
    EXPECT_NEAR(underside(*s), 0.035, 1e-6);
    EXPECT_GT(s->truth.hand.x() - BodyProportions{}.hand / 2, 0.225 - 1e-9);  // the fingertips past the near edge
    EXPECT_LT(s->truth.hand.x() - BodyProportions{}.hand / 2, 0.25);
  }
  EXPECT_EQ(run.samples.back().truth.motion, "rest");
}

TEST(Performer, ASlippingSlideRidesOverThePanelAfterPushingItALittle) {
  Performer performer = slide_performer("steps: [{slide: door, distance: 0.10, slip: 0.03}]\n");
  const Recording run = play(performer, 10.0);
  // How far the hand's side went into the panel's way while it was below the panel's top.
  double pushed_to = -1.0;
  bool slipped = false;
  for (const auto& s : run.samples) {
    if (s.truth.step != 0) continue;
    slipped |= s.truth.slipped;
    if (underside(s) < 0.05) pushed_to = std::max(pushed_to, leading_side(s));
  }
  EXPECT_TRUE(slipped);
  EXPECT_NEAR(pushed_to, -0.28 + 0.03, 0.006);  // 3 cm, and at most a few mm more as it lifts
}

TEST(Performer, ASlideOnAButtonIsRefusedAtItsStep) {
  try {
    (void)slide_performer("steps:\n  - pause: 1\n  - slide: blue\n");
    FAIL() << "a slide on a button was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("test.yaml:3:5: slide names 'blue', which is not a door"));
  }
}
