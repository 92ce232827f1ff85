// The bus: typed channels, latest value and this tick's events, wiring checks.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "selfsim/bus/bus.hpp"

using namespace selfsim;

TEST(Bus, LatestValueAndEventsOfThisTick) {
  Bus bus;
  auto out = bus.produce<double>("sensor", "x");
  auto in = bus.consume<double>("percept", "x");
  EXPECT_FALSE(in.has_value());
  bus.begin_tick(0);
  out.publish(1.5);
  out.post(10.0);
  out.post(11.0);
  ASSERT_TRUE(in.has_value());
  EXPECT_DOUBLE_EQ(*in.latest(), 1.5);
  EXPECT_THAT(std::vector<double>(in.events().begin(), in.events().end()), ::testing::ElementsAre(10.0, 11.0));
  EXPECT_EQ(in.version(), 1u);
  bus.begin_tick(1);
  EXPECT_TRUE(in.events().empty());     // events last one tick
  EXPECT_DOUBLE_EQ(*in.latest(), 1.5);  // the latest value stays
  EXPECT_EQ(in.updated_tick(), 0u);
}

TEST(Bus, TypeMismatchIsRefusedNamingBothSides) {
  Bus bus;
  (void)bus.produce<double>("sensor", "x");
  try {
    (void)bus.consume<int>("percept", "x");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("component 'percept' uses channel 'x' with type"));
  }
}

TEST(Bus, SecondProducerIsRefused) {
  Bus bus;
  (void)bus.produce<double>("a", "x");
  EXPECT_THROW((void)bus.produce<double>("b", "x"), Error);
}

TEST(Bus, WiringErrorsNameConsumerAndSuggestProducedChannel) {
  Bus bus;
  (void)bus.produce<double>("sensor", "joint_state");
  (void)bus.consume<double>("mapper", "joint_stat");
  (void)bus.consume<double>("viewer", "camera", /*optional=*/true);
  auto errors = bus.wiring_errors();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0],
            "component 'mapper' consumes channel 'joint_stat', but no component produces it "
            "(did you mean 'joint_state'?)");
}

namespace {
// Two plugins may each have a "(anonymous namespace)::Reading": the same mangled name, so the
// bus, which matches types by name, would cast one into the other.
struct Reading {
  double value = 0;
};
}  // namespace

TEST(Bus, ATypeInAnAnonymousNamespaceIsRefusedOnEitherEnd) {
  Bus bus;
  try {
    (void)bus.produce<Reading>("sensor", "reading");
    FAIL() << "an anonymous-namespace type was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("component 'sensor' produces channel 'reading' with the type "
                                               "(anonymous namespace)::Reading, which is declared in an anonymous "
                                               "namespace; declare it in a named namespace"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("two plugins' anonymous-namespace types of the same name would be "
                                               "confused with each other"));
  }
  EXPECT_THAT([&] { (void)bus.consume<std::vector<Reading>>("percept", "readings"); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr(
                  "component 'percept' consumes channel 'readings' with the type std::vector<(anonymous "
                  "namespace)::Reading")));
  EXPECT_TRUE(bus.channel_names().empty());  // nothing was declared
  EXPECT_TRUE(bus.producers().empty());
  EXPECT_TRUE(bus.consumers().empty());
}
