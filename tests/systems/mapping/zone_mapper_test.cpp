// The body-map mappers (linear, rbf, rbf_residual) on a synthetic suit: how well each
// learns it, what each does away from the babbled poses, and the clear errors for poses
// they cannot be fitted to.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>

#include <limits>

#include "mapping_test_util.hpp"
#include "selfsim/mapping/kernel.hpp"
#include "selfsim/mapping/linear_mapper.hpp"
#include "selfsim/mapping/rbf_mapper.hpp"
#include "selfsim/mapping/rbf_residual_mapper.hpp"
#include "selfsim/mapping/zone_mapper.hpp"
#include "selfsim/util/error.hpp"

using namespace selfsim::mapping;
using mapping_test::error_of;
using mapping_test::SuitOptions;
using mapping_test::SyntheticSuit;
using ::testing::HasSubstr;

namespace {

SuitOptions affine_suit(double cross_talk) {
  return SuitOptions{.bend = 0.0, .cross_talk = cross_talk, .noise_deg = 0.0};
}

double rms_at(const ZoneMapper& mapper, const std::vector<TrainingSample>& samples) {
  double sum = 0.0;
  Eigen::VectorXd mapped(static_cast<Eigen::Index>(mapper.layout().joints.size()));
  for (const auto& s : samples) {
    mapper.map(s.reading, mapped);
    sum += (mapped - s.joints).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(samples.size() * mapper.layout().joints.size()));
}

}  // namespace

TEST(ZoneMapper, ResidualRbfLearnsABentCrossTalkingSuitBetterThanTheLinearBaselineAndTheWholeMapRbf) {
  const SyntheticSuit suit(6, SuitOptions{});
  std::mt19937_64 babbling(42);
  const auto samples = suit.babble(15, babbling);
  LinearMapper linear;
  RbfMapper rbf;
  RbfResidualMapper residual;
  linear.fit(suit.layout(), samples);
  rbf.fit(suit.layout(), samples);
  residual.fit(suit.layout(), samples);  // the defaults: width and tail by leave-one-out
  std::mt19937_64 a(99), b(99), c(99);
  const double linear_rms = suit.joint_rms(linear, 200, a);
  const double rbf_rms = suit.joint_rms(rbf, 200, b);
  const double residual_rms = suit.joint_rms(residual, 200, c);
  EXPECT_GT(linear_rms, 0.04);  // cross-talk: ~3 degrees the baseline cannot learn
  EXPECT_LT(rbf_rms, 0.5 * linear_rms);
  EXPECT_LT(residual_rms, rbf_rms);
  std::printf("held-out joint RMS (rad): linear %.4f, rbf %.4f, rbf_residual %.4f\n", linear_rms, rbf_rms,
              residual_rms);
}

TEST(ZoneMapper, EveryKindIsExactOnAnAffineSuitAndOnlyTheBaselineMissesCrossTalk) {
  for (double cross_talk : {0.0, 0.1}) {
    const SyntheticSuit suit(6, affine_suit(cross_talk));
    std::mt19937_64 babbling(3);
    const auto samples = suit.babble(15, babbling);
    for (const char* kind : {"linear", "rbf", "rbf_residual"}) {
      SCOPED_TRACE(std::string(kind) + ", cross-talk " + std::to_string(cross_talk));
      auto mapper = make_mapper(kind);
      mapper->fit(suit.calibrated_layout(), samples);
      std::mt19937_64 eval(5);
      const double rms = suit.joint_rms(*mapper, 200, eval);
      if (cross_talk == 0.0 || std::string(kind) == "rbf") {
        EXPECT_LT(rms, 1e-9);
      } else if (std::string(kind) == "linear") {
        EXPECT_GT(rms, 0.03);
      }
      if (std::string(kind) != "linear") {
        EXPECT_LT(rms_at(*mapper, samples), 1e-3);  // it learned the poses
      }
    }
  }
}

TEST(ZoneMapper, ResidualRbfIsItsAffineCorrectionOfTheDefaultMappingFarFromEveryBabbledPose) {
  const SyntheticSuit suit(6, SuitOptions{});
  std::mt19937_64 babbling(11);
  RbfResidualMapper residual;
  residual.fit(suit.layout(), suit.babble(15, babbling));
  const DefaultMapping prior(suit.layout());
  Eigen::VectorXd far = Eigen::VectorXd::Constant(6, 1e4), mapped(6), expected(6);
  far[2] = -3e4;
  residual.map(far, mapped);
  prior.apply(far, expected);
  expected += residual.affine().leftCols(6) * far + residual.affine().col(6);
  EXPECT_TRUE(mapped.isApprox(expected, 1e-12)) << mapped.transpose() << "\n" << expected.transpose();
  // Near the poses it is not: the kernel terms correct it there.
  std::mt19937_64 near(12);
  const auto pose = suit.babble(1, near).front();
  residual.map(pose.reading, mapped);
  prior.apply(pose.reading, expected);
  expected += residual.affine().leftCols(6) * pose.reading + residual.affine().col(6);
  EXPECT_GT((mapped - expected).norm(), 1e-3);
}

