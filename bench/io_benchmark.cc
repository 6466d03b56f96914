// Flight-log loading (issue #4 and "performance to the limit"):
//   - a CSV of 40 columns, 10^3 .. 10^6 rows, parsed from memory and from
//     disk; memory: the numbers alone are rows x 40 x 8 bytes;
//   - a file the size of the ATTAS short-period logs (626 rows x 26 columns,
//     about 220 kB), the case of every real fit: its time is start-up cost;
//   - one header and one row of 10^5 and 10^6 columns: the header checks must
//     be linear in the number of columns;
//   - PX4 ULog: the 4 MB ../shared/real-logs/px4-ulog/sample.ulg (64542 data
//     messages of 15 topics), parsed from memory and read from disk; skipped
//     when ../shared is absent.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <string>

#include "flightid/core/error.h"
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

// Like attas_elv1.csv: 25 Hz for 25 s, a time column and 25 channels, a third
// of them printed with all 17 digits, the others with 7.
std::string MakeAttasSizedCsv() {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::string s = "time_s";
  for (int c = 1; c < 26; ++c) s += ",channel_" + std::to_string(c);
  s += "\n";
  char buf[40];
  for (int r = 0; r < 626; ++r) {
    std::snprintf(buf, sizeof(buf), "%.4g", r * 0.04);
    s += buf;
    for (int c = 1; c < 26; ++c) {
      std::snprintf(buf, sizeof(buf), c % 3 ? ",%.7g" : ",%.17g",
                    u(rng) * (c % 5 ? 0.1 : 1e4));
      s += buf;
    }
    s += "\n";
  }
  return s;
}

// One header of `columns` names and one row of numbers.
std::string MakeWideCsv(int columns) {
  std::string header, row;
  for (int c = 0; c < columns; ++c) {
    header += (c ? ",c" : "c") + std::to_string(c);
    row += (c ? "," : "") + std::to_string(c % 1000);
  }
  return header + "\n" + row + "\n";
}

std::string WriteTemporary(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/flightid_bench_" + name + ".csv";
  std::ofstream(path, std::ios::binary) << text;
  return path;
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
      WriteTemporary(std::to_string(state.range(0)),
                     MakeCsv(static_cast<int>(state.range(0))));
  for (auto _ : state)
    benchmark::DoNotOptimize(flightid::io::ReadFlightLog(path).rows());
  std::remove(path.c_str());
}
BENCHMARK(BM_ReadCsvFile)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

void BM_ReadAttasSizedFile(benchmark::State& state) {
  const std::string text = MakeAttasSizedCsv();
  const std::string path = WriteTemporary("attas_sized", text);
  for (auto _ : state)
    benchmark::DoNotOptimize(flightid::io::ReadFlightLog(path).rows());
  std::remove(path.c_str());
  state.SetBytesProcessed(state.iterations() *
                          static_cast<int64_t>(text.size()));
  state.counters["file_kB"] = static_cast<double>(text.size()) / 1e3;
}
BENCHMARK(BM_ReadAttasSizedFile)->Unit(benchmark::kMicrosecond);

void BM_ParseAttasSized(benchmark::State& state) {
  const std::string text = MakeAttasSizedCsv();
  for (auto _ : state)
    benchmark::DoNotOptimize(
        flightid::io::ParseFlightLog(text, "bench.csv").rows());
  state.SetBytesProcessed(state.iterations() *
                          static_cast<int64_t>(text.size()));
}
BENCHMARK(BM_ParseAttasSized)->Unit(benchmark::kMicrosecond);

// Read with the default limits: 10^6 columns may be refused, and the time
// to refuse counts as much as the time to read.
void BM_ReadWideFile(benchmark::State& state) {
  const std::string path =
      WriteTemporary("wide_" + std::to_string(state.range(0)),
                     MakeWideCsv(static_cast<int>(state.range(0))));
  bool refused = false;
  for (auto _ : state) {
    try {
      benchmark::DoNotOptimize(flightid::io::ReadFlightLog(path).rows());
    } catch (const flightid::InputError&) {
      refused = true;
    }
  }
  std::remove(path.c_str());
  state.counters["columns"] = static_cast<double>(state.range(0));
  state.counters["refused"] = refused;
}
BENCHMARK(BM_ReadWideFile)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// The same with the column limit raised to 10^7: 10^6 columns are read.
void BM_ReadWideFileRaisedLimit(benchmark::State& state) {
  const std::string path =
      WriteTemporary("wide_" + std::to_string(state.range(0)),
                     MakeWideCsv(static_cast<int>(state.range(0))));
  flightid::io::ReadLimits limits;
  limits.max_columns = 10000000;
  for (auto _ : state)
    benchmark::DoNotOptimize(flightid::io::ReadFlightLog(path, limits).rows());
  std::remove(path.c_str());
  state.counters["columns"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_ReadWideFileRaisedLimit)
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
