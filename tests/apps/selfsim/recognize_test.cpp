// `selfsim recognize` as a user runs it: the virtual human's button scenario exported as
// BVH and retargeted onto Leo, and the same take as another tool would write it (Mixamo's
// names, Z up, metres): the presses come out as Leo's push and the wave (its raise and the
// waving) as its wave in both, one JSON object per chunk with the fields the README gives; a clip shorter than a
// chunk has no chunk and says so; an unknown matcher is refused naming the kinds.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "../../support/files.hpp"
#include "other_tool.hpp"
#include "run_cli.hpp"
#include "selfsim/mocap/bvh.hpp"

using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

using selfsim::cli_test::as_other_tool;
using selfsim::cli_test::run_cli;

const std::string kSource = SELFSIM_SOURCE_DIR;
const std::string kRobot =
    " --robot " + kSource + "/configs/robots/leo/leo.urdf --graph " + kSource + "/configs/robots/leo/posegraph.yaml";

std::vector<nlohmann::json> json_lines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.front() == '{') out.push_back(nlohmann::json::parse(line));
  }
  return out;
}

// The movements decided for the chunks that start within [from, to] s.
std::set<std::string> decided(const std::vector<nlohmann::json>& chunks, double from, double to) {
  std::set<std::string> out;
  for (const auto& c : chunks) {
    const double start = c["start"].get<double>();
    if (start >= from && start <= to) out.insert(c["movement"].is_null() ? "none" : c["movement"].get<std::string>());
  }
  return out;
}

class RecognizeCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = selfsim::test_support::scratch_dir("recognize");
    const auto exported =
        run_cli("bvh export " + kSource + "/configs/scenarios/buttons.yaml " + (dir_ / "take.bvh").string());
    ASSERT_EQ(exported.status, 0) << exported.text;
    std::ofstream(dir_ / "other.bvh") << as_other_tool(selfsim::mocap::BvhClip::load(dir_ / "take.bvh"));
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static inline fs::path dir_;
};

TEST_F(RecognizeCommand, ThePressesArePushesAndTheWaveIsAWaveWhoeverWroteTheFile) {
  for (const char* file : {"take.bvh", "other.bvh"}) {
    const auto r = run_cli("recognize " + (dir_ / file).string() + " --json" + kRobot);
    ASSERT_EQ(r.status, 0) << r.text;
    const auto chunks = json_lines(r.text);
    ASSERT_GE(chunks.size(), 6u) << r.text;
    for (const auto& c : chunks) {
      for (const char* key : {"start", "end", "movement", "parameters", "votes", "margin", "decided_at"}) {
        EXPECT_TRUE(c.contains(key)) << key << " in " << c.dump();
      }
      EXPECT_LE(c["start"].get<double>(), c["end"].get<double>());
    }
    // buttons.yaml: red pressed from about 0.5 s, green from 8.6 s; the wave from 15.5 s.
    EXPECT_EQ(decided(chunks, 0.3, 3.5), std::set<std::string>{"push"}) << file;
    EXPECT_EQ(decided(chunks, 8.5, 11.5), std::set<std::string>{"push"}) << file;
    // The raise and the waving; the hand's lowering after it (from 18.2 s) looks as much
    // like the return of a point as of a wave.
    EXPECT_EQ(decided(chunks, 15.3, 18.0), std::set<std::string>{"wave"}) << file;
  }
}

TEST_F(RecognizeCommand, TheTextOutputHasALinePerChunkAndASummary) {
  const auto r = run_cli("recognize " + (dir_ / "take.bvh").string() + " --matcher movement_axis" + kRobot);
  ASSERT_EQ(r.status, 0) << r.text;
  EXPECT_THAT(r.text, HasSubstr("chunks,"));
  EXPECT_THAT(r.text, HasSubstr("recognised as leo's own movements by movement_axis"));
  EXPECT_THAT(r.text, HasSubstr("decided at"));
}

TEST_F(RecognizeCommand, AClipShorterThanAChunkHasNoChunk) {
  auto clip = selfsim::mocap::BvhClip::load(dir_ / "take.bvh");
  std::string text = clip.to_text();
  // Keep ten frames (0.1 s).
  const auto at = text.find("Frames:");
  std::istringstream rest(text.substr(at));
  std::string line, out = text.substr(0, at);
  std::getline(rest, line);
  out += "Frames: 10\n";
  std::getline(rest, line);
  out += line + "\n";
  for (int i = 0; i < 10 && std::getline(rest, line); ++i) out += line + "\n";
  std::ofstream(dir_ / "short.bvh") << out;
  const auto r = run_cli("recognize " + (dir_ / "short.bvh").string() + kRobot);
  ASSERT_EQ(r.status, 0) << r.text;
  EXPECT_THAT(r.text, HasSubstr("0 chunks, 0 recognised"));
}

TEST_F(RecognizeCommand, AnUnknownMatcherIsRefusedNamingTheKinds) {
  const auto r = run_cli("recognize " + (dir_ / "take.bvh").string() + " --matcher hmm" + kRobot);
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.text, HasSubstr("no matcher kind 'hmm' (kinds: movement_axis, dtw)"));
}

}  // namespace
