// `flightid batch`: many fits from one manifest, on all cores, resumable and
// shardable for a cluster job array.
//
// manifest.csv: a header `experiment,out` and one row per fit (paths relative
// to the manifest). A row whose output folder already holds fit.json is
// skipped (resumption). `--shard=i/n` takes rows i, i+n, i+2n, ... (0-based),
// so a Slurm array runs `flightid batch m.csv --shard=$SLURM_ARRAY_TASK_ID/N`
// and GNU parallel `parallel flightid batch m.csv --shard={}/8 ::: {0..7}`.
#include <gflags/gflags.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "command.h"
#include "fit_command.h"
#include "flightid/core/error.h"

DEFINE_int32(jobs, 0, "Fits run at once (0: one per core).");
DEFINE_string(shard, "", "i/n: only rows i, i+n, i+2n, ... (0-based).");

namespace flightid::apps {
namespace {

struct Row {
  std::string experiment, out;
  int line = 0;
};

std::vector<Row> ReadManifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, 0, "cannot read the manifest");
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  std::string line;
  std::vector<Row> rows;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const size_t comma = line.find(',');
    if (comma == std::string::npos) {
      throw InputError(path, number, 1,
                       "expected 'experiment,out' (two fields)");
    }
    const std::string a = line.substr(0, comma), b = line.substr(comma + 1);
    if (a == "experiment" && b == "out") continue;  // header
    rows.push_back({(base / a).string(), (base / b).string(), number});
  }
  if (rows.empty()) throw InputError(path, 0, 0, "the manifest has no rows");
  return rows;
}

int RunBatch(const std::vector<std::string>& positional) {
  if (positional.size() != 1) {
    std::cerr << "flightid batch: usage: flightid batch <manifest.csv> "
                 "[--jobs=N] [--shard=i/n]\n";
    return kExitBadInput;
  }
  try {
    int shard = 0, shards = 1;
    if (!FLAGS_shard.empty()) {
      char slash = 0;
      std::istringstream s(FLAGS_shard);
      if (!(s >> shard >> slash >> shards) || slash != '/' || shards < 1 ||
          shard < 0 || shard >= shards || !s.eof()) {
        throw InputError("--shard: '" + FLAGS_shard +
                         "' is not i/n with 0 <= i < n");
      }
    }
    std::vector<Row> rows;
    const std::vector<Row> all = ReadManifest(positional[0]);
    for (size_t i = 0; i < all.size(); ++i) {
      if (static_cast<int>(i % static_cast<size_t>(shards)) == shard)
        rows.push_back(all[i]);
    }
    const int jobs = FLAGS_jobs > 0
                         ? FLAGS_jobs
                         : std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::string> results(rows.size());
    std::vector<int> codes(rows.size(), kExitOk);
    std::atomic<size_t> next{0}, done{0};
    std::mutex progress;
    auto worker = [&] {
      for (size_t i = next++; i < rows.size(); i = next++) {
        const Row& r = rows[i];
        std::ostringstream out, err;
        if (std::filesystem::exists(r.out + "/fit.json")) {
          results[i] = "skipped (" + r.out + "/fit.json exists)";
        } else {
          codes[i] = RunFit({r.experiment, r.out, true, false}, out, err);
          std::string text = out.str() + err.str();
          while (!text.empty() && text.back() == '\n') text.pop_back();
          results[i] = text;
        }
        std::lock_guard<std::mutex> lock(progress);
        std::cerr << "\r[" << ++done << "/" << rows.size() << "] "
                  << r.experiment << std::string(8, ' ') << std::flush;
      }
    };
    std::vector<std::thread> threads;
    for (int t = 0; t < std::min<int>(jobs, static_cast<int>(rows.size())); ++t)
      threads.emplace_back(worker);
    for (auto& t : threads) t.join();
    std::cerr << "\n";
    int failed = 0;
    for (size_t i = 0; i < rows.size(); ++i) {
      std::cout << rows[i].experiment << " -> " << rows[i].out << ": "
                << results[i] << "\n";
      failed += codes[i] != kExitOk;
    }
    std::cout << rows.size() << " rows (shard " << shard << "/" << shards
              << "), " << failed << " failed or not converged\n";
    return failed ? kExitFailure : kExitOk;
  } catch (const InputError& e) {
    std::cerr << "flightid batch: " << e.what() << "\n";
    return kExitBadInput;
  }
}

}  // namespace

FLIGHTID_REGISTER_COMMAND(
    batch,
    "batch",
    "fit every experiment of a manifest (experiment,out rows) on all cores; "
    "finished rows are skipped, --shard=i/n splits the manifest",
    "flightid batch <manifest.csv> [--jobs=N] [--shard=i/n]",
    __FILE__,
    &RunBatch);

}  // namespace flightid::apps
