// BlendedPose: the blend is exact at every example, its weights sum to one, it reproduces
// a configuration that is an affine function of the parameters anywhere in range, it
// refuses parameters outside their ranges with a sentence, and its constructor refuses
// examples that cannot blend.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "../../support/thrown.hpp"
#include "selfsim/motor_system/blended_pose.hpp"
#include "selfsim/motor_system/error.hpp"

namespace selfsim::motor_system {
namespace {

using test_support::thrown_message;
using ::testing::AllOf;
using ::testing::HasSubstr;

// An affine map from parameters to a configuration: q = a + B p.
struct Affine {
  Eigen::VectorXd offset;
  Eigen::MatrixXd gain;  // dof x d

  [[nodiscard]] Eigen::VectorXd at(const Eigen::VectorXd& p) const { return offset + gain * p; }
};

Eigen::VectorXd vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

// A push-like blend: x in [0.22, 0.36], y in [-0.30, -0.04], a 4 x 3 grid of examples
// whose configurations (5 joints) are arbitrary smooth functions of (x, y).
std::vector<ParameterRange> push_ranges() { return {{"x", 0.22, 0.36}, {"y", -0.30, -0.04}}; }

Eigen::VectorXd curved(const Eigen::VectorXd& p) {
  return vec({std::sin(4.0 * p[0]) + p[1], p[0] * p[1], std::cos(3.0 * p[1]), 0.5 * p[0] - 2.0 * p[1] * p[1], 0.1});
}

std::vector<BlendExample> grid(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f) {
  std::vector<BlendExample> out;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Eigen::VectorXd p = vec({0.22 + 0.14 * i / 3.0, -0.30 + 0.26 * j / 2.0});
      out.push_back({p, f(p)});
    }
  }
  return out;
}

TEST(BlendedPose, ExactAtEveryExample) {
  const BlendedPose blend("push_press", push_ranges(), grid(curved));
  Eigen::VectorXd q(5);
  for (const auto& e : blend.examples()) {
    blend.evaluate(e.parameters, q);
    EXPECT_LT((q - e.configuration).lpNorm<Eigen::Infinity>(), 1e-10) << "at " << e.parameters.transpose();
    // The example's own weight is 1 and every other weight 0.
    const Eigen::VectorXd w = blend.weights(e.parameters);
    EXPECT_NEAR(w.maxCoeff(), 1.0, 1e-10);
    EXPECT_NEAR(w.lpNorm<1>(), 1.0, 1e-9);
  }
}

TEST(BlendedPose, WeightsSumToOneAnywhereInRange) {
  const BlendedPose blend("push_press", push_ranges(), grid(curved));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(0.22, 0.36), y(-0.30, -0.04);
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd p = vec({x(rng), y(rng)});
    const Eigen::VectorXd w = blend.weights(p);
    ASSERT_EQ(w.size(), 12);
    EXPECT_NEAR(w.sum(), 1.0, 1e-10) << "at " << p.transpose();
  }
}

TEST(BlendedPose, ReproducesAnAffineConfigurationExactly) {
  Affine f{vec({0.3, -1.0, 2.0}), Eigen::MatrixXd(3, 2)};
  f.gain << 1.5, -0.5, 0.0, 2.0, -3.0, 0.25;
  // Scattered examples (not a grid), so nothing depends on symmetry.
  std::vector<BlendExample> examples;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> x(0.22, 0.36), y(-0.30, -0.04);
  for (int k = 0; k < 9; ++k) {
    const Eigen::VectorXd p = vec({x(rng), y(rng)});
    examples.push_back({p, f.at(p)});
  }
  const BlendedPose blend("push_hover", push_ranges(), examples);
  Eigen::VectorXd q(3);
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd p = vec({x(rng), y(rng)});
    blend.evaluate(p, q);
    EXPECT_LT((q - f.at(p)).lpNorm<Eigen::Infinity>(), 1e-10) << "at " << p.transpose();
  }
  // The corners of the range too (farthest from the examples).
  for (const Eigen::VectorXd& p : {vec({0.22, -0.30}), vec({0.36, -0.30}), vec({0.22, -0.04}), vec({0.36, -0.04})}) {
    blend.evaluate(p, q);
    EXPECT_LT((q - f.at(p)).lpNorm<Eigen::Infinity>(), 1e-10) << "at " << p.transpose();
  }
}

TEST(BlendedPose, OneParameterWithTwoExamplesIsTheStraightLine) {
  const BlendedPose blend("style", {{"sadness", 0.0, 1.0}},
                          {{vec({0.0}), vec({0.0, 1.0})}, {vec({1.0}), vec({2.0, -1.0})}});
  Eigen::VectorXd q(2);
  blend.evaluate(vec({0.25}), q);
  EXPECT_NEAR(q[0], 0.5, 1e-12);
  EXPECT_NEAR(q[1], 0.5, 1e-12);
  EXPECT_EQ(blend.parameter_count(), 1u);
  EXPECT_EQ(blend.name(), "style");
}

TEST(BlendedPose, CheckAcceptsTheRangeIncludingItsBounds) {
  const BlendedPose blend("push_press", push_ranges(), grid(curved));
  EXPECT_EQ(blend.check(vec({0.22, -0.30})), "");
  EXPECT_EQ(blend.check(vec({0.36, -0.04})), "");
  EXPECT_EQ(blend.check(vec({0.30, -0.10})), "");
}