TEST(ZoneMapper, ResidualRbfFromOnePoseIsTheDefaultMappingWithItsOffsetFarAway) {
  // Fitted to one pose there is nothing to leave out: no tail, and no slope to fit along a
  // channel, only the default mapping's error there as an offset and the pose's kernel term.
  const SyntheticSuit suit(6, SuitOptions{});
  std::mt19937_64 babbling(11);
  RbfResidualMapper residual;
  const auto pose = suit.babble(1, babbling);
  residual.fit(suit.layout(), pose);
  const DefaultMapping prior(suit.layout());
  Eigen::VectorXd at_pose(6), far = Eigen::VectorXd::Constant(6, 1e4), mapped(6), expected(6);
  prior.apply(pose[0].reading, at_pose);
  EXPECT_EQ(residual.affine().leftCols(6), Eigen::MatrixXd::Zero(6, 6));
  EXPECT_TRUE(residual.affine().col(6).isApprox(pose[0].joints - at_pose, 1e-12));
  residual.map(far, mapped);
  prior.apply(far, expected);
  EXPECT_TRUE(mapped.isApprox(expected + residual.affine().col(6), 1e-12));  // the Gaussian is 0 this far
}

TEST(ZoneMapper, OneBabbledPoseIsEnoughForTheResidualRbf) {
  const SyntheticSuit suit(6, SuitOptions{});
  std::mt19937_64 babbling(8);
  const auto samples = suit.babble(1, babbling);
  RbfResidualMapper residual;
  const FitReport report = residual.fit(suit.layout(), samples, Kernel{.regularisation = 0.0});
  EXPECT_EQ(report.used, 1u);
  EXPECT_GT(report.width_used, 0.0);
  EXPECT_EQ(residual.kernel().width, report.width_used);
  EXPECT_LT(rms_at(residual, samples), 1e-12);
}

TEST(ZoneMapper, EveryKernelInterpolatesTheBabbledPosesWithoutRegularisation) {
  const SyntheticSuit suit(6, SuitOptions{});
  std::mt19937_64 babbling(21);
  const auto samples = suit.babble(15, babbling);
  for (const auto& name : kernel_names()) {
    for (const char* kind : {"rbf", "rbf_residual"}) {
      SCOPED_TRACE(std::string(kind) + " with " + name);
      auto mapper = make_mapper(kind);
      mapper->fit(suit.layout(), samples, Kernel{.type = parse_kernel_type(name), .regularisation = 0.0});
      EXPECT_LT(rms_at(*mapper, samples), 1e-8);
    }
  }
}

TEST(ZoneMapper, TooFewPosesSaysHowManyEachKindNeeds) {
  const SyntheticSuit suit(6, SuitOptions{});
  std::mt19937_64 babbling(1);
  auto samples = suit.babble(6, babbling);
  EXPECT_EQ(error_of([&] { RbfMapper().fit(suit.layout(), samples); }),
            "mapper.rbf for zone 'right_arm' needs at least 7 babbled poses, got 6 (0 dropped as non-finite)");
  samples.resize(1);
  EXPECT_EQ(error_of([&] { LinearMapper().fit(suit.layout(), samples); }),
            "mapper.linear for zone 'right_arm' needs at least 2 babbled poses, got 1 (0 dropped as non-finite)");
  samples[0].reading[3] = std::numeric_limits<double>::quiet_NaN();
  samples.push_back(samples[0]);
  EXPECT_EQ(error_of([&] { RbfResidualMapper().fit(suit.layout(), samples); }),
            "mapper.rbf_residual for zone 'right_arm' needs at least 1 babbled pose, got 0 (2 dropped as non-finite)");
}

