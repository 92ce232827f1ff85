// The recognition benchmark (issue 14): seeded runs of configs/recognition.yaml, each a
// different virtual human (body proportions, suit offsets, gains, cross-talk and noise, the
// seed's) playing the button scenario through Leo's learned body maps, with segmenter.pause
// and both matchers. Each of the person's motions is a trial, labelled with the movement of
// Leo's it is (the table below: the virtual human's motion names are not Leo's) or as a
// motion outside Leo's repertoire. For each matcher: accuracy at the end of the motion (the
// decision on its longest chunk), when a third and when half of it has been seen (the
// decision taken by then, else the movement leading then), false accepts on motions
// outside the repertoire, mean decision latency from the motion's onset; and the
// segmenter's pause-boundary precision and recall within 100 ms of the scenario's
// boundaries (each motion's start and end, and the start and end of a press's hold). Writes a CSV table and a
// confusion-matrix picture per matcher, then times one run.
//   bench_recognition [--csv FILE] [--png PREFIX] [--seeds N] [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "selfsim/config/config.hpp"
#include "selfsim/events/event_log.hpp"
#include "selfsim/runtime/runtime.hpp"

namespace {

const std::string kConfig = std::string(SELFSIM_SOURCE_DIR) + "/configs/recognition.yaml";
const std::vector<std::string> kMatchers{"dtw", "movement_axis"};
// The virtual human's motions as Leo's movements; "" for a motion outside Leo's repertoire.
const std::map<std::string, std::string> kLabel{
    {"press", "push"}, {"wave", "wave"}, {"point", "point"}, {"press_air", ""}};
const std::vector<std::string> kTruthRows{"push", "wave", "point", "outside"};
const std::vector<std::string> kDecisionColumns{"push", "point", "wave", "reach", "nod", "shrug", "none"};

struct Trial {
  std::string motion, label;  // label "" : outside the repertoire
  double start = 0.0, end = 0.0;
  std::vector<std::pair<double, double>> holds;  // a press's stillness on the cap: a pause inside
};

struct ChunkWord {
  std::uint64_t chunk = 0;
  double start = 0.0, end = 0.0;
  std::string decided;                                     // "" : none
  std::optional<double> decided_at;                        // a motion_recognized's
  std::vector<std::pair<double, std::string>> candidates;  // (t, movement or "")
};

struct Run {
  std::vector<Trial> trials;
  std::map<std::string, std::vector<ChunkWord>> chunks;  // per matcher
  std::vector<std::pair<double, double>> segments;       // the segmenter's chunks
};

std::string movement_of(const nlohmann::json& j) { return j.is_null() ? "" : j.get<std::string>(); }

Run run_once(std::uint64_t seed) {
  selfsim::EventLog log;
  log.keep_in_memory();
  auto config = selfsim::load_config(kConfig);
  config.seed = seed;
  selfsim::Runtime runtime(std::move(config), log);
  runtime.run();
  Run r;
  std::map<std::string, std::map<std::uint64_t, ChunkWord>> words;
  for (const auto& e : log.events()) {
    const auto& p = e.payload;
    if (e.type == "human_motion_started") {
      const auto motion = p.value("motion", "");
      if (kLabel.count(motion) == 0) continue;
      Trial trial{motion, kLabel.at(motion), p["start"].get<double>(), p["planned_end"].get<double>(), {}};
      for (const auto& h : p.value("holds", nlohmann::json::array())) {
        trial.holds.emplace_back(h[0].get<double>(), h[1].get<double>());
      }
      r.trials.push_back(std::move(trial));
    } else if (e.type == "motion_paused") {
      r.segments.emplace_back(p["start"].get<double>(), p["end"].get<double>());
    } else if (e.type == "motion_candidate" || e.type == "motion_recognized" || e.type == "motion_judged") {
      auto& w = words[p["matcher"].get<std::string>()][p["chunk"].get<std::uint64_t>()];
      w.chunk = p["chunk"].get<std::uint64_t>();
      if (e.type == "motion_candidate") w.candidates.emplace_back(e.t, movement_of(p["movement"]));
      if (e.type == "motion_recognized") w.decided_at = p["decided_at"].get<double>();
      if (e.type == "motion_judged") {
        w.start = p["start"].get<double>();
        w.end = p["end"].get<double>();
        w.decided = movement_of(p["decided"]);
      }
    }
  }
  for (auto& [matcher, by_chunk] : words) {
    for (auto& [id, w] : by_chunk) r.chunks[matcher].push_back(w);
  }
  return r;
}

// What a matcher said about a trial at time t: in the latest of the trial's chunks that
// began by then, the decision if it was taken by then (a decision stands through the pause
// after its chunk), else the movement leading then.
std::string said_at(const std::vector<const ChunkWord*>& chunks, double t) {
  const ChunkWord* latest = nullptr;
  for (const auto* c : chunks) {
    if (c->start <= t && (!latest || c->start > latest->start)) latest = c;
  }
  if (!latest) return "";
  if (latest->decided_at && *latest->decided_at <= t) return latest->decided;
  if (t > latest->end) return latest->decided;
  std::string leading;
  for (const auto& [when, movement] : latest->candidates) {
    if (when <= t) leading = movement;
  }
  return leading;
}

// The trial's chunks: those that start within its motion.
std::vector<const ChunkWord*> chunks_of(const std::vector<ChunkWord>& chunks, const Trial& trial) {
  std::vector<const ChunkWord*> out;
  for (const auto& c : chunks) {
    if (c.start >= trial.start - 0.3 && c.start <= trial.end) out.push_back(&c);
  }
  return out;
}

struct Score {
  int trials = 0, end = 0, third = 0, half = 0, decided = 0;
  double latency = 0.0;
};

void write_results(const std::string& csv_file, const std::string& png_prefix, int seeds) {
  std::map<std::string, std::map<std::string, Score>> scores;  // matcher -> label ("" outside)
  std::map<std::string, std::map<std::string, std::map<std::string, int>>> confusion;
  int boundaries = 0, found = 0, cuts = 0, true_cuts = 0;
  for (int s = 1; s <= seeds; ++s) {
    if (s % 10 == 0 || s == seeds)
      std::cerr << "bench_recognition: " << s << " of " << seeds << " people\r" << std::flush;
    const Run run = run_once(static_cast<std::uint64_t>(s));
    std::vector<double> truth_edges;
    for (const auto& t : run.trials) {
      truth_edges.insert(truth_edges.end(), {t.start, t.end});
      for (const auto& [a, b] : t.holds) truth_edges.insert(truth_edges.end(), {a, b});
    }
    std::vector<double> cut_edges;
    for (const auto& [a, b] : run.segments) cut_edges.insert(cut_edges.end(), {a, b});
    const auto near = [](const std::vector<double>& set, double x) {
      return std::any_of(set.begin(), set.end(), [&](double y) { return std::abs(x - y) <= 0.1; });
    };
    for (double e : truth_edges) boundaries += 1, found += near(cut_edges, e) ? 1 : 0;
    for (double e : cut_edges) cuts += 1, true_cuts += near(truth_edges, e) ? 1 : 0;
    for (const auto& matcher : kMatchers) {
      const auto it = run.chunks.find(matcher);
      const std::vector<ChunkWord> none;
      const auto& chunks = it == run.chunks.end() ? none : it->second;
      for (const auto& trial : run.trials) {
        Score& sc = scores[matcher][trial.label];
        ++sc.trials;
        const auto mine = chunks_of(chunks, trial);
        const ChunkWord* longest = nullptr;
        for (const auto* c : mine) {
          if (!longest || c->end - c->start > longest->end - longest->start) longest = c;
        }
        const std::string at_end = longest ? longest->decided : "";
        const std::string row = trial.label.empty() ? "outside" : trial.label;
        confusion[matcher][row][at_end.empty() ? "none" : at_end] += 1;
        if (trial.label.empty()) {
          // A false accept: any chunk of the motion taken for one of Leo's movements.
          const bool accepted =
              std::any_of(mine.begin(), mine.end(), [](const ChunkWord* c) { return !c->decided.empty(); });
          sc.end += accepted ? 1 : 0;
          continue;
        }
        sc.end += at_end == trial.label ? 1 : 0;
        const double span = trial.end - trial.start;
        sc.third += said_at(mine, trial.start + span / 3.0) == trial.label ? 1 : 0;
        sc.half += said_at(mine, trial.start + span / 2.0) == trial.label ? 1 : 0;
        if (longest && longest->decided == trial.label && longest->decided_at) {
          ++sc.decided;
          sc.latency += *longest->decided_at - trial.start;
        }
      }
    }
  }
  std::cerr << "\n";
  std::ofstream csv(csv_file);
  csv << "matcher,motion,trials,accuracy_end,accuracy_third,accuracy_half,false_accepts,mean_latency_s\n";
  const auto pct = [](int n, int d) { return d == 0 ? 0.0 : 100.0 * n / d; };
  std::printf("%-14s %-8s %7s %9s %9s %9s %12s %10s\n", "matcher", "motion", "trials", "end %", "third %", "half %",
              "false acc %", "latency s");
  for (const auto& matcher : kMatchers) {
    Score all;
    for (const auto& [label, sc] : scores[matcher]) {
      const std::string name = label.empty() ? "outside" : label;
      if (label.empty()) {
        csv << matcher << "," << name << "," << sc.trials << ",,,," << pct(sc.end, sc.trials) << ",\n";
        std::printf("%-14s %-8s %7d %9s %9s %9s %12.1f %10s\n", matcher.c_str(), name.c_str(), sc.trials, "", "", "",
                    pct(sc.end, sc.trials), "");
        continue;
      }
      all.trials += sc.trials, all.end += sc.end, all.third += sc.third, all.half += sc.half;
      all.decided += sc.decided, all.latency += sc.latency;
      const double latency = sc.decided ? sc.latency / sc.decided : 0.0;
      csv << matcher << "," << name << "," << sc.trials << "," << pct(sc.end, sc.trials) << ","
          << pct(sc.third, sc.trials) << "," << pct(sc.half, sc.trials) << ",," << latency << "\n";
      std::printf("%-14s %-8s %7d %9.1f %9.1f %9.1f %12s %10.2f\n", matcher.c_str(), name.c_str(), sc.trials,
                  pct(sc.end, sc.trials), pct(sc.third, sc.trials), pct(sc.half, sc.trials), "", latency);
    }
    const double latency = all.decided ? all.latency / all.decided : 0.0;
    csv << matcher << ",all," << all.trials << "," << pct(all.end, all.trials) << "," << pct(all.third, all.trials)
        << "," << pct(all.half, all.trials) << ",," << latency << "\n";
    std::printf("%-14s %-8s %7d %9.1f %9.1f %9.1f %12s %10.2f\n", matcher.c_str(), "all", all.trials,
                pct(all.end, all.trials), pct(all.third, all.trials), pct(all.half, all.trials), "", latency);
  }
  csv << "segmenter,boundaries,,"
      << "precision," << pct(true_cuts, cuts) << ",recall," << pct(found, boundaries) << ",\n";
  std::printf("segmenter: boundary precision %.1f %% (%d cuts), recall %.1f %% (%d boundaries), within 100 ms\n",
              pct(true_cuts, cuts), cuts, pct(found, boundaries), boundaries);
  std::printf("wrote %s\n", csv_file.c_str());

  // The confusion matrices: rows what the person did, columns what the matcher decided.
  for (const auto& matcher : kMatchers) {
    const int cell = 70, left = 110, top = 60;
    cv::Mat image(top + cell * static_cast<int>(kTruthRows.size()) + 40,
                  left + cell * static_cast<int>(kDecisionColumns.size()) + 20, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(image, "matcher." + matcher + ": decided (columns) for what the person did (rows)", {10, 25},
                cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
    for (std::size_t r = 0; r < kTruthRows.size(); ++r) {
      int total = 0;
      for (const auto& c : kDecisionColumns) total += confusion[matcher][kTruthRows[r]][c];
      cv::putText(image, kTruthRows[r], {10, top + cell * static_cast<int>(r) + cell / 2 + 5}, cv::FONT_HERSHEY_SIMPLEX,
                  0.5, {0, 0, 0}, 1, cv::LINE_AA);
      for (std::size_t c = 0; c < kDecisionColumns.size(); ++c) {
        const int n = confusion[matcher][kTruthRows[r]][kDecisionColumns[c]];
        const double share = total ? static_cast<double>(n) / total : 0.0;
        const cv::Point a(left + cell * static_cast<int>(c), top + cell * static_cast<int>(r));
        const auto shade = static_cast<int>(255 * (1.0 - share));
        cv::rectangle(image, a, a + cv::Point(cell - 2, cell - 2), cv::Scalar(255, shade, shade), cv::FILLED);
        cv::putText(image, std::to_string(n), a + cv::Point(12, cell / 2 + 5), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                    share > 0.5 ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
        if (r == 0) {
          cv::putText(image, kDecisionColumns[c], {a.x + 5, top - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1,
                      cv::LINE_AA);
        }
      }
    }
    const std::string png = png_prefix + "_" + matcher + ".png";
    cv::imwrite(png, image);
    std::printf("wrote %s\n", png.c_str());
  }
}

void BM_RecognitionRun(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(run_once(7).trials.size());
}
BENCHMARK(BM_RecognitionRun)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

int main(int argc, char** argv) {
  std::string csv = "recognition.csv", png = "recognition_confusion";
  int seeds = 200;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--csv" && i + 1 < argc) {
      csv = argv[++i];
    } else if (a == "--png" && i + 1 < argc) {
      png = argv[++i];
    } else if (a == "--seeds" && i + 1 < argc) {
      seeds = std::stoi(argv[++i]);
    } else {
      rest.push_back(argv[i]);
    }
  }
  if (seeds < 1) {
    std::cerr << "bench_recognition: --seeds must be at least 1\n";
    return 1;
  }
  write_results(csv, png, seeds);
  int count = static_cast<int>(rest.size());
  benchmark::Initialize(&count, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