TEST(BlendedPose, CheckRefusesOutOfRangeAndNanWithASentence) {
  const BlendedPose blend("push_press", push_ranges(), grid(curved));
  EXPECT_THAT(blend.check(vec({0.9, -0.10})),
              AllOf(HasSubstr("push_press"), HasSubstr("parameter x = 0.9"), HasSubstr("outside [0.22, 0.36]")));
  EXPECT_THAT(blend.check(vec({0.30, 0.10})),
              AllOf(HasSubstr("push_press"), HasSubstr("parameter y = 0.1"), HasSubstr("outside [-0.3, -0.04]")));
  EXPECT_THAT(blend.check(vec({0.30, -0.3000001})), HasSubstr("parameter y"));
  EXPECT_THAT(blend.check(vec({std::nan(""), -0.10})),
              AllOf(HasSubstr("parameter x = nan"), HasSubstr("[0.22, 0.36]")));
  EXPECT_THAT(blend.check(vec({0.30, std::numeric_limits<double>::infinity()})),
              AllOf(HasSubstr("parameter y = inf"), HasSubstr("[-0.3, -0.04]")));
  EXPECT_THAT(blend.check(vec({0.30})),
              AllOf(HasSubstr("push_press"), HasSubstr("1 parameter values given, it takes 2")));
}

TEST(BlendedPose, RefusesDuplicatedExamples) {
  auto examples = grid(curved);
  examples.push_back(examples[4]);
  EXPECT_THAT(thrown_message<MotorError>([&] { BlendedPose("push_press", push_ranges(), examples); }),
              AllOf(HasSubstr("push_press"), HasSubstr("examples 5 and 13 are at the same parameters")));
}

TEST(BlendedPose, RefusesTooFewExamples) {
  EXPECT_THAT(thrown_message<MotorError>([] { BlendedPose("push_press", push_ranges(), {}); }),
              AllOf(HasSubstr("push_press"), HasSubstr("no examples")));
  EXPECT_THAT(
      thrown_message<MotorError>([] {
        BlendedPose("push_press", push_ranges(), {{vec({0.22, -0.30}), vec({0.0})}, {vec({0.36, -0.04}), vec({1.0})}});
      }),
      AllOf(HasSubstr("push_press"), HasSubstr("has 2 examples"), HasSubstr("2 parameters need at least 3")));
  EXPECT_THAT(thrown_message<MotorError>([] {
                BlendedPose("style", {{"sadness", 0.0, 1.0}}, {{vec({0.5}), vec({1.0})}});
              }),
              HasSubstr("1 parameters need at least 2"));
}

TEST(BlendedPose, RefusesCollinearExamplesForTwoParameters) {
  // Four examples along the diagonal of the range: they say nothing across it.
  std::vector<BlendExample> line;
  for (int k = 0; k < 4; ++k) {
    const double s = k / 3.0;
    line.push_back({vec({0.22 + 0.14 * s, -0.30 + 0.26 * s}), vec({s, 2.0 * s})});
  }
  EXPECT_THAT(thrown_message<MotorError>([&] { BlendedPose("push_press", push_ranges(), line); }),
              AllOf(HasSubstr("push_press"), HasSubstr("lie on a line")));
}

TEST(BlendedPose, RefusesAnEmptyRangeAndNoParameters) {
  EXPECT_THAT(thrown_message<MotorError>([] {
                BlendedPose(
                    "push_press", {{"x", 0.3, 0.3}, {"y", -0.3, -0.04}},
                    {{vec({0.3, -0.3}), vec({0.0})}, {vec({0.3, -0.1}), vec({1.0})}, {vec({0.3, -0.04}), vec({2.0})}});
              }),
              AllOf(HasSubstr("push_press"), HasSubstr("parameter 'x' is empty")));
  EXPECT_THAT(thrown_message<MotorError>([] {
                BlendedPose("style", {{"sadness", 1.0, 0.0}}, {{vec({0.5}), vec({1.0})}});
              }),
              HasSubstr("parameter 'sadness' is empty"));
  EXPECT_THAT(thrown_message<MotorError>([] {
                BlendedPose("style", {}, {{vec({}), vec({1.0})}});
              }),
              AllOf(HasSubstr("style"), HasSubstr("declares no parameters")));
}

TEST(BlendedPose, RefusesExamplesOfTheWrongShape) {
  EXPECT_THAT(thrown_message<MotorError>([] {
                BlendedPose(
                    "push_press", push_ranges(),
                    {{vec({0.22, -0.3}), vec({0.0})}, {vec({0.3}), vec({1.0})}, {vec({0.36, -0.04}), vec({2.0})}});
              }),
              AllOf(HasSubstr("push_press"), HasSubstr("example 2 gives 1 parameter values, the pose has 2")));
  EXPECT_THAT(
      thrown_message<MotorError>([] {
        BlendedPose(
            "push_press", push_ranges(),
            {{vec({0.22, -0.3}), vec({0.0})}, {vec({0.3, -0.1}), vec({1.0, 2.0})}, {vec({0.36, -0.04}), vec({2.0})}});
      }),
      AllOf(HasSubstr("push_press"), HasSubstr("example 2 has the wrong size")));
}

}  // namespace
}  // namespace selfsim::motor_system
