// The body map's figures (issue 13): held-out joint RMS (degrees) and effector error (cm)
// of the linear, rbf and rbf_residual maps against the number of babbled poses, over
// seeded people and suits, each babbling the whole simulated session of
// configs/calibration.yaml (Leo through the guard, the virtual human imitating). Each
// zone babbles a 30-pose basis set (a maximin Latin hypercube over the region of Leo's
// own basis set, generated here into a copy of the pose graph) in a random order; the
// first N babbled poses train the maps for each N, and the zone's held-out poses of
// Leo's pose graph score them. Writes a CSV table and then times one calibration.
//   bench_calibration [--csv FILE] [--seeds N] [--benchmark_filter=...]
#include <benchmark/benchmark.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "selfsim/config/config.hpp"
#include "selfsim/events/event_log.hpp"
#include "selfsim/mapping/held_out_error.hpp"
#include "selfsim/mapping/zone_file.hpp"
#include "selfsim/mapping/zone_mapper.hpp"
#include "selfsim/robot/robot_model.hpp"
#include "selfsim/runtime/runtime.hpp"

namespace {

namespace fs = std::filesystem;
namespace mapping = selfsim::mapping;

const fs::path kSource = SELFSIM_SOURCE_DIR;
const std::vector<std::size_t> kPoseCounts = {3, 5, 9, 15, 30};

struct Range {
  std::string joint;
  double lo, hi;
};

// A maximin Latin hypercube of `n` poses over `ranges` whose poses pass `ok`.
std::vector<std::vector<double>> design(const std::vector<Range>& ranges, std::size_t n,
                                        const std::function<bool(const std::vector<double>&)>& ok) {
  std::mt19937_64 random(2026);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::vector<double>> best;
  double best_score = -1.0;
  for (int attempt = 0; attempt < 3000; ++attempt) {
    std::vector<std::vector<double>> columns;
    for (const auto& r : ranges) {
      std::vector<double> c(n);
      for (std::size_t i = 0; i < n; ++i) c[i] = (static_cast<double>(i) + unit(random)) / static_cast<double>(n);
      std::shuffle(c.begin(), c.end(), random);
      columns.push_back(std::move(c));
    }
    std::vector<std::vector<double>> poses(n, std::vector<double>(ranges.size()));
    bool all_ok = true;
    for (std::size_t i = 0; i < n && all_ok; ++i) {
      for (std::size_t k = 0; k < ranges.size(); ++k) {
        poses[i][k] = ranges[k].lo + (ranges[k].hi - ranges[k].lo) * columns[k][i];
      }
      all_ok = ok(poses[i]);
    }
    if (!all_ok) continue;
    double score = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        double d = 0;
        for (std::size_t k = 0; k < ranges.size(); ++k) d += std::pow(columns[k][i] - columns[k][j], 2);
        score = std::min(score, d);
      }
    }
    if (score > best_score) {
      best_score = score;
      best = poses;
    }
  }
  return best;
}

// Leo's pose graph with a 30-pose basis set for the right arm and the torso.
fs::path write_graph(const fs::path& dir) {
  YAML::Node root = YAML::LoadFile((kSource / "configs/robots/leo/posegraph.yaml").string());
  const auto add = [&](const std::string& zone, const std::vector<Range>& ranges,
                       const std::vector<std::vector<double>>& poses,
                       const std::function<void(YAML::Node&, const std::vector<double>&)>& extra) {
    YAML::Node list(YAML::NodeType::Sequence);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const std::string name = "bench_" + zone + "_" + std::to_string(i + 1);
      YAML::Node pose(YAML::NodeType::Map);
      for (std::size_t k = 0; k < ranges.size(); ++k) pose[ranges[k].joint] = poses[i][k];
      if (extra) extra(pose, poses[i]);
      root["poses"][name] = pose;
      list.push_back(name);
    }
    root["babbling"][zone] = list;
  };
  const std::vector<Range> arm = {{"right_shoulder_pitch", 0.3, 1.9}, {"right_shoulder_roll", 0.05, 1.2},
                                  {"right_shoulder_yaw", -0.4, 0.8},  {"right_elbow", 0.45, 1.85},
                                  {"right_wrist_roll", -0.8, 1.0},    {"right_wrist_pitch", -0.6, 1.1}};
  add("right_arm", arm,
      design(arm, 30, [](const auto& p) { return p[0] + p[3] >= 1.25 && !(p[1] < 0.3 && p[2] > 0.6); }), {});
  const std::vector<Range> torso = {{"torso_yaw", -0.24, 0.24}, {"torso_pitch", -0.15, 0.4}};
  add("torso", torso, design(torso, 30, [](const auto&) { return true; }), [](YAML::Node& pose, const auto& p) {
    if (p[1] > 0.1) pose["right_elbow"] = pose["left_elbow"] = 1.7;  // the hands above the table
  });
  YAML::Emitter out;
  out << root;
  const fs::path file = dir / "posegraph.yaml";
  std::ofstream(file) << out.c_str() << "\n";
  return file;
}

