// Flight-log loading (issue #4): a CSV of 40 columns, 10^3 .. 10^6 rows, parsed
// from memory and from disk. Memory: the numbers alone are rows x 40 x 8 bytes.
// PX4 ULog: the 4 MB ../shared/real-logs/px4-ulog/sample.ulg (64542 data
// messages of 15 topics), parsed from memory and read from disk; skipped when
// ../shared is absent.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <string>

#include "flightid/io/flight_log.h"
#include "flightid/io/ulog.h"
#include "heap_tracker.h"

namespace {

std::string MakeCsv(int rows) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-100, 100);
  std::string s = "time_s";
  for (int c = 1; c < 40; ++c) s += ",ch" + std::to_string(c);
  s += "\n";
  char buf[32];
  for (int r = 0; r < rows; ++r) {
    std::snprintf(buf, sizeof(buf), "%.4f", r * 0.01);
    s += buf;
    for (int c = 1; c < 40; ++c) {
      std::snprintf(buf, sizeof(buf), ",%.9g", u(rng));
      s += buf;
    }
    s += "\n";
  }
  return s;
}

void BM_ParseCsv(benchmark::State& state) {
  const std::string text = MakeCsv(static_cast<int>(state.range(0)));
  for (auto _ : state)
    benchmark::DoNotOptimize(
        flightid::io::ParseFlightLog(text, "bench.csv").rows());
  state.SetBytesProcessed(state.iterations() *
                          static_cast<int64_t>(text.size()));
  state.counters["rows"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_ParseCsv)
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond);

void BM_ReadCsvFile(benchmark::State& state) {
  const std::string path =
      "/tmp/flightid_bench_" + std::to_string(state.range(0)) + ".csv";
  std::ofstream(path) << MakeCsv(static_cast<int>(state.range(0)));
  for (auto _ : state)
    benchmark::DoNotOptimize(flightid::io::ReadFlightLog(path).rows());
  std::remove(path.c_str());
}
BENCHMARK(BM_ReadCsvFile)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

const std::string kSampleULog =
    FLIGHTID_SOURCE_DIR "/../shared/real-logs/px4-ulog/sample.ulg";

// decoded_MB: the fields as doubles (ULogTopic::values); heap_MB: the peak
// heap of one parse beyond its input (bench/heap_tracker.h).
void BM_ParseULogSample(benchmark::State& state) {
  std::ifstream in(kSampleULog, std::ios::binary);
  if (!in) {
    state.SkipWithError(("absent: " + kSampleULog).c_str());
    return;
  }
  const std::string bytes((std::istreambuf_iterator<char>(in)),
                          std::istreambuf_iterator<char>());
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        flightid::io::ParseULog(bytes, kSampleULog).topics.size());
  }
  state.SetBytesProcessed(state.iterations() *
                          static_cast<int64_t>(bytes.size()));
  int64_t peak = 0;
  double decoded = 0;
  {
    flightid::bench::HeapTracker tracker;
    const flightid::io::ULogFile f =
        flightid::io::ParseULog(bytes, kSampleULog);
    peak = tracker.PeakBytes();
    for (const auto& t : f.topics) {
      for (const auto& column : t.values)
        decoded += 8.0 * static_cast<double>(column.size());
    }
  }
  state.counters["file_MB"] = static_cast<double>(bytes.size()) / 1e6;
  state.counters["decoded_MB"] = decoded / 1e6;
  state.counters["heap_MB"] = static_cast<double>(peak) / 1e6;
}
BENCHMARK(BM_ParseULogSample)->Unit(benchmark::kMillisecond);

void BM_ReadULogSample(benchmark::State& state) {
  if (!std::ifstream(kSampleULog)) {
    state.SkipWithError(("absent: " + kSampleULog).c_str());
    return;
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(flightid::io::ReadULog(kSampleULog).topics.size());
  }
}
BENCHMARK(BM_ReadULogSample)->Unit(benchmark::kMillisecond);

}  // namespace

// main(): bench/bench_main.cc.
