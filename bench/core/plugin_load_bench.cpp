// Plugin load + register time, per plugin, for 1 and for 20 plugins.
//
// What one iteration measures: a fresh selfsim::Registry and selfsim::PluginLoader, then
// PluginLoader::load() of N distinct plugin files (bench_plugin.cpp built 20 times into
// SELFSIM_BENCH_PLUGIN_DIR). load() is the whole path a config's `plugins:` list takes:
// path normalisation, the file checks (exists, not a folder, ELF magic), dlopen(RTLD_NOW |
// RTLD_LOCAL), dlsym of the entry point, the manifest checks, the register function
// (3 types, 2-4 parameters each) and Registry::commit. The reported time (manual timing,
// wall clock; also the `us_per_plugin` counter, with `cpu_us_per_plugin` for this thread's
// CPU time, which a busy machine does not inflate) covers exactly that. Destroying the
// loader and registry afterwards, which drops the last owner of each Library and so
// dlclose()s it, is timed separately and reported as the `us_per_unload` counter.
//
// Because the registry is new each iteration and nothing else in the process holds the
// libraries, every iteration is a real dlopen and dlclose of each file: the file's pages
// stay in the page cache, but it is mapped, relocated and unmapped again each time. The
// `still_mapped` counter checks that (dlopen with RTLD_NOLOAD after the release): if a
// plugin ever becomes undeletable (e.g. STB_GNU_UNIQUE symbols), it turns non-zero and the
// figures become the cheaper reopen-of-a-resident-library path. The first open of a file
// (cold page cache, first mapping) is not measured.
#include <benchmark/benchmark.h>
#include <dlfcn.h>
#include <time.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "selfsim/plugin/loader.hpp"
#include "selfsim/registry/registry.hpp"

#ifndef SELFSIM_BENCH_PLUGIN_DIR
#error "SELFSIM_BENCH_PLUGIN_DIR must name the folder with selfsim_bench_N.so"
#endif

namespace {

using Clock = std::chrono::steady_clock;

// CPU time of this thread (user + kernel), in seconds: unlike the wall clock, not inflated
// when other processes take the machine's cores.
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

constexpr int kPluginsBuilt = 20;  // bench/core/CMakeLists.txt builds bench_1 .. bench_20
constexpr std::size_t kTypesPerPlugin = 3;

std::vector<std::string> plugin_files(int count) {
  std::vector<std::string> files;
  for (int i = 1; i <= count; ++i) {
    files.push_back(std::string(SELFSIM_BENCH_PLUGIN_DIR) + "/" +
                    selfsim::PluginLoader::file_name_for("bench_" + std::to_string(i)));
  }
  return files;
}

// How many of `files` are still mapped into the process (nothing of ours holds them).
int count_still_mapped(const std::vector<std::string>& files) {
  int mapped = 0;
  for (const auto& file : files) {
    if (void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_NOLOAD)) {
      ++mapped;
      dlclose(handle);
    }
  }
  return mapped;
}

void BM_PluginLoadRegister(benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  const std::vector<std::string> files = plugin_files(count);
  for (const auto& file : files) {
    if (!std::filesystem::exists(file)) {
      state.SkipWithError(("missing " + file + "; build the bench_core target").c_str());
      return;
    }
  }

  // One untimed cycle, so the checks below see the state every timed iteration starts from.
  {
    selfsim::Registry registry;
    selfsim::PluginLoader loader(registry);
    for (const auto& file : files) loader.load(file);
    if (registry.size() != files.size() * kTypesPerPlugin) {
      state.SkipWithError("the bench plugins did not register the expected types");
      return;
    }
  }
  const int still_mapped = count_still_mapped(files);

  double load_s = 0.0;
  double unload_s = 0.0;
  double load_cpu_s = 0.0;
  for (auto _ : state) {
    const double cpu_begin = thread_cpu_s();
    const auto begin = Clock::now();
    auto registry = std::make_unique<selfsim::Registry>();
    auto loader = std::make_unique<selfsim::PluginLoader>(*registry);
    for (const auto& file : files) benchmark::DoNotOptimize(loader->load(file));
    const auto loaded = Clock::now();
    load_cpu_s += thread_cpu_s() - cpu_begin;
    loader.reset();
    registry.reset();  // last owner of each Library: dlclose
    const auto released = Clock::now();

    const double load = std::chrono::duration<double>(loaded - begin).count();
    load_s += load;
    unload_s += std::chrono::duration<double>(released - loaded).count();
    state.SetIterationTime(load);
  }

  const double loads = static_cast<double>(state.iterations()) * count;
  state.SetItemsProcessed(static_cast<std::int64_t>(loads));
  state.counters["us_per_plugin"] = benchmark::Counter(load_s / loads * 1e6);
  state.counters["cpu_us_per_plugin"] = benchmark::Counter(load_cpu_s / loads * 1e6);
  state.counters["us_per_unload"] = benchmark::Counter(unload_s / loads * 1e6);
  state.counters["still_mapped"] = benchmark::Counter(still_mapped);
}

}  // namespace

BENCHMARK(BM_PluginLoadRegister)
    ->ArgName("plugins")
    ->Arg(1)
    ->Arg(kPluginsBuilt)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
