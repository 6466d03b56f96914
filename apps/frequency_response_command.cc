// `flightid frequency-response`: the non-parametric frequency responses of an
// experiment's data for every input-output pair (composite of several Hann
// window lengths, coherence, MISO conditioning of correlated inputs), written
// as CSV, against a model's transfer functions with the data's 95 %
// confidence circles about the model (the experiment's model at its file
// values, or with --parameters=DIR at a fit's estimates), and optionally a
// low-order equivalent system of one pair
// (flightid/pipeline/frequency_response_pipeline.h).
#include <gflags/gflags.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "command.h"
#include "commands.h"
#include "flightid/core/error.h"
#include "flightid/core/output_set.h"
#include "flightid/pipeline/fit_folder.h"
#include "flightid/pipeline/fitted_model.h"
#include "flightid/pipeline/frequency_response_pipeline.h"
#include "flightid/pipeline/predict_pipeline.h"

DEFINE_string(fr_out,
              "",
              "Folder for frequency_response.csv (and equivalent_system.csv "
              "with --equivalent), written atomically. Empty: print the "
              "summary only.");
DEFINE_string(fr_band,
              "",
              "f0,f1: the band in Hz (default: the experiment's fit: band, "
              "else from two cycles of the longest window to a fifth of the "
              "sample rate).");
DEFINE_int32(frequencies, 100, "Number of log-spaced analysis frequencies.");
DEFINE_string(windows,
              "",
              "Window lengths in s, e.g. 20,10,5 (default T/2, T/4, T/8 of the "
              "shortest maneuver).");
DEFINE_double(coherence,
              0.6,
              "Coherence gamma^2 below which a band is listed as a warning.");
DEFINE_bool(resolution_spaced,
            false,
            "Analysis frequencies every 3/T of the shortest window from the "
            "band's lower end (nearly independent estimates: the count "
            "within the 95 % band is then binomial) instead of "
            "--frequencies log-spaced ones.");
DECLARE_string(parameters);  // shared_flags.cc
DEFINE_string(equivalent,
              "",
              "A low-order equivalent system of one pair: "
              "output/input:numerator/denominator[,band=w0-w1] (orders 0-4, "
              "band in rad/s; default 0.1-10 rad/s), e.g. q/de:1/2.");

namespace flightid::apps {

namespace {
// A number in SI units, the whole text (InputError naming the flag).
double FlagNumber(const std::string& flag,
                  const std::string& text,
                  const std::string& item) {
  char* end = nullptr;
  const double v = std::strtod(item.c_str(), &end);
  if (item.empty() || *end != '\0' || !std::isfinite(v))
    throw InputError(flag + "=" + text + ": " + item + " is not a number");
  return v;
}
}  // namespace

int RunFrequencyResponse(const FrequencyResponseCommand& c,
                         std::ostream& out,
                         std::ostream& err) {
  if (c.experiment.empty()) {
    err << "flightid frequency-response: give the experiment file: flightid "
           "frequency-response experiment.yaml [--fr_out=DIR]\n";
    return kExitBadInput;
  }
  return Guarded("frequency-response", err, [&]() -> int {
    FrequencyResponseOptions options;
    if (!c.band.empty()) {
      const std::vector<std::string> f = SplitList(c.band);
      if (f.size() != 2)
        throw InputError("--fr_band=" + c.band + ": expected f0,f1 in Hz");
      options.min_frequency_hz = FlagNumber("--fr_band", c.band, f[0]);
      options.max_frequency_hz = FlagNumber("--fr_band", c.band, f[1]);
    }
    options.frequencies = c.frequencies;
    for (const std::string& w : SplitList(c.windows)) {
      options.window_lengths_s.push_back(FlagNumber("--windows", c.windows, w));
    }
    options.coherence_threshold = c.coherence;
    if (!c.equivalent.empty())
      options.equivalent = ParseEquivalentSystem("equivalent", c.equivalent);
    std::string why;
    if (!options.IsValid(&why)) throw InputError(why);
    options.resolution_spaced = c.resolution_spaced;
    const Experiment experiment = LoadExperiment(c.experiment);
    // The model compared: the experiment's model at its file values, or at
    // the estimates of a fit's folder (read before anything is written).
    ParameterSet values = experiment.parameters;
    std::string source = "at its file values";
    if (!c.parameters.empty()) {
      values =
          PredictionParametersFor(LoadFittedModel(c.parameters), experiment,
                                  "--parameters=" + c.parameters);
      source = "with the estimates of " + c.parameters;
    }
    // DIR's set (a fit's folder, or a folder of its own) amended with the
    // responses: opened once the inputs are read, before the estimation.
    std::unique_ptr<OutputFolder> folder;
    if (!c.out.empty()) {
      OutputSetOptions o;
      o.command = "frequency-response";
      o.flag = "--fr_out";
      o.earlier_names = FitFolderNames();
      folder =
          std::make_unique<OutputFolder>(c.out, o, OutputFolder::Mode::kAmend);
    }
    ResponseData data = ResponseData::Of(experiment);
    // The model file's values may be guesses that diverge or do not trim:
    // then the responses without a model; a fit's estimates must fly.
    std::optional<ComparedModel> model;
    std::string no_model;
    try {
      model = ExperimentModelAt(experiment, values, source, &data);
    } catch (const NumericalError& e) {
      if (!c.parameters.empty()) throw;
      data.model_outputs.clear();
      no_model = e.what();
    }
    FrequencyResponseSummary s =
        EstimateFrequencyResponses(data, options, model ? &*model : nullptr);
    if (!no_model.empty())
      s.notes.push_back("no model compared: the model file at its values: " +
                        no_model);
    out << s.FormatText();
    if (folder) {
      folder->Write("frequency_response.csv", s.Csv());
      if (s.equivalent) {
        folder->Write("equivalent_system.csv", s.EquivalentCsv());
      } else {
        folder->Drop("equivalent_system.csv");  // of an earlier request
      }
      folder->Commit();
      out << "wrote " << c.out << "/frequency_response.csv"
          << (s.equivalent ? ", equivalent_system.csv" : "") << "\n";
    }
    return kExitOk;
  });
}

namespace {

int FrequencyResponseFromFlags(const std::vector<std::string>& positional) {
  if (positional.size() != 1) {
    std::cerr << "flightid frequency-response: expected one experiment file "
                 "(flightid frequency-response experiment.yaml "
                 "[--fr_out=DIR])\n";
    return kExitBadInput;
  }
  FrequencyResponseCommand c;
  c.experiment = positional[0];
  c.out = FLAGS_fr_out;
  c.band = FLAGS_fr_band;
  c.frequencies = FLAGS_frequencies;
  c.windows = FLAGS_windows;
  c.coherence = FLAGS_coherence;
  c.equivalent = FLAGS_equivalent;
  c.parameters = FLAGS_parameters;
  c.resolution_spaced = FLAGS_resolution_spaced;
  return RunFrequencyResponse(c, std::cout, std::cerr);
}

}  // namespace

FLIGHTID_REGISTER_COMMAND(
    frequency_response,
    "frequency-response",
    "non-parametric frequency responses of an experiment's data (composite "
    "windows, coherence, MISO conditioning) against a model's transfer "
    "functions, and low-order equivalent systems",
    "flightid frequency-response <experiment.yaml> [--parameters=FITDIR] "
    "[--fr_out=DIR] [--fr_band=f0,f1] [--windows=20,10,5] "
    "[--resolution_spaced] [--equivalent=q/de:1/2]",
    __FILE__,
    &FrequencyResponseFromFlags,
    {"parameters"});

}  // namespace flightid::apps
