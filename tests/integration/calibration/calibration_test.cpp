// configs/calibration.yaml with two zones in one run: Leo babbles the torso, then the left
// arm, through the guard while the virtual human imitates; each zone gets its own map,
// saved where `out` says and scored on its own held-out poses; the run ends by itself.
#include <gtest/gtest.h>

#include <filesystem>

#include "../../support/events.hpp"
#include "../../support/files.hpp"
#include "selfsim/config/config.hpp"
#include "selfsim/events/event_log.hpp"
#include "selfsim/mapping/mapping_file.hpp"
#include "selfsim/runtime/runtime.hpp"

using namespace selfsim;
using test_support::of_type;

TEST(Calibration, EachZoneOfOneRunGetsItsOwnMapAndScore) {
  const auto dir = test_support::scratch_dir("calibration");
  Config config = load_config(std::string(SELFSIM_SOURCE_DIR) + "/configs/calibration.yaml");
  for (auto& c : config.components) {
    if (c.type != "actions.motor_babbling") continue;
    override_param(c, "zones", nlohmann::json::array({"torso", "left_arm"}));
    override_param(c, "poses", 6);
    override_param(c, "out", (dir / "{zone}.yaml").string());
  }
  EventLog log;
  log.keep_in_memory();
  Runtime runtime(std::move(config), log);
  runtime.run();
  const auto results = of_type(log.events(), "calibration_result");
  ASSERT_EQ(results.size(), 2u) << "failed: " << of_type(log.events(), "calibration_failed").size();
  EXPECT_EQ(results[0].payload["zone"], "torso");
  EXPECT_EQ(results[1].payload["zone"], "left_arm");
  for (const auto& r : results) {
    const std::string zone = r.payload["zone"];
    EXPECT_EQ(r.payload["poses"], 6) << zone;
    EXPECT_EQ(r.payload["held_out"], zone == "torso" ? 4 : 6);
    EXPECT_LT(r.payload["rms_deg"].get<double>(), 3.0) << zone;
    const auto map = mapping::load_mapping(dir / (zone + ".yaml"));
    EXPECT_EQ(map->layout().zone, zone);
    EXPECT_EQ(map->samples(), 6u);
  }
  EXPECT_EQ(of_type(log.events(), "babbling_finished").size(), 1u);
  EXPECT_EQ(of_type(log.events(), "run_stop_requested").size(), 1u) << "the babbling ends the run";
  std::filesystem::remove_all(dir);
}
