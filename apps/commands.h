// The `flightid` commands as functions (COLMAP's RunXxx): each takes its
// options, writes what it prints to `out` and one-line errors to `err`, and
// returns the exit code (command.h). The flags of each command are defined in
// its own file and turned into these options there; tests/apps calls them
// directly. The work is in the library (flightid/pipeline/ and the layers
// below); these functions parse, call and print.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace flightid::apps {

struct FitCommand {
  std::string experiment;
  std::string out;      // output folder; empty: print only
  bool quiet = false;   // the one-line summary only
  bool report = false;  // also DIR/report.html and report.md
  int threads = 0;      // for a multi-maneuver fit; 0: every core
};
int RunFit(const FitCommand& command, std::ostream& out, std::ostream& err);

// `flightid fit --recursive`: the real-time frequency-domain estimator
// replayed over the maneuvers, its estimates and sigmas every interval_s.
struct RecursiveFitCommand {
  std::string experiment;
  double interval_s = 1.0;
};
int RunRecursiveFit(const RecursiveFitCommand& command,
                    std::ostream& out,
                    std::ostream& err);

// `flightid frequency-response`: non-parametric frequency responses against
// a model's transfer functions and an optional low-order equivalent system.
struct FrequencyResponseCommand {
  std::string experiment;
  std::string out;         // folder for the CSV files; empty: print only
  std::string band;        // "f0,f1" Hz; empty: the experiment's or default
  int frequencies = 100;   // log-spaced
  std::string windows;     // "20,10,5" s; empty: T/2, T/4, T/8
  double coherence = 0.6;  // gamma^2 warning threshold
  std::string equivalent;  // "q/de:1/2[,band=w0-w1]"; empty: none
  // A fit's folder: the model compared at its estimates; empty: the
  // experiment's model at its file values.
  std::string parameters;
  bool resolution_spaced = false;  // every 3/T_w instead of log-spaced
};
int RunFrequencyResponse(const FrequencyResponseCommand& command,
                         std::ostream& out,
                         std::ostream& err);
// Flight-path reconstruction (flightid/pipeline/reconstruct_pipeline.h).
struct ReconstructCommand {
  std::string experiment;
  std::string out;     // folder for the corrected log; empty: print only
  bool quiet = false;  // the one-line summary only
  int threads = 0;     // for a multi-maneuver fit; 0: every core
};
int RunReconstruct(const ReconstructCommand& command,
                   std::ostream& out,
                   std::ostream& err);

// An experiment, model, maneuver or reference table file checked without
// fitting.
int RunCheck(const std::string& path, std::ostream& out, std::ostream& err);

struct PredictCommand {
  std::string experiment;  // the maneuvers to fly
  std::string parameters;  // the fit's folder
};
int RunPredict(const PredictCommand& command,
               std::ostream& out,
               std::ostream& err);

struct ValidateCommand {
  std::string estimates;  // the fit's folder
  std::string reference;  // the reference table
  double sigma_limit = 3.0;
};
int RunValidate(const ValidateCommand& command,
                std::ostream& out,
                std::ostream& err);

struct ReportCommand {
  std::string folder;  // the fit's folder
  std::string html;    // default folder/report.html; .md beside it
  // A low-order equivalent system, as flightid frequency-response
  // --equivalent (output/input:numerator/denominator[,band=w0-w1]); empty:
  // the default for a frequency-domain fit, none otherwise.
  std::string equivalent;
};
int RunReport(const ReportCommand& command,
              std::ostream& out,
              std::ostream& err);

struct ModesCommand {
  // A derivative table (name,value,unit) or state-space file ...
  std::string model;
  // ... or a fit's folder: the identified model's modes with sigmas.
  std::string parameters;
  std::string axes = "native";  // native | body | stability
  bool json = false;
  bool phasors = false;
  std::string normalize_on;  // state for the eigenvector phasors
};
int RunModes(const ModesCommand& command, std::ostream& out, std::ostream& err);

struct TrimCommand {
  std::string model;                    // model file
  std::string given, free, zero, hold;  // as the flags give them
  std::string operating_point;          // table to write
  bool linearize = false;
  std::string parameters;  // a fit's folder: its estimates as the values
};
int RunTrim(const TrimCommand& command, std::ostream& out, std::ostream& err);

struct LinearizeCommand {
  std::string model;        // model file (default: the fit's, with parameters)
  std::string at;           // table or name=value pairs; empty with parameters:
                            // the fit's operating point
  std::string state_space;  // file to write
  std::string parameters;   // a fit's folder: its estimates as the values
};
int RunLinearize(const LinearizeCommand& command,
                 std::ostream& out,
                 std::ostream& err);

struct SimulateCommand {
  std::string maneuver;
  std::string aircraft;  // model file in place of the maneuver's
  std::string log;
  unsigned long long seed = 1;
  std::string parameters;  // a fit's folder: its estimates as the values
};
int RunSimulate(const SimulateCommand& command,
                std::ostream& out,
                std::ostream& err);

struct DesignCommand {
  std::string maneuver;  // or the multisine options below
  std::string signals;   // CSV to write
  std::string inputs;    // comma-separated
  std::string band = "0.1,2";
  double period = 20.0, sample_rate = 50.0, limit = 1.0;
  std::string unit = "deg";
  std::string phases = "minimized";  // or schroeder
};
int RunDesign(const DesignCommand& command,
              std::ostream& out,
              std::ostream& err);

struct MonteCarloCommand {
  std::string experiment;
  std::string plan;  // a maneuver file flown in place of the data
  int runs = 100;
  unsigned long long seed = 1;
  int threads = 0;
};
int RunMonteCarlo(const MonteCarloCommand& command,
                  std::ostream& out,
                  std::ostream& err);

struct BatchCommand {
  std::string manifest;
  int jobs = 0;
  std::string shard;    // "i/n"
  std::string summary;  // CSV to write (default beside the manifest)
};
// Progress goes to `err`.
int RunBatch(const BatchCommand& command, std::ostream& out, std::ostream& err);

// `flightid init`: an experiment file for a user's log and model
// (flightid/pipeline/init_pipeline.h), checked by loading it.
struct InitCommand {
  std::string logs;        // comma-separated CSV logs
  std::string model;       // model file
  std::string experiment;  // file to write (default <log>.experiment.yaml)
  std::string time;        // the time column (default: guessed)
};
int RunInit(const InitCommand& command, std::ostream& out, std::ostream& err);

struct DemoCommand {
  std::string datasets = "datasets";
  std::string out = "build/demo";
};
int RunDemo(const DemoCommand& command, std::ostream& out, std::ostream& err);

}  // namespace flightid::apps
