// The flight-test tools: flightid.simulate (a maneuver file flown and
// recorded, `flightid simulate`) and flightid.design (input signals,
// `flightid design`).
#include <pybind11/stl.h>

#include "bindings.h"
#include "flightid/core/error.h"
#include "flightid/core/inputs_read.h"
#include "flightid/core/output_set.h"
#include "flightid/pipeline/design_pipeline.h"
#include "flightid/pipeline/fitted_model.h"
#include "flightid/pipeline/init_pipeline.h"
#include "flightid/simulate/maneuver_file.h"
#include "flightid/simulate/synthetic_log.h"

namespace flightid::python {

void BindTools(py::module_& m) {
  m.def(
      "simulate",
      [](const std::string& maneuver_file, unsigned long long seed,
         const std::string& aircraft, py::object fit, const std::string& log) {
        ForgetInputsRead();  // a command of its own (inputs_read.h)
        ManeuverSpec maneuver = ReadManeuverFile(maneuver_file);
        if (!aircraft.empty()) {
          maneuver.model_file = aircraft;
          maneuver.aircraft_override = aircraft;
        }
        ParameterSet fitted;
        std::string source;
        if (!fit.is_none()) {
          const FittedModel& f = fit.cast<const FittedModel&>();
          for (const auto& r : f.fit.files) NoteInputRead(r.path);
          fitted = f.fit.FittedParameters();
          source = f.folder.empty() ? "a fit in memory" : f.folder;
        }
        // Owned by the capsule that the column views keep alive.
        auto* flight = new SyntheticLog;
        py::capsule owner(
            flight, [](void* p) { delete static_cast<SyntheticLog*>(p); });
        {
          py::gil_scoped_release release;
          *flight = GenerateSyntheticLog(
              maneuver, seed, fit.is_none() ? nullptr : &fitted, source);
          if (!log.empty()) {
            std::string truth = log;
            if (truth.size() > 4 &&
                truth.compare(truth.size() - 4, 4, ".csv") == 0)
              truth.resize(truth.size() - 4);
            WriteFilesAtomically({{log, SyntheticLogCsv(*flight)},
                                  {truth + ".truth.csv", flight->truth_table}});
          }
        }
        py::dict columns;
        for (size_t c = 0; c < flight->log.columns.size(); ++c)
          columns[py::str(flight->log.columns[c])] =
              VectorView(flight->log.data[c], owner);
        py::dict result;
        result["columns"] = columns;
        result["truth"] = ParameterList(flight->truth);
        result["truth_table"] = flight->truth_table;
        result["samples"] = flight->samples();
        return result;
      },
      py::arg("maneuver"), py::arg("seed") = 1, py::arg("aircraft") = "",
      py::arg("fit") = py::none(), py::arg("log") = "",
      "Flies a maneuver file (flightid/simulate/synthetic_log.h) and records "
      "it with its sensors' noise: 'columns' (name -> samples in the "
      "recorder's unit, read-only views), the truth flown. aircraft: another "
      "model file; fit: fly a fit's estimates; log: also write the CSV and "
      "its truth table, as `flightid simulate --log` does.");

  m.def(
      "_init",
      [](const std::vector<std::string>& logs, const std::string& model,
         const std::string& out, const std::string& time) {
        ForgetInputsRead();  // a command of its own (inputs_read.h)
        InitOptions options;
        options.logs = logs;
        options.model = model;
        options.experiment = out.empty() && !logs.empty()
                                 ? ExperimentPathForLog(logs.front())
                                 : out;
        options.time_column = time;
        const InitSummary s = InitExperiment(options);
        if (!out.empty()) WriteFilesAtomically({{out, s.yaml}});
        py::list channels;
        for (const auto& g : s.channels) {
          py::dict d;
          d["model_name"] = g.model_name;
          d["column"] = g.column;
          d["unit"] = g.unit;
          d["why"] = g.why;
          channels.append(d);
        }
        py::dict result;
        result["text"] = s.yaml;
        result["experiment"] = options.experiment;
        result["channels"] = channels;
        result["time_column"] = s.time_column;
        result["segments"] = s.segments;
        result["next"] = s.next;
        result["complete"] = s.complete;
        return result;
      },
      py::arg("logs"), py::arg("model"), py::arg("out") = "",
      py::arg("time") = "");

  m.def(
      "_write_files_atomically",
      [](const std::vector<std::pair<std::string, std::string>>& files) {
        py::gil_scoped_release release;
        ForgetInputsRead();  // a command of its own (inputs_read.h)
        WriteFilesAtomically(files);
      },
      py::arg("files"),
      "(path, text) pairs written as one set (flightid/core/output_set.h): "
      "all complete or none replaced.");

  m.def(
      "design",
      [](const std::string& maneuver, std::vector<std::string> inputs,
         std::pair<double, double> band, double period, double sample_rate,
         double limit, const std::string& unit, const std::string& phases) {
        DesignSummary d;
        if (!maneuver.empty()) {
          const ManeuverSpec spec = ReadManeuverFile(maneuver);
          py::gil_scoped_release release;
          d = DesignManeuverInputs(spec);
        } else {
          MultisineDesignOptions o;
          o.inputs = std::move(inputs);
          o.f0_hz = band.first;
          o.f1_hz = band.second;
          o.period_s = period;
          o.sample_rate_hz = sample_rate;
          o.limit = limit;
          o.unit = unit;
          if (phases != "minimized" && phases != "schroeder")
            throw InputError("phases: '" + phases +
                             "' is not one of minimized, schroeder");
          o.minimize_peak_factor = phases == "minimized";
          py::gil_scoped_release release;
          d = DesignMultisines(o);
        }
        py::dict signals;
        py::list properties;
        for (const auto& s : d.signals) {
          signals[py::str(s.name)] = py::array_t<double>(
              static_cast<py::ssize_t>(s.samples.size()), s.samples.data());
          py::dict p;
          p["name"] = s.name;
          p["band_hz"] = py::make_tuple(s.band.low, s.band.high);
          p["peak"] = s.peak;
          p["relative_peak_factor"] = s.relative_peak_factor;
          p["schroeder_peak_factor"] = s.schroeder_peak_factor;
          properties.append(p);
        }
        py::dict result;
        result["duration_s"] = d.duration_s;
        result["sample_rate_hz"] = d.sample_rate_hz;
        result["signals"] = signals;
        result["properties"] = properties;
        result["text"] = d.Report();
        result["csv"] = d.Csv();
        return result;
      },
      py::arg("maneuver") = "", py::arg("inputs") = std::vector<std::string>{},
      py::arg("band") = std::make_pair(0.1, 2.0), py::arg("period") = 20.0,
      py::arg("sample_rate") = 50.0, py::arg("limit") = 1.0,
      py::arg("unit") = "deg", py::arg("phases") = "minimized",
      "Input signals for a flight test (flightid/pipeline/design_pipeline.h): "
      "a maneuver file's inputs, or orthogonal multisines on `inputs` over "
      "`band` (Hz) of `period` s, each of peak `limit` (in `unit`). "
      "'signals': name -> samples (SI); 'properties': -3 dB band, peak, "
      "relative peak factor.");
}

}  // namespace flightid::python