struct Babbled {
  std::vector<mapping::TrainingSample> basis, held_out;
  std::vector<Eigen::VectorXd> robot;  // per held-out sample
  double simulated_s = 0.0;
  std::vector<std::string> problems;  // refused motions, failed fits
};

Eigen::VectorXd vector_of(const nlohmann::json& j) {
  const auto v = j.get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// One person (suit, body and run drawn from `seed`) through one zone's babbling.
Babbled babble(const fs::path& graph, const std::string& zone, std::uint64_t seed, std::size_t poses) {
  selfsim::Config config = selfsim::load_config((kSource / "configs/calibration.yaml").string());
  std::mt19937_64 person(seed * 7919 + 1);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (auto& c : config.components) {
    if (c.type == "actions.motor_babbling") {
      selfsim::override_param(c, "graph", graph.string());
      selfsim::override_param(c, "zones", nlohmann::json::array({zone}));
      selfsim::override_param(c, "poses", poses);
      selfsim::override_param(c, "out", "");
    } else if (c.type == "motor.pose_graph") {
      selfsim::override_param(c, "graph", graph.string());
    } else if (c.type == "sensor.virtual_human") {
      selfsim::override_param(c, "suit", {{"seed", seed}});
      selfsim::override_param(c, "body",
                              {{"torso", 0.52 + 0.04 * unit(person)},
                               {"upper_arm", 0.30 + 0.03 * unit(person)},
                               {"forearm", 0.27 + 0.03 * unit(person)},
                               {"hand", 0.18 + 0.02 * unit(person)}});
    }
  }
  selfsim::EventLog events;
  Babbled out;
  events.add_listener([&](const selfsim::Event& e) {
    out.simulated_s = e.t;
    if (e.type == "babbling_motion_failed" || e.type == "calibration_failed" || e.type == "component_failed") {
      out.problems.push_back(e.type + ": " + e.payload.dump());
    }
    if (e.type != "babbling_sample") return;
    mapping::TrainingSample s{vector_of(e.payload["reading"]), vector_of(e.payload["joints"])};
    if (e.payload["held_out"].get<bool>()) {
      out.held_out.push_back(std::move(s));
      out.robot.push_back(vector_of(e.payload["robot"]));
    } else {
      out.basis.push_back(std::move(s));
    }
  });
  selfsim::RuntimeOptions options;
  options.seed = seed;
  selfsim::Runtime runtime(std::move(config), events, options);
  runtime.prepare();
  runtime.run();
  return out;
}

struct Cell {
  std::vector<double> rms, ee;
  std::size_t failed = 0;  // seeds the mapper could not be fitted for (too few poses)
};

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? NAN : s / static_cast<double>(v.size());
}
double spread(const std::vector<double>& v) {
  if (v.size() < 2) return NAN;
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

void write_figures(const std::string& csv, int seeds) {
  const fs::path dir = fs::temp_directory_path() / ("selfsim_calibration_bench_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path graph = write_graph(dir);
  const auto model = selfsim::robot::RobotModel::load(kSource / "configs/robots/leo/leo.urdf");
  const auto zones = mapping::load_zones(kSource / "configs/robots/leo/body_zones.yaml");
  std::map<std::tuple<std::string, std::string, std::size_t>, Cell> table;
  double simulated = 0.0;
  for (const std::string zone : {"right_arm", "torso"}) {
    const mapping::ZoneDefinition& definition = mapping::find_zone(zones, zone, "body_zones.yaml");
    for (int seed = 1; seed <= seeds; ++seed) {
      std::cerr << "\r" << zone << ": person " << seed << "/" << seeds << std::flush;
      const Babbled b = babble(graph, zone, static_cast<std::uint64_t>(seed), 30);
      simulated += b.simulated_s;
      for (const auto& p : b.problems) std::cerr << "\n" << zone << ", person " << seed << ": " << p << "\n";
      for (const std::size_t n : kPoseCounts) {
        if (n > b.basis.size()) continue;
        const std::vector<mapping::TrainingSample> first(b.basis.begin(), b.basis.begin() + static_cast<long>(n));
        for (const auto& kind : mapping::mapper_kinds()) {
          Cell& cell = table[{zone, kind, n}];
          try {
            auto mapper = mapping::make_mapper(kind);
            (void)mapper->fit(definition.layout, first);
            const auto e = mapping::held_out_error(*mapper, definition, b.held_out, b.robot, model);
            cell.rms.push_back(e.rms_deg);
            cell.ee.push_back(e.ee_cm);
          } catch (const selfsim::Error&) {
            ++cell.failed;
          }
        }
      }
    }
    std::cerr << "\n";
  }
  std::ofstream out(csv);
  out << "zone,mapper,poses,people,rms_deg,rms_deg_sd,ee_cm,ee_cm_sd,not_fitted\n";
  std::cout << "zone       mapper         poses  people  rms_deg (sd)    ee_cm (sd)   not fitted\n";
  for (const auto& [key, cell] : table) {
    const auto& [zone, kind, n] = key;
    out << zone << "," << kind << "," << n << "," << cell.rms.size() << "," << mean(cell.rms) << "," << spread(cell.rms)
        << "," << mean(cell.ee) << "," << spread(cell.ee) << "," << cell.failed << "\n";
    char line[160];
    std::snprintf(line, sizeof line, "%-10s %-14s %5zu  %6zu  %6.2f (%4.2f)  %6.2f (%4.2f)  %zu\n", zone.c_str(),
                  kind.c_str(), n, cell.rms.size(), mean(cell.rms), spread(cell.rms), mean(cell.ee), spread(cell.ee),
                  cell.failed);
    std::cout << line;
  }
  std::cout << "wrote " << csv << " (" << seeds << " people per zone, " << simulated / 60.0
            << " simulated minutes of babbling)\n";
  fs::remove_all(dir);
}

// One whole right-arm calibration (15 poses, 6 held out) of configs/calibration.yaml.
void BM_CalibrateRightArm(benchmark::State& state) {
  const fs::path dir = fs::temp_directory_path() / ("selfsim_calibration_bm_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "posegraph.yaml") << std::ifstream(kSource / "configs/robots/leo/posegraph.yaml").rdbuf();
  double simulated = 0.0;
  for (auto _ : state) {
    const Babbled b = babble(dir / "posegraph.yaml", "right_arm", 1, 0);
    simulated = b.simulated_s;
    benchmark::DoNotOptimize(b.basis.data());
  }
  state.counters["simulated_s"] = simulated;
  fs::remove_all(dir);
}
BENCHMARK(BM_CalibrateRightArm)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

int main(int argc, char** argv) {
  std::string csv = "calibration_figures.csv";
  int seeds = 20;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--csv" && i + 1 < argc) {
      csv = argv[++i];
    } else if (a == "--seeds" && i + 1 < argc) {
      seeds = std::stoi(argv[++i]);
    } else {
      rest.push_back(argv[i]);
    }
  }
  if (seeds < 1) {
    std::cerr << "bench_calibration: --seeds must be at least 1\n";
    return 1;
  }
  write_figures(csv, seeds);
  int count = static_cast<int>(rest.size());
  benchmark::Initialize(&count, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
