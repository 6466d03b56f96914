// Experiments and fit options: flightid.load_experiment,
// flightid.experiment (assembled from numpy arrays and a model file, no CSV),
// flightid.FitOptions and flightid.check.
#include <pybind11/stl.h>

#include <filesystem>

#include "bindings.h"
#include "flightid/core/error.h"
#include "flightid/core/fit_options.h"
#include "flightid/core/names.h"
#include "flightid/identify/experiment.h"
#include "flightid/pipeline/check_pipeline.h"

namespace flightid::python {

namespace {

// An enum field of FitOptions as a Python str property, written with the
// names of its ToString/FromString table.
template <typename Enum>
void EnumProperty(py::class_<FitOptions>& c,
                  const char* name,
                  Enum FitOptions::*field,
                  const char* doc) {
  c.def_property(
      name, [field](const FitOptions& o) { return ToString(o.*field); },
      [field, name](FitOptions& o, const std::string& value) {
        Enum parsed;
        if (!FromString(value, &parsed))
          throw InputError(std::string("fit options: ") + name + ": '" + value +
                           "' is not one of " + ValidNames(Enum{}));
        o.*field = parsed;
      },
      doc);
}

std::vector<std::string> OptionNames(const py::object& options) {
  std::vector<std::string> names;
  for (const auto& n : py::module_::import("builtins").attr("dir")(options)) {
    const std::string s = py::str(n);
    if (!s.empty() && s[0] != '_') names.push_back(s);
  }
  return names;
}

py::dict SegmentDict(const Segment& s, py::handle owner) {
  py::dict d;
  d["name"] = s.name;
  d["file"] = s.file;
  d["dt"] = s.dt;
  d["time"] = VectorView(s.time, owner);
  d["inputs"] = MatrixView(s.inputs, owner);
  d["measured"] = MatrixView(s.measured, owner);
  d["initial_state"] = VectorView(s.initial_state, owner);
  return d;
}

// One segment of an experiment assembled from arrays: a flight log in memory
// (columns "time" and the given names) and its data item.
void AddArraySegment(const py::dict& segment,
                     size_t index,
                     ExperimentSpec* spec,
                     std::map<std::string, io::FlightLog>* logs) {
  DataSpec d;
  d.name = segment.contains("name")
               ? py::str(segment["name"]).cast<std::string>()
               : "segment" + std::to_string(index + 1);
  d.file = "<array " + d.name + ">";
  d.line = static_cast<int>(index + 1);
  if (!segment.contains("time"))
    throw InputError(spec->path, 0, 0, "segment " + d.name + " has no 'time'");
  io::FlightLog log;
  log.path = d.file;
  auto add = [&](const std::string& name, const py::handle& values) {
    const auto a =
        py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(
            values);
    if (!a || a.ndim() != 1)
      throw InputError(d.file, 0, 0,
                       "'" + name + "' is not a one-dimensional array");
    if (!log.data.empty() &&
        static_cast<size_t>(a.shape(0)) != log.data.front().size())
      throw InputError(d.file, 0, 0,
                       "'" + name + "' has " + std::to_string(a.shape(0)) +
                           " samples, 'time' " +
                           std::to_string(log.data.front().size()));
    if (log.Find(name) >= 0)
      throw InputError(d.file, 0, 0, "'" + name + "' is given twice");
    log.columns.push_back(name);
    log.data.emplace_back(a.data(), a.data() + a.shape(0));
  };
  add(spec->time_column, segment["time"]);
  if (segment.contains("data")) {
    for (const auto& [k, v] : segment["data"].cast<py::dict>())
      add(py::str(k), v);
  }
  for (size_t r = 0; r < log.data.front().size(); ++r)
    log.line_of_row.push_back(static_cast<int>(r + 1));
  if (segment.contains("window")) {
    const auto w = segment["window"].cast<std::pair<double, double>>();
    d.window_begin = w.first;
    d.window_end = w.second;
  }
  if (segment.contains("initial_state")) {
    for (const auto& [k, v] : segment["initial_state"].cast<py::dict>())
      d.initial_state[py::str(k)] = v.cast<double>();
  }
  for (const auto& key : segment) {
    const std::string k = py::str(key.first);
    if (k != "name" && k != "time" && k != "data" && k != "window" &&
        k != "initial_state")
      throw InputError(spec->path, 0, 0,
                       "segment " + d.name + ": unknown key '" + k + "'" +
                           DidYouMean(k, {"name", "time", "data", "window",
                                          "initial_state"}));
  }
  logs->emplace(d.file, std::move(log));
  spec->data.push_back(std::move(d));
}

}  // namespace

void BindExperiment(py::module_& m) {
  py::class_<FitOptions> options(
      m, "FitOptions",
      "The fit: block of an experiment file (flightid/core/fit_options.h); "
      "enums are the names the file uses ('output_error', 'zoh', ...). "
      "FitOptions(method='equation_error', outputs=['alpha', 'q']).");
  options.def(py::init([](py::kwargs kwargs) {
    auto o = std::make_unique<FitOptions>();
    py::object view = py::cast(o.get(), py::return_value_policy::reference);
    for (const auto& [key, value] : kwargs) {
      const std::string name = py::str(key);
      if (!py::hasattr(view, name.c_str()) || name[0] == '_')
        throw InputError("fit options: unknown option '" + name + "'" +
                         DidYouMean(name, OptionNames(view)));
      py::setattr(view, name.c_str(), value);
    }
    return o;
  }));
  EnumProperty(options, "method", &FitOptions::method,
               "output_error | equation_error | stepwise_regression");
  EnumProperty(options, "start_values", &FitOptions::start_values,
               "model | equation_error");
  EnumProperty(options, "initial_state", &FitOptions::initial_state,
               "first_sample | estimate");
  EnumProperty(options, "interpolation", &FitOptions::interpolation,
               "linear | zoh");
  EnumProperty(options, "robust_loss", &FitOptions::robust_loss,
               "none | huber | cauchy");
  EnumProperty(options, "multiple_shooting", &FitOptions::multiple_shooting,
               "never | auto | always");
  options.def_readwrite("outputs", &FitOptions::outputs)
      .def_readwrite("estimate_noise", &FitOptions::estimate_noise)
      .def_readwrite("noise_variance", &FitOptions::noise_variance)
      .def_readwrite("biases", &FitOptions::biases)
      .def_readwrite("max_iterations", &FitOptions::max_iterations)
      .def_readwrite("convergence", &FitOptions::convergence)
      .def_readwrite("resample_hz", &FitOptions::resample_hz)
      .def_readwrite("robust_scale", &FitOptions::robust_scale)
      .def_readwrite("f_in", &FitOptions::f_in)
      .def_readwrite("f_out", &FitOptions::f_out)
      .def_readwrite("shooting_interval_s", &FitOptions::shooting_interval_s)
      .def("is_valid",
           [](const FitOptions& o) {
             std::string why;
             const bool ok = o.IsValid(&why);
             return py::make_tuple(ok, why);
           })
      .def("__repr__", [](const FitOptions& o) {
        return "<flightid.FitOptions method=" + ToString(o.method) +
               " initial_state=" + ToString(o.initial_state) + ">";
      });

  py::class_<Experiment, std::shared_ptr<Experiment>>(
      m, "Experiment",
      "An experiment ready to fit (flightid/identify/experiment.h): the "
      "compiled model, the fitted outputs and one segment per maneuver.")
      .def_property_readonly("path",
                             [](const Experiment& e) { return e.spec.path; })
      .def_property_readonly("model",
                             [](const Experiment& e) {
                               return std::make_shared<Model>(Model{e.model});
                             })
      .def_property_readonly(
          "parameters",
          [](const Experiment& e) { return ParameterList(e.parameters); },
          "The start values, free/fixed, bounds and priors (SI).")
      .def_property_readonly(
          "fit_options", [](const Experiment& e) { return e.spec.fit; },
          "A copy of the experiment's fit: options.")
      .def_property_readonly(
          "output_names",
          [](const Experiment& e) {
            std::vector<std::string> names;
            for (int j : e.fit_outputs)
              names.push_back(
                  e.model->definition().outputs[static_cast<size_t>(j)].name);
            return names;
          })
      .def_property_readonly(
          "segments",
          [](py::object self) {
            py::list list;
            for (const auto& s : self.cast<const Experiment&>().segments)
              list.append(SegmentDict(s, self));
            return list;
          },
          "Per segment: name, file, dt, and read-only views of time, inputs "
          "(samples x model inputs), measured (samples x fitted outputs) and "
          "initial_state, SI.")
      .def_readonly("notes", &Experiment::notes)
      .def("describe", &DescribeExperiment,
           "What `flightid check` prints of it.")
      .def("__repr__", [](const Experiment& e) {
        return "<flightid.Experiment " + e.spec.path + ": model " +
               e.model->definition().name + ", " +
               std::to_string(e.segments.size()) + " segments>";
      });

  m.def(
      "load_experiment",
      [](const std::string& path) {
        return std::make_shared<Experiment>(LoadExperiment(path));
      },
      py::arg("path"),
      "Reads an experiment file, its model and logs, and checks them "
      "(InputError naming file, line and column).");

  m.def(
      "experiment",
      [](const std::string& model, py::object segments, py::object fit,
         const std::string& name) {
        ExperimentSpec spec;
        spec.path = name;
        spec.model_file = std::filesystem::absolute(model).string();
        if (!fit.is_none()) spec.fit = fit.cast<FitOptions>();
        std::string why;
        if (!spec.fit.IsValid(&why))
          throw InputError(name, 0, 0, "fit: " + why);
        std::map<std::string, io::FlightLog> logs;
        py::list list;
        if (py::isinstance<py::dict>(segments)) {
          list.append(segments);
        } else {
          list = py::list(segments);
        }
        for (size_t i = 0; i < list.size(); ++i)
          AddArraySegment(list[i].cast<py::dict>(), i, &spec, &logs);
        return std::make_shared<Experiment>(LoadExperiment(spec, logs));
      },
      py::arg("model"), py::arg("segments"), py::arg("fit") = py::none(),
      py::arg("name") = "<arrays>",
      "An experiment from numpy arrays and a model file, no CSV: `segments` "
      "is a dict (or a list of them) with 'time' (s), 'data' (model name -> "
      "samples, SI: the inputs and the measured outputs and states), and "
      "optionally 'name', 'window' (t0, t1) and 'initial_state' (dict). The "
      "arrays are copied once into the experiment.");

  m.def("check", &CheckFile, py::arg("path"),
        "What `flightid check` prints of an experiment, model or maneuver "
        "file or a table (InputError when it is not right).");
}

}  // namespace flightid::python
