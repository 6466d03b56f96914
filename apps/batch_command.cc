// `flightid batch`: many fits from one manifest, on all cores, resumable and
// shardable for a cluster job array.
//
// manifest.csv: a header `experiment,out` and one row per fit (paths relative
// to the manifest). A row whose output folder already holds fit.json is
// skipped (resumption). `--shard=i/n` takes rows i, i+n, i+2n, ... (0-based),
// so a Slurm array runs `flightid batch m.csv --shard=$SLURM_ARRAY_TASK_ID/N`
// and GNU parallel `parallel flightid batch m.csv --shard={}/8 ::: {0..7}`.
//
// The summary of every row of the shard, finished now or before: a table on
// the terminal (one line per fit: converged or not, each free model
// parameter's estimate and standard error) and the same in long form,
// one line per estimate, in --summary (default <manifest>.summary.csv, or
// <manifest>.shard-i-of-n.summary.csv for a shard), written atomically.
#include <gflags/gflags.h>

#include <algorithm>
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
#include "flightid/core/atomic_file.h"
#include "flightid/core/error.h"
#include "flightid/validate/validation.h"

DEFINE_int32(jobs, 0, "Fits run at once (0: one per core).");
DEFINE_string(shard, "", "i/n: only rows i, i+n, i+2n, ... (0-based).");
DEFINE_string(summary,
              "",
              "CSV of every estimate of every row (default: "
              "<manifest>.summary.csv, per shard <manifest>.shard-i-of-n...).");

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

std::string CsvQuoted(const std::string& field) {
  if (field.find_first_of(",\"\n") == std::string::npos) return field;
  std::string q = "\"";
  for (char c : field) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// The table of the fits that left a fit.json: on `out` one line per fit,
// the long form as CSV text in the return value.
std::string Summarize(const std::vector<Row>& rows, std::ostream& out) {
  std::vector<std::string> names, units;  // free model parameters, in order
  std::vector<FitResult> fits(rows.size());
  std::vector<bool> read(rows.size(), false);
  std::ostringstream csv;
  csv << "experiment,out,converged,name,kind,segment,value,unit,"
         "standard_error,corrected_standard_error\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    if (!std::filesystem::exists(rows[i].out + "/fit.json")) continue;
    try {
      fits[i] = ReadFitResult(rows[i].out);
      read[i] = true;
    } catch (const InputError&) {
      continue;  // reported with the row above; the table has no line for it
    }
    for (const auto& e : fits[i].estimates) {
      csv << CsvQuoted(rows[i].experiment) << "," << CsvQuoted(rows[i].out)
          << "," << (fits[i].converged ? "yes" : "no") << "," << e.name << ","
          << e.kind << "," << e.segment << "," << FormatNumber("%.12g", e.value)
          << "," << CsvQuoted(e.unit) << ","
          << FormatNumber("%.6g", e.free ? e.standard_error : 0.0) << ","
          << FormatNumber("%.6g", e.free ? e.corrected_standard_error : 0.0)
          << "\n";
      if (e.kind != "parameter" || !e.free ||
          std::find(names.begin(), names.end(), e.name) != names.end())
        continue;
      names.push_back(e.name);
      units.push_back(e.unit);
    }
  }
  // Columns: fit, converged, then one per parameter, as wide as its widest
  // cell.
  std::vector<std::vector<std::string>> table = {{"fit", "converged"}};
  for (size_t j = 0; j < names.size(); ++j)
    table[0].push_back(names[j] + " (" + units[j] + ")");
  for (size_t i = 0; i < rows.size(); ++i) {
    if (!read[i]) continue;
    std::vector<std::string> line = {
        std::filesystem::path(rows[i].out).filename().string(),
        fits[i].converged ? "yes" : "NO"};
    for (const auto& name : names) {
      std::string cell = "-";
      for (const auto& e : fits[i].estimates) {
        if (e.name == name && e.kind == "parameter" && e.free)
          cell = FormatNumber("%.5g", e.value) + " (" +
                 FormatNumber("%.2g", e.standard_error) + ")";
      }
      line.push_back(cell);
    }
    table.push_back(line);
  }
  std::vector<size_t> width(table[0].size(), 0);
  for (const auto& line : table) {
    for (size_t c = 0; c < line.size(); ++c)
      width[c] = std::max(width[c], line[c].size());
  }
  out << "\nestimates (standard error) of the free model parameters:\n";
  for (const auto& line : table) {
    for (size_t c = 0; c < line.size(); ++c) {
      const std::string pad(width[c] - line[c].size(), ' ');
      out << (c == 0 ? line[c] + pad : "  " + pad + line[c]);
    }
    out << "\n";
  }
  return csv.str();
}

int RunBatch(const std::vector<std::string>& positional) {
  if (positional.size() != 1) {
    std::cerr << "flightid batch: usage: flightid batch <manifest.csv> "
                 "[--jobs=N] [--shard=i/n]\n";
    return kExitBadInput;
  }
  return Guarded("batch", std::cerr, [&]() -> int {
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
          codes[i] = RunFit({r.experiment, r.out, true, false, 1}, out, err);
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
    const std::string summary = Summarize(rows, std::cout);
    std::string stem = positional[0];
    if (stem.size() > 4 && stem.compare(stem.size() - 4, 4, ".csv") == 0)
      stem.resize(stem.size() - 4);
    const std::string summary_path =
        !FLAGS_summary.empty() ? FLAGS_summary
        : shards == 1          ? stem + ".summary.csv"
                      : stem + ".shard-" + std::to_string(shard) + "-of-" +
                            std::to_string(shards) + ".summary.csv";
    WriteFilesAtomically({{summary_path, summary}});
    std::cout << rows.size() << " rows (shard " << shard << "/" << shards
              << "), " << failed << " failed or not converged; wrote "
              << summary_path << "\n";
    return failed ? kExitFailure : kExitOk;
  });
}

}  // namespace

FLIGHTID_REGISTER_COMMAND(
    batch,
    "batch",
    "fit every experiment of a manifest (experiment,out rows) on all cores; "
    "finished rows are skipped, --shard=i/n splits the manifest",
    "flightid batch <manifest.csv> [--jobs=N] [--shard=i/n] [--summary=F]",
    __FILE__,
    &RunBatch);

}  // namespace flightid::apps
