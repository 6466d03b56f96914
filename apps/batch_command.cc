// `flightid batch`: many fits from one manifest, on all cores, resumable and
// shardable for a cluster job array (flightid/pipeline/batch_pipeline.h).
#include <gflags/gflags.h>

#include <iostream>
#include <sstream>

#include "command.h"
#include "commands.h"
#include "flightid/core/error.h"
#include "flightid/core/output_set.h"
#include "flightid/pipeline/batch_pipeline.h"

DEFINE_int32(jobs, 0, "Fits run at once (0: one per core).");
DEFINE_string(shard, "", "i/n: only rows i, i+n, i+2n, ... (0-based).");
DEFINE_string(summary,
              "",
              "CSV of every estimate of every row (default: "
              "<manifest>.summary.csv, per shard <manifest>.shard-i-of-n...).");

namespace flightid::apps {

int RunBatch(const BatchCommand& c, std::ostream& out, std::ostream& err) {
  if (c.manifest.empty()) {
    err << "flightid batch: usage: flightid batch <manifest.csv> "
           "[--jobs=N] [--shard=i/n]\n";
    return kExitBadInput;
  }
  return Guarded("batch", err, [&]() -> int {
    BatchOptions options;
    options.jobs = c.jobs;
    if (!c.shard.empty()) {
      char slash = 0;
      std::istringstream s(c.shard);
      if (!(s >> options.shard >> slash >> options.shards) || slash != '/' ||
          !s.eof() || !options.IsValid(nullptr)) {
        throw InputError("--shard: '" + c.shard +
                         "' is not i/n with 0 <= i < n");
      }
    }
    const std::vector<BatchRow> rows = ReadManifest(c.manifest);
    // The summary's path checked and locked before the fits (checked again
    // against every file read when it is written).
    const std::string path =
        !c.summary.empty() ? c.summary : BatchSummaryPath(c.manifest, options);
    OutputSetOptions o;
    o.command = "batch";
    OutputFiles summary_file({{path, c.summary.empty() ? "" : "--summary"}}, o);
    const BatchSummary summary = RunBatch(
        rows, options, [&](size_t done, size_t total, const BatchRow& row) {
          err << "\r[" << done << "/" << total << "] " << row.experiment
              << std::string(8, ' ') << std::flush;
        });
    err << "\n";
    for (const auto& r : summary.rows) {
      std::string text = r.text;
      while (!text.empty() && text.back() == '\n') text.pop_back();
      out << r.row.experiment << " -> " << r.row.out << ": " << text << "\n";
    }
    out << summary.table;
    summary_file.Write(path, summary.csv);
    summary_file.Commit();
    out << summary.rows.size() << " rows (shard " << options.shard << "/"
        << options.shards << "), " << summary.failed()
        << " failed or not converged; wrote " << path << "\n";
    return summary.failed() ? kExitFailure : kExitOk;
  });
}

namespace {
int BatchFromFlags(const std::vector<std::string>& positional) {
  if (positional.size() != 1) {
    std::cerr << "flightid batch: usage: flightid batch <manifest.csv> "
                 "[--jobs=N] [--shard=i/n]\n";
    return kExitBadInput;
  }
  return RunBatch({positional[0], FLAGS_jobs, FLAGS_shard, FLAGS_summary},
                  std::cout, std::cerr);
}
}  // namespace

FLIGHTID_REGISTER_COMMAND(
    batch,
    "batch",
    "fit every experiment of a manifest (experiment,out rows) on all cores; "
    "finished rows are skipped, --shard=i/n splits the manifest",
    "flightid batch <manifest.csv> [--jobs=N] [--shard=i/n] [--summary=F]",
    __FILE__,
    &BatchFromFlags);

}  // namespace flightid::apps
