// The face map's figure (issue 13): each face region's mapped joint error with the
// contingency detector on and off, over seeded people. Each person babbles the whole
// simulated session of configs/face_calibration.yaml (Leo babbling its face region by
// region through the guard, the virtual human imitating as people do: each region late
// and only now and then, sometimes only the mouth, sometimes moving without imitating).
// The session's contingent samples train one FaceNetwork per region ("on"), its
// end-of-hold samples another ("off"). Then the same person (the same seed: the same
// gains and delays) babbles again imitating every pose and never distracted, and the end
// of each of those holds scores both maps: the error of each joint as a share of that
// joint's range over the region's basis poses, RMS over the joints and poses, in percent.
//   bench_face_calibration [--csv FILE] [--seeds N] [--rounds N] [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "selfsim/config/config.hpp"
#include "selfsim/events/event_log.hpp"
#include "selfsim/mapping/face_network.hpp"
#include "selfsim/runtime/runtime.hpp"

namespace {

namespace fs = std::filesystem;
namespace mapping = selfsim::mapping;

const fs::path kSource = SELFSIM_SOURCE_DIR;
const std::vector<std::string> kRegions = {"right_eye_brow", "left_eye_brow", "mouth"};

struct Sample {
  Eigen::VectorXd features, joints;
};

struct Session {
  std::map<std::string, std::vector<Sample>> contingent, held;
  double simulated_s = 0.0;
  std::vector<std::string> problems;
};

Eigen::VectorXd vector_of(const nlohmann::json& j) {
  const auto v = j.get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// One person's face babbling. `faithful`: the person imitates every region of every pose
// and is never distracted (the same person otherwise: the seed draws its gains and delays).
Session babble(std::uint64_t seed, int rounds, bool faithful) {
  selfsim::Config config = selfsim::load_config((kSource / "configs/face_calibration.yaml").string());
  for (auto& c : config.components) {
    if (c.type == "actions.face_babbling") {
      selfsim::override_param(c, "out", "");
      selfsim::override_param(c, "rounds", rounds);
    } else if (c.type == "sensor.virtual_human" && faithful) {
      nlohmann::json everyone = nlohmann::json::object();
      for (const auto& r : kRegions) everyone[r] = 1.0;
      selfsim::override_param(c, "face_imitation",
                              {{"probability", everyone}, {"mouth_only", 0.0}, {"distraction_rate", 0.0}});
    }
  }
  selfsim::EventLog events;
  Session out;
  events.add_listener([&](const selfsim::Event& e) {
    out.simulated_s = e.t;
    if (e.type == "babbling_motion_failed" || e.type == "component_failed") {
      out.problems.push_back(e.type + ": " + e.payload.dump());
    }
    if (e.type != "face_babbling_sample") return;
    Sample s{vector_of(e.payload["features"]), vector_of(e.payload["joints"])};
    const std::string region = e.payload["region"].get<std::string>();
    (e.payload["kind"] == "contingent" ? out.contingent : out.held)[region].push_back(std::move(s));
  });
  selfsim::RuntimeOptions options;
  options.seed = seed;
  selfsim::Runtime runtime(std::move(config), events, options);
  runtime.prepare();
  runtime.run();
  return out;
}

// A region's network fitted to `training`, scored on `test`: RMS over joints and samples
// of the error as a share of each joint's range over the test poses (percent).
std::optional<double> score(const std::vector<Sample>& training, const std::vector<Sample>& test) {
  if (training.size() < 2 || test.empty()) return std::nullopt;
  const auto inputs = training.front().features.size(), outputs = training.front().joints.size();
  Eigen::MatrixXd x(inputs, static_cast<Eigen::Index>(training.size())), y(outputs, x.cols());
  for (std::size_t i = 0; i < training.size(); ++i) {
    x.col(static_cast<Eigen::Index>(i)) = training[i].features;
    y.col(static_cast<Eigen::Index>(i)) = training[i].joints;
  }
  mapping::FaceNetwork network;
  (void)network.fit(x, y);
  Eigen::VectorXd lo = test.front().joints, hi = lo;
  for (const auto& s : test) {
    lo = lo.cwiseMin(s.joints);
    hi = hi.cwiseMax(s.joints);
  }
  const Eigen::VectorXd range = hi - lo;
  Eigen::VectorXd mapped(outputs);
  double sum = 0.0;
  std::size_t count = 0;
  for (const auto& s : test) {
    network.map(s.features, mapped);
    for (Eigen::Index j = 0; j < outputs; ++j) {
      if (!(range[j] > 1e-9)) continue;  // a joint the poses never move
      sum += std::pow((mapped[j] - s.joints[j]) / range[j], 2);
      ++count;
    }
  }
  return count == 0 ? std::nullopt : std::optional<double>(100.0 * std::sqrt(sum / static_cast<double>(count)));
}

struct Cell {
  std::vector<double> error;
  std::size_t samples = 0, sessions = 0, not_fitted = 0;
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

void write_figure(const std::string& csv, int seeds, int rounds) {
  std::map<std::pair<std::string, std::string>, Cell> table;  // (region, detector)
  double simulated = 0.0;
  for (int seed = 1; seed <= seeds; ++seed) {
    std::cerr << "\rperson " << seed << "/" << seeds << std::flush;
    const Session training = babble(static_cast<std::uint64_t>(seed), rounds, false);
    const Session test = babble(static_cast<std::uint64_t>(seed), 1, true);
    simulated += training.simulated_s + test.simulated_s;
    for (const auto& p : training.problems) std::cerr << "\nperson " << seed << ": " << p << "\n";
    for (const auto& region : kRegions) {
      const auto held_test = test.held.find(region);
      const std::vector<Sample> none;
      const std::vector<Sample>& scored = held_test == test.held.end() ? none : held_test->second;
      for (const std::string detector : {"on", "off"}) {
        const auto& source = detector == "on" ? training.contingent : training.held;
        const auto found = source.find(region);
        const std::vector<Sample>& samples = found == source.end() ? none : found->second;
        Cell& cell = table[{region, detector}];
        ++cell.sessions;
        cell.samples += samples.size();
        if (const auto e = score(samples, scored)) {
          cell.error.push_back(*e);
        } else {
          ++cell.not_fitted;
        }
      }
    }
  }
  std::cerr << "\n";
  std::ofstream out(csv);
  out << "region,detector,people,fitted,samples_per_person,error_pct,error_pct_sd\n";
  std::cout << "region           detector  people  fitted  samples  error % of range (sd)\n";
  for (const auto& region : kRegions) {
    for (const std::string detector : {"on", "off"}) {
      const Cell& cell = table[{region, detector}];
      const double per_person = static_cast<double>(cell.samples) / static_cast<double>(cell.sessions);
      out << region << "," << detector << "," << cell.sessions << "," << cell.error.size() << "," << per_person << ","
          << mean(cell.error) << "," << spread(cell.error) << "\n";
      char line[160];
      std::snprintf(line, sizeof line, "%-16s %-8s  %6zu  %6zu  %7.1f  %6.1f (%4.1f)\n", region.c_str(),
                    detector.c_str(), cell.sessions, cell.error.size(), per_person, mean(cell.error),
                    spread(cell.error));
      std::cout << line;
    }
  }
  std::cout << "wrote " << csv << " (" << seeds << " people, " << rounds << " rounds of each region's basis poses, "
            << simulated / 60.0 << " simulated minutes of babbling)\n";
}

// One whole face calibration (three regions, five rounds) of configs/face_calibration.yaml.
void BM_FaceCalibration(benchmark::State& state) {
  double simulated = 0.0;
  for (auto _ : state) {
    const Session s = babble(1, 5, false);
    simulated = s.simulated_s;
    benchmark::DoNotOptimize(s.held.size());
  }
  state.counters["simulated_s"] = simulated;
}
BENCHMARK(BM_FaceCalibration)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

int main(int argc, char** argv) {
  std::string csv = "face_calibration_figure.csv";
  int seeds = 20, rounds = 5;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--csv" && i + 1 < argc) {
      csv = argv[++i];
    } else if (a == "--seeds" && i + 1 < argc) {
      seeds = std::stoi(argv[++i]);
    } else if (a == "--rounds" && i + 1 < argc) {
      rounds = std::stoi(argv[++i]);
    } else {
      rest.push_back(argv[i]);
    }
  }
  if (seeds < 1 || rounds < 1) {
    std::cerr << "bench_face_calibration: --seeds and --rounds must be at least 1\n";
    return 1;
  }
  write_figure(csv, seeds, rounds);
  int count = static_cast<int>(rest.size());
  benchmark::Initialize(&count, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
