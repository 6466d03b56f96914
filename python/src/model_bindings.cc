// Models, linear models and their modes: flightid.load_model, Model.simulate,
// flightid.trim, flightid.linearize and flightid.modes.
#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "flightid/core/error.h"
#include "flightid/core/fit_options.h"
#include "flightid/core/names.h"
#include "flightid/io/model_file.h"
#include "flightid/io/state_space_file.h"
#include "flightid/models/aircraft_linearization.h"
#include "flightid/models/derivative_table.h"
#include "flightid/models/linearize.h"
#include "flightid/modes/aircraft_modes.h"
#include "flightid/modes/modal_analysis.h"
#include "flightid/pipeline/fitted_model.h"
#include "flightid/simulate/model_simulation.h"
#include "flightid/trim/model_trim.h"
#include "flightid/trim/operating_point.h"

namespace flightid::python {

namespace {

py::list Quantities(const std::vector<DeclaredQuantity>& q) {
  py::list list;
  for (const auto& x : q) list.append(py::make_tuple(x.name, x.DisplayUnit()));
  return list;
}

py::list Signals(const std::vector<Signal>& signals) {
  py::list list;
  for (const auto& s : signals) list.append(py::make_tuple(s.name, s.unit));
  return list;
}

// A state, input or output name -> index map argument (dict name -> value),
// as the library takes them (std::map).
std::map<std::string, double> NameValues(const py::object& o) {
  std::map<std::string, double> values;
  if (o.is_none()) return values;
  for (const auto& [k, v] : o.cast<py::dict>())
    values[py::str(k)] = v.cast<double>();
  return values;
}

py::dict ModeDict(const Mode& mode) {
  const ModeCharacteristics& c = mode.characteristics;
  py::dict d;
  d["kind"] = DisplayName(mode.kind);
  d["eigenvalue"] = c.eigenvalue;
  d["oscillatory"] = c.oscillatory;
  d["stable"] = c.stable();
  d["natural_frequency"] = c.natural_frequency;
  d["damping_ratio"] = c.damping_ratio;
  d["inverse_time_constant"] = c.inverse_time_constant;
  d["time_constant"] = c.time_constant;
  d["period"] = c.period;
  d["note"] = mode.note;
  return d;
}

py::list ModeList(const ModalAnalysis& analysis) {
  py::list list;
  for (const auto& m : analysis.modes) list.append(ModeDict(m));
  return list;
}

}  // namespace

void BindModel(py::module_& m) {
  py::class_<Model, std::shared_ptr<Model>>(
      m, "Model",
      "A compiled model file (flightid/models/compiled_model.h): names and "
      "units of its states, inputs, outputs and parameters; values are not "
      "part of it (they are passed as `parameters`).")
      .def_property_readonly(
          "name",
          [](const Model& self) { return self.compiled->definition().name; })
      .def_property_readonly(
          "file",
          [](const Model& self) { return self.compiled->definition().file; })
      .def_property_readonly(
          "states",
          [](const Model& self) {
            return Quantities(self.compiled->definition().states);
          })
      .def_property_readonly(
          "inputs",
          [](const Model& self) {
            return Quantities(self.compiled->definition().inputs);
          })
      .def_property_readonly(
          "outputs",
          [](const Model& self) {
            py::list list;
            for (const auto& o : self.compiled->definition().outputs)
              list.append(py::make_tuple(o.name, o.DisplayUnit()));
            return list;
          })
      .def_property_readonly(
          "parameters",
          [](const Model& self) {
            return ParameterList(ParameterSet::FromDeclarations(
                self.compiled->definition().parameters));
          },
          "The model file's parameters (start values, free/fixed, bounds, "
          "priors), SI.")
      .def_property_readonly(
          "is_linear",
          [](const Model& self) { return self.compiled->is_affine(); })
      .def(
          "simulate",
          [](const Model& self, const Eigen::MatrixXd& inputs, double dt,
             py::object x0, py::object parameters,
             const std::string& interpolation) {
            const CompiledModel& model = *self.compiled;
            if (inputs.cols() != model.num_inputs())
              throw InputError(model.definition().file, 0, 0,
                               "inputs have " + std::to_string(inputs.cols()) +
                                   " columns; the model has " +
                                   std::to_string(model.num_inputs()) +
                                   " inputs");
            if (!(dt > 0)) throw InputError("dt must be positive");
            InputInterpolation mode;
            if (!FromString(interpolation, &mode))
              throw InputError("interpolation: '" + interpolation +
                               "' is not one of " +
                               ValidNames(InputInterpolation{}));
            const std::vector<double> values =
                ParameterValues(model, parameters);
            std::vector<double> x, u_unused;
            NamedOperatingPoint(model, NameValues(x0), "x0", &x, &u_unused);
            std::vector<int> outputs(static_cast<size_t>(model.num_outputs()));
            for (int j = 0; j < model.num_outputs(); ++j)
              outputs[static_cast<size_t>(j)] = j;
            const py::ssize_t n = inputs.rows(), ny = model.num_outputs();
            py::array_t<double> y({n, ny});
            int failed = -1;
            {
              py::gil_scoped_release release;
              std::vector<double> workspace;
              failed = SimulateOutputs(model, inputs, dt, mode, values.data(),
                                       x.data(), outputs, workspace,
                                       y.mutable_data());
            }
            if (failed >= 0)
              throw NumericalError("the simulation is not finite at t = " +
                                   FormatNumber("%.6g", failed * dt) + " s");
            return y;
          },
          py::arg("inputs"), py::arg("dt"), py::arg("x0") = py::none(),
          py::arg("parameters") = py::none(),
          py::arg("interpolation") = "linear",
          "Flies the model (RK4 at dt, inputs linear between samples or "
          "'zoh') through `inputs` (samples x model inputs, SI) from the state "
          "`x0` (dict name -> SI, others 0); returns samples x outputs (SI).")
      .def("__repr__", [](const Model& self) {
        const ModelDefinition& d = self.compiled->definition();
        return "<flightid.Model " + d.name + ": " +
               std::to_string(d.states.size()) + " states, " +
               std::to_string(d.inputs.size()) + " inputs, " +
               std::to_string(d.outputs.size()) + " outputs, " +
               std::to_string(d.parameters.size()) + " parameters>";
      });

  m.def(
      "load_model",
      [](const std::string& path) {
        return std::make_shared<Model>(Model{LoadModelFile(path)});
      },
      py::arg("path"), "Reads a model file, checks its units and compiles it.");

  py::class_<StateSpaceModel, std::shared_ptr<StateSpaceModel>>(
      m, "StateSpace",
      "x' = A x + B u, y = C x + D u with names and SI units "
      "(flightid/core/state_space.h); A, B, C, D are read-only views.")
      .def_readonly("description", &StateSpaceModel::description)
      .def_property_readonly("A",
                             [](py::object self) {
                               return MatrixView(
                                   self.cast<const StateSpaceModel&>().A, self);
                             })
      .def_property_readonly("B",
                             [](py::object self) {
                               return MatrixView(
                                   self.cast<const StateSpaceModel&>().B, self);
                             })
      .def_property_readonly("C",
                             [](py::object self) {
                               return MatrixView(
                                   self.cast<const StateSpaceModel&>().C, self);
                             })
      .def_property_readonly("D",
                             [](py::object self) {
                               return MatrixView(
                                   self.cast<const StateSpaceModel&>().D, self);
                             })
      .def_property_readonly(
          "states", [](const StateSpaceModel& s) { return Signals(s.states); })
      .def_property_readonly(
          "inputs", [](const StateSpaceModel& s) { return Signals(s.inputs); })
      .def_property_readonly(
          "outputs",
          [](const StateSpaceModel& s) { return Signals(s.outputs); })
      .def("__repr__", [](const StateSpaceModel& s) {
        return "<flightid.StateSpace " + std::to_string(s.num_states()) +
               " states, " + std::to_string(s.num_inputs()) + " inputs, " +
               std::to_string(s.num_outputs()) + " outputs: " + s.description +
               ">";
      });

  m.def(
      "linearize",
      [](const Model& model, py::object at, py::object parameters) {
        const std::vector<double> values =
            ParameterValues(*model.compiled, parameters);
        std::vector<double> x, u;
        NamedOperatingPoint(*model.compiled, NameValues(at), "at", &x, &u);
        return std::make_shared<StateSpaceModel>(
            LinearizeModel(*model.compiled, values, x, u));
      },
      py::arg("model"), py::arg("at") = py::none(),
      py::arg("parameters") = py::none(),
      "The linear model at an operating point `at` (dict of states and "
      "inputs, SI; others 0) by automatic differentiation "
      "(flightid/models/linearize.h). `parameters`: dict name -> value or a "
      "Fit (its estimates).");

  m.def(
      "aircraft_blocks",
      [](const StateSpaceModel& linear, py::object at) {
        const std::map<std::string, double> point = NameValues(at);
        std::vector<double> x0;
        for (const auto& s : linear.states) {
          const auto it = point.find(s.name);
          x0.push_back(it == point.end() ? 0.0 : it->second);
        }
        const AircraftBlocks blocks = ExtractAircraftBlocks(linear, x0);
        py::dict derivatives;
        for (const auto& d : blocks.derivatives)
          derivatives[py::str(d.name)] = d.value;
        py::dict result;
        result["longitudinal"] =
            blocks.has_longitudinal
                ? py::cast(
                      std::make_shared<StateSpaceModel>(blocks.longitudinal))
                : py::none();
        result["lateral"] =
            blocks.has_lateral
                ? py::cast(std::make_shared<StateSpaceModel>(blocks.lateral))
                : py::none();
        result["derivatives"] = derivatives;
        result["coupling"] = blocks.coupling;
        return result;
      },
      py::arg("linear"), py::arg("at") = py::none(),
      "The longitudinal [u/V, alpha, q, theta] and lateral [beta, p, phi, r] "
      "blocks in stability axes of an aircraft model's linearization at the "
      "state `at` (flightid/models/aircraft_linearization.h), the "
      "dimensional derivatives read from them and how much they leave out "
      "('coupling', 0 at a wings-level trim).");

  m.def(
      "trim",
      [](const Model& model, py::object given, std::vector<std::string> free,
         std::vector<std::string> zero, py::object hold,
         py::object parameters) {
        TrimOptions options;
        options.given = NameValues(given);
        options.free = std::move(free);
        options.zero = std::move(zero);
        options.hold = NameValues(hold);
        const std::vector<double> values =
            ParameterValues(*model.compiled, parameters);
        TrimSummary trim;
        {
          py::gil_scoped_release release;
          trim = TrimModel(*model.compiled, values, options);
        }
        const ModelDefinition& d = model.compiled->definition();
        py::dict states, inputs, outputs;
        for (size_t i = 0; i < d.states.size(); ++i)
          states[py::str(d.states[i].name)] = trim.x[i];
        for (size_t i = 0; i < d.inputs.size(); ++i)
          inputs[py::str(d.inputs[i].name)] = trim.u[i];
        for (size_t i = 0; i < d.outputs.size() && i < trim.y.size(); ++i)
          outputs[py::str(d.outputs[i].name)] = trim.y[i];
        py::dict result;
        result["trimmed"] = trim.IsSolutionUsable();
        result["message"] = trim.message;
        result["residual_norm"] = trim.residual_norm;
        result["iterations"] = trim.iterations;
        result["states"] = states;
        result["inputs"] = inputs;
        result["outputs"] = outputs;
        result["text"] = FormatTrim(*model.compiled, trim);
        return result;
      },
      py::arg("model"), py::arg("given") = py::none(),
      py::arg("free") = std::vector<std::string>{},
      py::arg("zero") = std::vector<std::string>{},
      py::arg("hold") = py::none(), py::arg("parameters") = py::none(),
      "The trim of a model (flightid/trim/model_trim.h): the `free` states "
      "and inputs that make the `zero` derivatives ('<state>_dot') vanish and "
      "hold the `hold` outputs, the others at `given` (SI).");

  m.def(
      "_modes_of_state_space",
      [](const StateSpaceModel& model) {
        return ModeList(AnalyzeModes(model));
      },
      py::arg("model"));
  m.def(
      "_modes_of_table",
      [](const std::string& path) {
        if (io::LooksLikeStateSpaceFile(path))
          return ModeList(AnalyzeModes(io::ReadStateSpaceFile(path)));
        py::list list;
        for (const auto& model :
             AnalyzeAircraftModes(ReadAircraftTable(path), "native").models)
          for (const auto& mode : model.analysis.modes)
            list.append(ModeDict(mode));
        return list;
      },
      py::arg("path"));
}

}  // namespace flightid::python
