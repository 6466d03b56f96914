#include "flightid/pipeline/batch_pipeline.h"

#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>
#include <utility>

#include "flightid/core/csv_writer.h"
#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/core/parallel_for.h"
#include "flightid/identify/experiment.h"
#include "flightid/io/fit_files.h"
#include "flightid/io/input_file.h"
#include "flightid/pipeline/fit_folder.h"
#include "flightid/pipeline/fit_pipeline.h"
#include "flightid/pipeline/reconstruct_pipeline.h"

namespace flightid {

std::vector<BatchRow> ReadManifest(const std::string& path) {
  // Through io/ (a regular file within the YAML size limit, noted as read).
  std::istringstream in(
      io::ReadTextFile(path, "manifest", io::ReadLimits::FromEnvironment()));
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  std::string line;
  std::vector<BatchRow> rows;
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

bool BatchOptions::IsValid(std::string* why) const {
  if (jobs < 0) {
    if (why) *why = "jobs must be 0 (one per core) or positive";
    return false;
  }
  if (shards < 1 || shard < 0 || shard >= shards) {
    if (why) *why = "the shard must be i/n with 0 <= i < n";
    return false;
  }
  return true;
}

int BatchSummary::failed() const {
  int n = 0;
  for (const auto& r : rows) n += r.exit_code != 0;
  return n;
}

namespace {

// One row: the fit of its experiment into its folder, as `flightid fit
// --quiet` would make it; with `staged`, the folder is written but left to
// the caller to commit (RunBatch).
BatchRowResult FitRow(const BatchRow& row,
                      std::unique_ptr<OutputFolder>* staged) {
  BatchRowResult result;
  result.row = row;
  if (std::filesystem::exists(row.out + "/fit.json")) {
    result.skipped = true;
    result.text = "skipped (" + row.out + "/fit.json exists)";
    return result;
  }
  try {
    const Experiment e = LoadExperiment(row.experiment);
    std::unique_ptr<OutputFolder> folder = OpenFitFolder(row.out, "batch", "");
    FitPipelineOptions options;
    options.fit = e.spec.fit;
    options.threads = 1;
    const FittedModel fitted =
        FitOrReconstruct(e, options,
                         "batch row: " + row.experiment + " (manifest line " +
                             std::to_string(row.line) + ")",
                         row.out);
    if (staged) {
      StageFitFolder(fitted, false, folder.get());
      *staged = std::move(folder);
    } else {
      WriteFitFolder(fitted, false, folder.get());
    }
    result.text = fitted.fit.BriefReport();
    result.exit_code = fitted.fit.converged() ? 0 : 1;
    result.fitted = true;
    result.converged = fitted.fit.converged();
    result.estimates = fitted.fit.estimates;
  } catch (const InputError& e) {
    result.text = std::string("flightid fit: ") + e.what();
    result.exit_code = 2;
  } catch (const NumericalError& e) {
    result.text = std::string("flightid fit: ") + e.what();
    result.exit_code = 1;
  }
  return result;
}

// A staged row's commit: its result becomes the error when the set cannot
// be made visible, as FitRow's would have.
void CommitRow(OutputFolder* folder, BatchRowResult* result) {
  try {
    folder->Commit();
  } catch (const std::exception& e) {
    result->text = std::string("flightid fit: ") + e.what();
    result->exit_code = 2;
    result->fitted = result->converged = false;
    result->estimates.clear();
  }
}

}  // namespace

BatchRowResult FitBatchRow(const BatchRow& row) { return FitRow(row, nullptr); }

namespace {

// The table and the long form of the fits that left a fit.json.
void Summarize(BatchSummary* summary) {
  // The free model parameters and estimated time shifts, in order.
  std::vector<std::string> names, units;
  struct Fit {
    bool converged = false;
    std::vector<EstimatedParameter> estimates;
  };
  std::vector<Fit> fits(summary->rows.size());
  std::vector<bool> read(summary->rows.size(), false);
  CsvWriter csv;
  for (const char* h :
       {"experiment", "out", "converged", "name", "kind", "segment", "value",
        "unit", "standard_error", "corrected_standard_error"})
    csv.Text(h);
  csv.EndRow();
  for (size_t i = 0; i < summary->rows.size(); ++i) {
    BatchRowResult& result = summary->rows[i];
    const BatchRow& row = result.row;
    if (result.fitted) {
      fits[i] = {result.converged, std::move(result.estimates)};
      result.estimates.clear();
      read[i] = true;
    } else {
      if (!std::filesystem::exists(row.out + "/fit.json")) continue;
      try {
        FitSummary written = io::ReadFitJson(row.out);
        fits[i] = {written.converged(), std::move(written.estimates)};
        read[i] = true;
      } catch (const InputError&) {
        continue;  // reported with the row; the table has no line for it
      }
    }
    for (const auto& e : fits[i].estimates) {
      csv.Text(row.experiment)
          .Text(row.out)
          .Text(fits[i].converged ? "yes" : "no")
          .Text(e.name)
          .Text(ToString(e.kind))
          .Text(e.segment)
          .Number(e.value, "%.12g")
          .Text(e.unit)
          .Number(e.free ? e.standard_error : 0.0, "%.6g")
          .Number(e.free ? e.corrected_standard_error : 0.0, "%.6g")
          .EndRow();
      if ((e.kind != ParameterKind::kModel &&
           e.kind != ParameterKind::kShift) ||
          !e.free ||
          std::find(names.begin(), names.end(), e.name) != names.end())
        continue;
      names.push_back(e.name);
      units.push_back(e.unit);
    }
  }
  summary->csv = csv.Release();
  // Columns: fit, converged, then one per parameter, as wide as its widest
  // cell.
  std::vector<std::vector<std::string>> table = {{"fit", "converged"}};
  for (size_t j = 0; j < names.size(); ++j)
    table[0].push_back(names[j] + " (" + units[j] + ")");
  for (size_t i = 0; i < summary->rows.size(); ++i) {
    if (!read[i]) continue;
    std::vector<std::string> line = {
        std::filesystem::path(summary->rows[i].row.out).filename().string(),
        fits[i].converged ? "yes" : "NO"};
    for (const auto& name : names) {
      std::string cell = "-";
      const EstimatedParameter* e = nullptr;
      for (const auto& est : fits[i].estimates) {
        if (est.name == name && (est.kind == ParameterKind::kModel ||
                                 est.kind == ParameterKind::kShift))
          e = &est;
      }
      if (e && e->free)
        cell = FormatNumber("%.5g", e->value) + " (" +
               FormatNumber("%.2g", e->standard_error) + ")";
      line.push_back(cell);
    }
    table.push_back(line);
  }
  std::vector<size_t> width(table[0].size(), 0);
  for (const auto& line : table) {
    for (size_t c = 0; c < line.size(); ++c)
      width[c] = std::max(width[c], line[c].size());
  }
  std::string text =
      "\nestimates (standard error) of the free model parameters and "
      "time shifts:\n";
  for (const auto& line : table) {
    for (size_t c = 0; c < line.size(); ++c) {
      const std::string pad(width[c] - line[c].size(), ' ');
      text += c == 0 ? line[c] + pad : "  " + pad + line[c];
    }
    text += "\n";
  }
  summary->table = text;
}

}  // namespace

BatchSummary RunBatch(
    const std::vector<BatchRow>& manifest,
    const BatchOptions& options,
    const std::function<void(size_t, size_t, const BatchRow&)>& progress) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("batch: " + why);
  std::vector<BatchRow> rows;
  for (size_t i = 0; i < manifest.size(); ++i) {
    if (static_cast<int>(i % static_cast<size_t>(options.shards)) ==
        options.shard)
      rows.push_back(manifest[i]);
  }
  const int jobs = options.jobs > 0
                       ? options.jobs
                       : std::max(1u, std::thread::hardware_concurrency());
  BatchSummary summary;
  summary.rows.resize(rows.size());
  std::atomic<size_t> next{0};
  size_t done = 0;
  std::mutex lock;
  auto finished = [&](size_t i) {
    const std::lock_guard<std::mutex> guard(lock);
    ++done;
    if (progress) progress(done, rows.size(), rows[i]);
  };
  // The commits (the fsyncs of the files and of the folders, the rename) on
  // a thread of their own, in the order the fits end: a folder's files
  // become durable while its job fits the next row. The fsyncs of `flightid
  // batch` of 8 bundled NT-33A fits took 9.5 ms on one job and, where the two
  // jobs waited on them in turn, 11.6 ms on two (strace -T); BM_Batch of the
  // same fits took 76 ms on one job.
  std::deque<std::pair<size_t, std::unique_ptr<OutputFolder>>> staged;
  std::condition_variable ready;
  bool fitting = true;
  // The queued folders committed one after the other; called with `queue`
  // locked, it leaves it locked.
  auto commit_staged = [&](std::unique_lock<std::mutex>& queue) {
    while (!staged.empty()) {
      auto [i, folder] = std::move(staged.front());
      staged.pop_front();
      queue.unlock();
      CommitRow(folder.get(), &summary.rows[i]);
      folder.reset();  // the lock released
      finished(i);
      queue.lock();
    }
  };
  const pthread_t committer = StartElsewhere(
      [&] {
        // A commit waits mostly on its fsyncs, and each wake-up of a normal
        // thread preempted a job's fit on its core; a SCHED_BATCH thread's
        // wake-ups wait for the running thread's time slice (sched(7)). What
        // is still queued when the rows run out, the jobs commit beside this
        // thread. BM_Batch, this and the build before it in turns, three
        // rounds of 9 runs: 1.764 -> 1.788x on two jobs.
        const sched_param batch{};
        ::pthread_setschedparam(::pthread_self(), SCHED_BATCH, &batch);
        std::unique_lock<std::mutex> queue(lock);
        for (;;) {
          ready.wait(queue, [&] { return !fitting || !staged.empty(); });
          if (staged.empty()) return;
          commit_staged(queue);
        }
      },
      /*detached=*/false);
  auto worker = [&] {
    for (size_t i = next++; i < rows.size(); i = next++) {
      std::unique_ptr<OutputFolder> folder;
      summary.rows[i] = FitRow(rows[i], &folder);
      if (!folder) {
        finished(i);
        continue;
      }
      const std::lock_guard<std::mutex> guard(lock);
      staged.emplace_back(i, std::move(folder));
      ready.notify_one();
    }
    std::unique_lock<std::mutex> queue(lock);
    commit_staged(queue);
  };
  auto end_commits = [&] {
    {
      const std::lock_guard<std::mutex> guard(lock);
      fitting = false;
    }
    ready.notify_one();
    ::pthread_join(committer, nullptr);
  };
  try {
    RunOnThreads(std::min<int>(jobs, static_cast<int>(rows.size())), worker);
  } catch (...) {
    end_commits();
    throw;
  }
  end_commits();
  Summarize(&summary);
  return summary;
}

BatchSummary SummarizeBatch(std::vector<BatchRowResult> rows) {
  BatchSummary summary;
  summary.rows = std::move(rows);
  Summarize(&summary);
  return summary;
}

std::string BatchSummaryPath(const std::string& manifest,
                             const BatchOptions& options) {
  std::string stem = manifest;
  if (stem.size() > 4 && stem.compare(stem.size() - 4, 4, ".csv") == 0)
    stem.resize(stem.size() - 4);
  return options.shards == 1
             ? stem + ".summary.csv"
             : stem + ".shard-" + std::to_string(options.shard) + "-of-" +
                   std::to_string(options.shards) + ".summary.csv";
}

}  // namespace flightid