TEST(ZoneMapper, TheRbfRefusesPosesOnALineAndTheResidualRbfTakesThem) {
  const SyntheticSuit suit(6, affine_suit(0.0));
  std::vector<TrainingSample> samples;
  std::mt19937_64 unused(0);
  for (int i = 0; i < 20; ++i) {
    const Eigen::VectorXd pose = Eigen::VectorXd::LinSpaced(6, -0.5, 0.9) * (i / 10.0 - 1.0);
    samples.push_back({suit.read(pose, unused), pose});
  }
  EXPECT_EQ(error_of([&] { RbfMapper().fit(suit.layout(), samples); }),
            "collinear training poses: the 20 babbled poses of zone 'right_arm' span 1 of its 6 channels; "
            "mapper.rbf needs at least 7 poses in general position (mapper.rbf_residual needs no such thing)");
  RbfResidualMapper residual;
  EXPECT_EQ(residual.fit(suit.layout(), samples).used, 20u);
  EXPECT_LT(rms_at(residual, samples), 1e-2);
}

TEST(ZoneMapper, TheBaselineNamesAChannelThePosesNeverMoved) {
  const SyntheticSuit suit(6, SuitOptions{});
  std::mt19937_64 babbling(4);
  auto samples = suit.babble(10, babbling);
  for (auto& s : samples) s.reading[4] = 17.5;
  EXPECT_EQ(error_of([&] { LinearMapper().fit(suit.layout(), samples); }),
            "zone 'right_arm': all 10 babbled poses read channel 'right_arm_4.Zrotation' the same, so joint "
            "'right_arm_4' cannot be fitted; babble poses that move it");
}

TEST(ZoneMapper, ASampleOfTheWrongSizeIsNamed) {
  const SyntheticSuit suit(6, SuitOptions{});
  std::mt19937_64 babbling(4);
  auto samples = suit.babble(10, babbling);
  samples[2].reading.resize(5);
  for (const auto& kind : mapper_kinds()) {
    EXPECT_EQ(error_of([&] { make_mapper(kind)->fit(suit.layout(), samples); }),
              "babbled pose 2 of zone 'right_arm' has 5 readings and 6 joint angles; the zone has 6 channels and 6 "
              "joints");
  }
}

TEST(ZoneMapper, NonFiniteSamplesAreDroppedAndRepeatedReadingsMerged) {
  const SyntheticSuit suit(6, SuitOptions{});
  std::mt19937_64 babbling(9);
  auto samples = suit.babble(10, babbling);
  samples[3].reading[0] = std::numeric_limits<double>::infinity();
  samples[5].joints[1] = std::numeric_limits<double>::quiet_NaN();
  TrainingSample again = samples[7];
  again.joints.array() += 0.2;  // the same reading, other angles: the map takes their mean
  samples.push_back(again);
  RbfResidualMapper residual;
  const FitReport report = residual.fit(suit.layout(), samples, Kernel{.regularisation = 0.0});
  EXPECT_EQ(report.dropped_non_finite, 2u);
  EXPECT_EQ(report.merged_duplicates, 1u);
  EXPECT_EQ(report.used, 8u);  // 11 samples, 2 dropped, 1 merged
  EXPECT_EQ(residual.samples(), 8u);
  Eigen::VectorXd mapped(6);
  residual.map(samples[7].reading, mapped);
  EXPECT_LT((mapped - (samples[7].joints.array() + 0.1).matrix()).norm(), 1e-9);
}

TEST(ZoneMapper, AFailedFitLeavesTheMapperAsItWas) {
  const SyntheticSuit suit(6, SuitOptions{});
  std::mt19937_64 babbling(2);
  const auto samples = suit.babble(15, babbling);
  RbfMapper rbf;
  rbf.fit(suit.layout(), samples);
  Eigen::VectorXd before(6), after(6);
  rbf.map(samples[0].reading, before);
  const std::vector<TrainingSample> three(samples.begin(), samples.begin() + 3);
  EXPECT_THAT(error_of([&] { rbf.fit(suit.layout(), three); }), HasSubstr("needs at least 7"));
  ASSERT_TRUE(rbf.trained());
  EXPECT_EQ(rbf.samples(), 15u);
  rbf.map(samples[0].reading, after);
  EXPECT_EQ(before, after);
}

TEST(ZoneMapper, MapCheckedRefusesAnUntrainedMapperAndWrongSizes) {
  const SyntheticSuit suit(6, SuitOptions{});
  LinearMapper linear;
  Eigen::VectorXd reading = Eigen::VectorXd::Zero(6), joints(6), short_joints(5);
  EXPECT_THAT(error_of([&] { linear.map_checked(reading, joints); }), HasSubstr("mapper.linear is not trained"));
  std::mt19937_64 babbling(2);
  linear.fit(suit.layout(), suit.babble(4, babbling));
  EXPECT_EQ(error_of([&] { linear.map_checked(reading, short_joints); }),
            "mapper.linear for zone 'right_arm' maps 6 readings onto 6 joints, not 6 onto 5");
  EXPECT_EQ(error_of([&] { linear.map_checked(reading, joints); }), "");
}

