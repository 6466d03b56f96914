// flightid._flightid: the module, its exceptions and the numpy views shared by
// the bindings (bindings.h).
#include <pybind11/stl.h>

#include "bindings.h"
#include "flightid/core/error.h"
#include "flightid/core/names.h"
#include "flightid/core/version.h"
#include "flightid/pipeline/fitted_model.h"

namespace flightid::python {

namespace {

// Marks `a` read-only: the data belong to a C++ object that other views and
// the library share.
py::array ReadOnly(py::array a) {
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

}  // namespace

py::array MatrixView(const Eigen::MatrixXd& m, py::handle owner) {
  // Eigen is column-major: element (i, j) at data + i + j * rows.
  const py::ssize_t rows = m.rows(), cols = m.cols();
  const py::ssize_t item = sizeof(double);
  return ReadOnly(
      py::array_t<double>({rows, cols}, {item, item * rows}, m.data(), owner));
}

py::array VectorView(const Eigen::VectorXd& v, py::handle owner) {
  return ReadOnly(py::array_t<double>(
      {static_cast<py::ssize_t>(v.size())},
      {static_cast<py::ssize_t>(sizeof(double))}, v.data(), owner));
}

py::array VectorView(const std::vector<double>& v, py::handle owner) {
  return ReadOnly(py::array_t<double>(
      {static_cast<py::ssize_t>(v.size())},
      {static_cast<py::ssize_t>(sizeof(double))}, v.data(), owner));
}

std::vector<double> ParameterValues(const CompiledModel& model,
                                    const py::object& parameters) {
  std::vector<double> values;
  for (const auto& p : model.definition().parameters) values.push_back(p.value);
  if (parameters.is_none()) return values;
  if (py::isinstance<FittedModel>(parameters))
    return ParameterValuesFor(model, parameters.cast<const FittedModel&>().fit);
  for (const auto& [key, value] : parameters.cast<py::dict>()) {
    const std::string name = py::str(key);
    const int i = model.FindParameter(name);
    if (i < 0) {
      std::vector<std::string> names;
      for (const auto& p : model.definition().parameters)
        names.push_back(p.name);
      throw InputError(model.definition().file, 0, 0,
                       "'" + name + "' is not a parameter of the model" +
                           DidYouMean(name, names));
    }
    values[static_cast<size_t>(i)] = value.cast<double>();
  }
  return values;
}

py::list ParameterList(const ParameterSet& parameters) {
  py::list list;
  auto optional = [](const std::optional<double>& v) -> py::object {
    return v ? py::cast(*v) : py::none();
  };
  for (const auto& p : parameters) {
    py::dict d;
    d["name"] = p.name;
    d["kind"] = ToString(p.kind);
    d["segment"] = p.segment;
    d["value"] = p.value;
    d["unit"] = p.unit;
    d["free"] = p.free;
    d["lower"] = optional(p.lower);
    d["upper"] = optional(p.upper);
    d["prior_mean"] = optional(p.prior_mean);
    d["prior_sigma"] = optional(p.prior_sigma);
    list.append(d);
  }
  return list;
}

void BindErrors(py::module_& m) {
  // Created once and kept for the life of the interpreter (the translator
  // below refers to them).
  static PyObject* input_error = PyErr_NewExceptionWithDoc(
      "flightid.InputError",
      "Bad user data (a file, a table, a value): .file, .line and .column "
      "name the place (0 where not applicable), as in the message "
      "'file:line:column: what'.",
      PyExc_ValueError, nullptr);
  static PyObject* numerical_error = PyErr_NewExceptionWithDoc(
      "flightid.NumericalError",
      "A computation the data make impossible (a diverging simulation, a "
      "singular matrix); the message names the symbol or time.",
      PyExc_ArithmeticError, nullptr);
  m.attr("InputError") = py::handle(input_error);
  m.attr("NumericalError") = py::handle(numerical_error);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object error = py::reinterpret_borrow<py::object>(input_error)(
          std::string(e.what()));
      error.attr("file") = e.file();
      error.attr("line") = e.line();
      error.attr("column") = e.column();
      PyErr_SetObject(input_error, error.ptr());
    } catch (const NumericalError& e) {
      PyErr_SetString(numerical_error, e.what());
    }
  });
}

}  // namespace flightid::python

PYBIND11_MODULE(_flightid, m) {
  namespace fp = flightid::python;
  m.doc() =
      "flightid: aircraft system identification (the C++ library's types and "
      "pipeline functions; see the package flightid).";
  m.attr("__version__") = flightid::VersionString();
  fp::BindErrors(m);
  fp::BindModel(m);
  fp::BindExperiment(m);
  fp::BindFit(m);
  fp::BindTools(m);
}
