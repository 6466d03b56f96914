// `flightid batch`: many fits from one manifest, on all cores, resumable and
// shardable for a cluster job array.
//
// manifest.csv: a header `experiment,out` and one row per fit (paths relative
// to the manifest). A row whose output folder already holds fit.json is
// skipped (resumption). Shard i of n takes rows i, i+n, i+2n, ... (0-based),
// so a Slurm array runs `flightid batch m.csv --shard=$SLURM_ARRAY_TASK_ID/N`
// and GNU parallel `parallel flightid batch m.csv --shard={}/8 ::: {0..7}`.
//
// The summary covers every row of the shard, finished now or before: a table
// (one line per fit: converged or not, each free model parameter's estimate
// and standard error) and the same in long form, one CSV line per estimate.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "flightid/core/fit_summary.h"

namespace flightid {

struct BatchRow {
  std::string experiment, out;  // resolved against the manifest's folder
  int line = 0;
};

// Throws InputError naming the manifest and line.
std::vector<BatchRow> ReadManifest(const std::string& path);

struct BatchOptions {
  // Fits run at once (0: one per core); each fit runs on one thread.
  int jobs = 0;
  // This shard of `shards` (0 <= shard < shards).
  int shard = 0, shards = 1;
  bool IsValid(std::string* why) const;
};

struct BatchRowResult {
  BatchRow row;
  bool skipped = false;
  int exit_code = 0;  // 0 converged, 1 not converged or failed, 2 bad input
  std::string text;   // the fit's one-line summary, or its error
  // The estimates of the fit this run made and wrote, and whether it
  // converged, for the table (fit.json is read back only for the rows
  // skipped; reading the eight fit.json files of a batch back was 17 ms of a
  // 77 ms batch on two cores, all of it after the fits).
  bool fitted = false;
  bool converged = false;
  std::vector<EstimatedParameter> estimates;
};

struct BatchSummary {
  std::vector<BatchRowResult> rows;
  int failed() const;
  // The table of every row whose folder holds a readable fit.json.
  std::string table;
  // The long form: experiment,out,converged,name,kind,segment,value,unit,
  // standard_error,corrected_standard_error.
  std::string csv;
};

// `progress(done, total, row)` is called after each row, once its folder is
// committed (from the worker threads and the thread of the commits,
// serialized).
BatchSummary RunBatch(
    const std::vector<BatchRow>& manifest,
    const BatchOptions& options,
    const std::function<void(size_t, size_t, const BatchRow&)>& progress = {});

// The two halves of RunBatch, for engines that run the rows elsewhere (the
// Dask engine of the Python package, flightid.batch(manifest, client=...)):
// one row fitted into its folder as RunBatch fits it (skipped when the folder
// holds fit.json; the fit on one thread), and the summary of rows done, read
// back from their folders. RunBatch is FitBatchRow on each row of the shard,
// then SummarizeBatch, so an engine that does the same gets the same bits.
BatchRowResult FitBatchRow(const BatchRow& row);
BatchSummary SummarizeBatch(std::vector<BatchRowResult> rows);

// The summary's path: <manifest>.summary.csv, or
// <manifest>.shard-i-of-n.summary.csv for a shard.
std::string BatchSummaryPath(const std::string& manifest,
                             const BatchOptions& options);

}  // namespace flightid
