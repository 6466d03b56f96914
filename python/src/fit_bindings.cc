// Fits: flightid.fit (FitExperiment), flightid.load_fit (a fit's folder), the
// result's estimates, sigmas, covariance, R, time histories and metrics, and
// what is computed from a fit: modes, validation, prediction, the report; and
// the halves of `flightid batch` for the Dask engine.
#include <pybind11/complex.h>
#include <pybind11/stl.h>

#include <cmath>

#include "bindings.h"
#include "flightid/core/error.h"
#include "flightid/core/inputs_read.h"
#include "flightid/identify/experiment.h"
#include "flightid/models/linearize.h"
#include "flightid/pipeline/batch_pipeline.h"
#include "flightid/pipeline/fit_folder.h"
#include "flightid/pipeline/fit_pipeline.h"
#include "flightid/pipeline/fitted_model.h"
#include "flightid/pipeline/predict_pipeline.h"
#include "flightid/pipeline/report_pipeline.h"
#include "flightid/pipeline/validate_pipeline.h"

namespace flightid::python {

namespace {

using FitPtr = std::shared_ptr<FittedModel>;

py::dict ModeDict(const ModeWithUncertainty& m) {
  const ModeCharacteristics& c = m.mode.characteristics;
  py::dict d;
  d["kind"] = DisplayName(m.mode.kind);
  d["eigenvalue"] = c.eigenvalue;
  d["oscillatory"] = c.oscillatory;
  d["stable"] = c.stable();
  d["natural_frequency"] = c.natural_frequency;
  d["natural_frequency_sigma"] = m.natural_frequency_sigma;
  d["damping_ratio"] = c.damping_ratio;
  d["damping_ratio_sigma"] = m.damping_ratio_sigma;
  d["inverse_time_constant"] = c.inverse_time_constant;
  d["inverse_time_constant_sigma"] = m.inverse_time_constant_sigma;
  d["time_constant"] = c.time_constant;
  d["time_constant_sigma"] = m.time_constant_sigma;
  d["period"] = c.period;
  d["period_sigma"] = m.period_sigma;
  return d;
}

py::list MetricList(const std::vector<OutputFit>& fits) {
  py::list list;
  for (const auto& f : fits) {
    py::dict d;
    d["segment"] = f.segment;
    d["output"] = f.output;
    d["unit"] = f.unit;
    d["samples"] = f.samples;
    d["rms"] = f.rms;
    d["theil"] = f.theil;
    d["r_squared"] = f.r_squared;
    d["whiteness_outside"] = f.whiteness_outside;
    d["lags"] = f.lags;
    d["max_input_correlation"] = f.max_input_correlation;
    d["most_correlated_input"] = f.most_correlated_input;
    d["correlation_bound"] = f.correlation_bound;
    list.append(d);
  }
  return list;
}

// Estimates keyed by Label() ("Mq", "alpha0@3211").
py::dict EstimateField(const FitSummary& s,
                       double (*field)(const EstimatedParameter&)) {
  py::dict d;
  for (const auto& e : s.estimates) d[py::str(e.Label())] = field(e);
  return d;
}

FitOptions OptionsOf(const py::module_& m,
                     const py::object& options,
                     const Experiment& e) {
  if (options.is_none()) return e.spec.fit;
  if (py::isinstance<py::dict>(options))
    return m.attr("FitOptions")(**options.cast<py::dict>()).cast<FitOptions>();
  return options.cast<FitOptions>();
}

// "python3 script.py args: flightid.fit(<experiment>)", for the provenance.
std::string PythonCall(const Experiment& experiment) {
  std::string line = "python3";
  for (const auto& a : py::module_::import("sys").attr("argv"))
    line += " " + py::str(a).cast<std::string>();
  return line + ": flightid.fit(" + experiment.spec.path + ")";
}

FitPtr Fit(const Experiment& experiment, const FitOptions& fit, int threads) {
  FitPipelineOptions options;
  options.fit = fit;
  options.threads = threads;
  const std::string call = PythonCall(experiment);
  py::gil_scoped_release release;
  FitSummary summary = FitExperiment(experiment, options);
  summary.command_line = call;
  return std::make_shared<FittedModel>(
      FittedModelOf(std::move(summary), experiment.model, ""));
}

}  // namespace

void BindFit(py::module_& m) {
  py::class_<FittedModel, FitPtr>(
      m, "Fit",
      "The result of an identification (flightid/core/fit_summary.h) with "
      "its model: estimates, standard errors, the covariance as estimated, "
      "R, the fit metrics and the time histories. Arrays are read-only views "
      "of the result; dicts are keyed by the estimate's label ('Mq', "
      "'alpha0@segment').")
      .def_property_readonly(
          "converged", [](const FittedModel& f) { return f.fit.converged(); })
      .def_property_readonly(
          "usable",
          [](const FittedModel& f) { return f.fit.IsSolutionUsable(); },
          "Converged, and every free estimate identifiable.")
      .def_property_readonly(
          "termination",
          [](const FittedModel& f) { return ToString(f.fit.termination); })
      .def_property_readonly("message",
                             [](const FittedModel& f) { return f.fit.message; })
      .def_property_readonly(
          "method", [](const FittedModel& f) { return ToString(f.fit.method); })
      .def_property_readonly(
          "relaxations", [](const FittedModel& f) { return f.fit.relaxations; })
      .def_property_readonly(
          "solver_iterations",
          [](const FittedModel& f) { return f.fit.solver_iterations; })
      .def_property_readonly(
          "wall_time_s", [](const FittedModel& f) { return f.fit.wall_time_s; })
      .def_property_readonly("folder",
                             [](const FittedModel& f) { return f.folder; })
      .def_property_readonly(
          "estimates",
          [](const FittedModel& f) {
            return EstimateField(
                f.fit, [](const EstimatedParameter& e) { return e.value; });
          },
          "label -> value (SI), every model parameter and per-segment "
          "unknown.")
      .def_property_readonly(
          "sigma",
          [](const FittedModel& f) {
            return EstimateField(f.fit, [](const EstimatedParameter& e) {
              return e.standard_error;
            });
          },
          "label -> Cramer-Rao standard error (0 fixed, NaN not "
          "identifiable).")
      .def_property_readonly(
          "corrected_sigma",
          [](const FittedModel& f) {
            return EstimateField(f.fit, [](const EstimatedParameter& e) {
              return e.corrected_standard_error;
            });
          },
          "label -> standard error corrected for colored residuals (Morelli "
          "& Klein 1997).")
      .def_property_readonly(
          "parameters",
          [](const FittedModel& f) {
            py::list list;
            for (const auto& e : f.fit.estimates) {
              py::dict d;
              d["name"] = e.name;
              d["label"] = e.Label();
              d["kind"] = ToString(e.kind);
              d["segment"] = e.segment;
              d["value"] = e.value;
              d["unit"] = e.unit;
              d["sigma"] = e.standard_error;
              d["corrected_sigma"] = e.corrected_standard_error;
              d["start"] = e.start;
              d["free"] = e.free;
              d["identifiable"] = e.identifiable;
              d["at_bound"] = e.at_bound;
              list.append(d);
            }
            return list;
          },
          "Every estimate with all its fields.")
      .def_property_readonly(
          "free_names",
          [](const FittedModel& f) {
            std::vector<std::string> names;
            for (int i : f.fit.free_indices)
              names.push_back(f.fit.estimates[static_cast<size_t>(i)].Label());
            return names;
          },
          "The labels of the free estimates: the rows and columns of the "
          "covariance.")
      .def_property_readonly(
          "covariance",
          [](py::object self) {
            return MatrixView(self.cast<const FittedModel&>().fit.covariance,
                              self);
          },
          "Of the free estimates (free_names order), SI^2, as estimated.")
      .def_property_readonly("correlation",
                             [](const FittedModel& f) -> Eigen::MatrixXd {
                               return f.fit.Correlation();
                             })
      .def_property_readonly(
          "R",
          [](py::object self) {
            return VectorView(
                self.cast<const FittedModel&>().fit.noise_variance, self);
          },
          "The noise covariance R, diagonal: the variance of each fitted "
          "output (output_names order), SI^2.")
      .def_property_readonly(
          "output_names",
          [](const FittedModel& f) { return f.fit.output_names; })
      .def_property_readonly(
          "output_units",
          [](const FittedModel& f) { return f.fit.output_units; })
      .def_property_readonly(
          "input_names", [](const FittedModel& f) { return f.fit.input_names; })
      .def_property_readonly(
          "time_histories",
          [](py::object self) {
            py::list list;
            for (const auto& s : self.cast<const FittedModel&>().fit.segments) {
              py::dict d;
              d["name"] = s.name;
              d["file"] = s.file;
              d["dt"] = s.dt;
              d["time"] = VectorView(s.time, self);
              d["inputs"] = MatrixView(s.inputs, self);
              d["measured"] = MatrixView(s.measured, self);
              d["model"] = MatrixView(s.model, self);
              d["initial_state"] = VectorView(s.initial_state, self);
              list.append(d);
            }
            return list;
          },
          "Per segment: name, file, dt, and views of time, inputs (samples x "
          "model inputs), measured and model (samples x fitted outputs), "
          "initial_state, SI.")
      .def_property_readonly(
          "metrics",
          [](const FittedModel& f) { return MetricList(f.fit.fits); },
          "Per segment and output: rms, Theil U, R^2, whiteness, the largest "
          "residual-input correlation.")
      .def_property_readonly(
          "warnings", [](const FittedModel& f) { return f.fit.warnings; })
      .def_property_readonly("notes",
                             [](const FittedModel& f) {
                               std::vector<std::string> notes = f.fit.notes;
                               notes.insert(notes.end(), f.notes.begin(),
                                            f.notes.end());
                               return notes;
                             })
      .def_property_readonly("log",
                             [](const FittedModel& f) { return f.fit.log; })
      .def_property_readonly("version",
                             [](const FittedModel& f) { return f.fit.version; })
      .def_property_readonly("date",
                             [](const FittedModel& f) { return f.fit.date; })
      .def_property_readonly(
          "command_line",
          [](const FittedModel& f) { return f.fit.command_line; })
      .def_property_readonly(
          "files",
          [](const FittedModel& f) {
            py::list list;
            for (const auto& r : f.fit.files)
              list.append(py::make_tuple(r.role, r.path, r.sha256));
            return list;
          },
          "(role, path, SHA-256) of every input file.")
      .def_property_readonly("model",
                             [](const FittedModel& f) {
                               return std::make_shared<Model>(Model{f.model});
                             })
      .def("brief_report",
           [](const FittedModel& f) { return f.fit.BriefReport(); })
      .def(
          "full_report",
          [](const FittedModel& f) { return f.fit.FullReport(); },
          "The text `flightid fit` prints.")
      .def(
          "save",
          [](FittedModel& f, const std::string& folder, bool report) {
            ForgetInputsRead();  // a command of its own (inputs_read.h)
            f.folder = folder;
            WriteFitFolder(f, report);
          },
          py::arg("folder"), py::arg("report") = false,
          "Writes fit.json, estimates.csv and timehistories.csv (and with "
          "report, report.html and report.md) into `folder`, as one set.")
      .def(
          "operating_point",
          [](const FittedModel& f) {
            const OperatingPoint p = OperatingPointOf(f);
            const ModelDefinition& d = f.model->definition();
            py::dict states, inputs;
            for (size_t i = 0; i < d.states.size(); ++i)
              states[py::str(d.states[i].name)] = p.x[i];
            for (size_t i = 0; i < d.inputs.size(); ++i)
              inputs[py::str(d.inputs[i].name)] = p.u[i];
            py::dict result;
            result["description"] = p.description;
            result["states"] = states;
            result["inputs"] = inputs;
            return result;
          },
          "Where the fit's model is linearized (zero for a linear model, the "
          "trim nearest the data's mean flight condition otherwise).")
      .def(
          "linearize",
          [](const FittedModel& f) {
            const OperatingPoint p = OperatingPointOf(f);
            return std::make_shared<StateSpaceModel>(
                LinearizeModel(*f.model, f.values, p.x, p.u));
          },
          "The identified model's linearization at its operating point.")
      .def(
          "modes",
          [](const FittedModel& f) {
            py::list list;
            for (const auto& mode : ModesOf(f, OperatingPointOf(f)).modes)
              list.append(ModeDict(mode));
            return list;
          },
          "The identified model's modes with their 1-sigma intervals (first "
          "order from the covariance): wn, zeta, 1/tau, ...")
      .def(
          "report_html",
          [](const FittedModel& f, const std::string& reference) {
            ReportOptions options;
            options.reference = reference;
            options.use_folder_requests = !f.folder.empty();
            return ReportFit(f, options).html;
          },
          py::arg("reference") = "",
          "The HTML report (flightid/report/html_report.h); with `reference`, "
          "the comparison with that table.")
      .def("__repr__", [](const FittedModel& f) {
        return "<flightid.Fit " + f.fit.model_name + ": " +
               f.fit.BriefReport() + ">";
      });

  m.def(
      "fit",
      [m](const Experiment& experiment, py::object options, int threads) {
        return Fit(experiment, OptionsOf(m, options, experiment), threads);
      },
      py::arg("experiment"), py::arg("options") = py::none(),
      py::arg("threads") = 0,
      "Identifies the experiment (flightid/pipeline/fit_pipeline.h, "
      "FitExperiment) with its own fit: options, or `options` (a "
      "FitOptions or a dict of them). threads: for a multi-maneuver fit, 0 "
      "one per core.");

  m.def(
      "load_fit",
      [](const std::string& folder) {
        return std::make_shared<FittedModel>(LoadFittedModel(folder));
      },
      py::arg("folder"),
      "A fit's folder read back (fit.json, timehistories.csv).");

  m.def(
      "validate",
      [](const FittedModel& f, const std::string& reference,
         double sigma_limit) {
        const FitValidation v = ValidateFit(f, reference, {sigma_limit});
        py::list derivatives;
        for (const auto& c : v.report.derivatives) {
          py::dict d;
          d["name"] = c.name;
          d["unit"] = c.unit;
          d["estimate"] = c.estimate;
          d["sigma"] = c.sigma;
          d["reference"] = c.reference;
          d["reference_sigma"] = c.reference_sigma;
          d["difference"] = c.difference;
          d["sigmas"] = c.sigmas;
          d["relative"] = c.relative;
          d["pass"] = c.pass;
          derivatives.append(d);
        }
        py::list modes;
        for (const auto& mode : v.modes.modes) modes.append(ModeDict(mode));
        py::dict result;
        result["derivatives"] = derivatives;
        result["passed"] = v.report.passed();
        result["failed"] = v.report.failed();
        result["modes"] = modes;
        result["text"] = v.report.FormatText();
        return result;
      },
      py::arg("fit"), py::arg("reference"), py::arg("sigma_limit") = 3.0,
      "The estimates and modes against a reference table "
      "(flightid/pipeline/validate_pipeline.h): per derivative the "
      "difference in sigma and pass/fail.");

  m.def(
      "predict",
      [](const FittedModel& f, const Experiment& experiment) {
        PredictionSummary p;
        {
          py::gil_scoped_release release;
          p = PredictWithFit(f, experiment);
        }
        py::dict result;
        result["output_names"] = p.output_names;
        result["metrics"] = MetricList(p.fits);
        py::list outputs;
        for (const auto& y : p.model_outputs) outputs.append(py::cast(y));
        result["model_outputs"] = outputs;
        result["parameters_not_given"] = p.parameters_not_given;
        return result;
      },
      py::arg("fit"), py::arg("experiment"),
      "The identified model flown through maneuvers the fit did not use.");

  // `flightid batch`, whole and in halves (flightid/pipeline/batch_pipeline.h).
  m.def(
      "read_manifest",
      [](const std::string& path) {
        py::list rows;
        for (const auto& r : ReadManifest(path))
          rows.append(py::make_tuple(r.experiment, r.out, r.line));
        return rows;
      },
      py::arg("path"));
  m.def(
      "fit_batch_row",
      [](const std::string& experiment, const std::string& out, int line) {
        BatchRowResult r;
        {
          py::gil_scoped_release release;
          r = FitBatchRow({experiment, out, line});
        }
        return py::make_tuple(r.skipped, r.exit_code, r.text);
      },
      py::arg("experiment"), py::arg("out"), py::arg("line") = 0,
      "One manifest row fitted into its folder, as `flightid batch` does it: "
      "(skipped, exit code, one-line summary or error).");
  m.def(
      "_batch",
      [](py::object rows_or_manifest, int jobs, int shard, int shards,
         py::object done) {
        BatchSummary summary;
        if (done.is_none()) {
          BatchOptions options;
          options.jobs = jobs;
          options.shard = shard;
          options.shards = shards;
          const auto rows = ReadManifest(rows_or_manifest.cast<std::string>());
          py::gil_scoped_release release;
          summary = RunBatch(rows, options);
        } else {
          std::vector<BatchRowResult> results;
          for (const auto& item : done.cast<py::list>()) {
            const auto t = item.cast<py::tuple>();
            BatchRowResult r;
            r.row = {t[0].cast<std::string>(), t[1].cast<std::string>(),
                     t[2].cast<int>()};
            r.skipped = t[3].cast<bool>();
            r.exit_code = t[4].cast<int>();
            r.text = t[5].cast<std::string>();
            results.push_back(std::move(r));
          }
          py::gil_scoped_release release;
          summary = SummarizeBatch(std::move(results));
        }
        py::list rows;
        for (const auto& r : summary.rows)
          rows.append(py::make_tuple(r.row.experiment, r.row.out, r.row.line,
                                     r.skipped, r.exit_code, r.text));
        return py::make_tuple(rows, summary.table, summary.csv,
                              summary.failed());
      },
      py::arg("manifest"), py::arg("jobs") = 0, py::arg("shard") = 0,
      py::arg("shards") = 1, py::arg("done") = py::none());
  m.def(
      "batch_summary_path",
      [](const std::string& manifest, int shard, int shards) {
        BatchOptions options;
        options.shard = shard;
        options.shards = shards;
        return BatchSummaryPath(manifest, options);
      },
      py::arg("manifest"), py::arg("shard") = 0, py::arg("shards") = 1);
}

}  // namespace flightid::python