TEST(ZoneMapper, ASingularKernelMatrixIsAClearError) {
  const SyntheticSuit suit(6, SuitOptions{});
  std::mt19937_64 babbling(2);
  // One thin-plate centre without regularisation: the 1x1 kernel matrix is phi(0) = 0.
  EXPECT_THAT(error_of([&] {
                RbfResidualMapper().fit(suit.layout(), suit.babble(1, babbling),
                                        Kernel{.type = KernelType::thin_plate, .regularisation = 0.0});
              }),
              HasSubstr("the kernel matrix of mapper.rbf_residual for zone 'right_arm' is singular"));
  EXPECT_THAT(error_of([&] { LinearMapper().fit(suit.layout(), suit.babble(3, babbling), Kernel{.width = -1.0}); }),
              HasSubstr("the kernel width of mapper.linear for zone 'right_arm' must be a finite number at least 0"));
}

TEST(Kernel, NamesAndValues) {
  for (const auto& name : kernel_names()) EXPECT_EQ(kernel_name(parse_kernel_type(name)), name);
  EXPECT_EQ(error_of([] { (void)parse_kernel_type("gausian"); }),
            "unknown kernel 'gausian' (did you mean 'gaussian'?); the kernels are gaussian, multiquadric, "
            "inverse_multiquadric, thin_plate");
  EXPECT_DOUBLE_EQ(kernel_value({.type = KernelType::gaussian, .width = 2.0}, 2.0), std::exp(-1.0));
  EXPECT_DOUBLE_EQ(kernel_value({.type = KernelType::multiquadric, .width = 2.0}, 2.0), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(kernel_value({.type = KernelType::inverse_multiquadric, .width = 2.0}, 2.0), 1.0 / std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(kernel_value({.type = KernelType::thin_plate, .width = 2.0}, 4.0), 4.0 * std::log(2.0));
  EXPECT_EQ(kernel_value({.type = KernelType::thin_plate, .width = 2.0}, 0.0), 0.0);
  EXPECT_THAT(error_of([] { (void)kernel_value({}, 1.0); }), HasSubstr("needs a positive width"));
}

TEST(ZoneMapper, UnknownKindListsTheKinds) {
  EXPECT_EQ(make_mapper("rbf_residual")->kind(), "rbf_residual");
  EXPECT_EQ(
      error_of([] { (void)make_mapper("rbf_residul"); }),
      "unknown mapper kind 'rbf_residul' (did you mean 'rbf_residual'?); the kinds are linear, rbf, rbf_residual");
}

TEST(ZoneLayout, ValidationNamesTheZoneAndWhatIsWrong) {
  const SyntheticSuit suit(3, SuitOptions{});
  auto broken = [&](auto change) {
    ZoneLayout layout = suit.layout();
    change(layout);
    return error_of([&] { layout.validate(); });
  };
  EXPECT_EQ(broken([](ZoneLayout&) {}), "");
  EXPECT_EQ(broken([](ZoneLayout& l) { l.channels.clear(); }), "zone 'right_arm' has no channels");
  EXPECT_EQ(broken([](ZoneLayout& l) { l.channels[1] = l.channels[0]; }),
            "zone 'right_arm' names channel 'right_arm_0.Zrotation' twice");
  EXPECT_EQ(broken([](ZoneLayout& l) { l.defaults.pop_back(); }),
            "joint 'right_arm_2' of zone 'right_arm' has no default channel");
  EXPECT_EQ(broken([](ZoneLayout& l) { l.defaults[1].joint = "right_arm_0"; }),
            "joint 'right_arm_0' of zone 'right_arm' has 2 defaults");
  EXPECT_EQ(broken([](ZoneLayout& l) { l.defaults[0].channel = "head.Yrotation"; }),
            "the default of joint 'right_arm_0' in zone 'right_arm' reads channel 'head.Yrotation', which is not one "
            "of the zone's channels");
  EXPECT_EQ(broken([](ZoneLayout& l) { l.defaults[0].gain = 0.0; }),
            "the default of joint 'right_arm_0' in zone 'right_arm' needs a finite, non-zero gain and a finite offset");
  EXPECT_EQ(broken([](ZoneLayout& l) { l.defaults[0].joint = "left_arm_0"; }),
            "zone 'right_arm' has a default for joint 'left_arm_0', which is not one of its joints");
}
