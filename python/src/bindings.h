// The C++ side of `import flightid` (pybind11): the library's types and
// pipeline functions as Python classes and functions. The module is
// flightid._flightid; flightid/__init__.py re-exports it with the pure-Python
// parts (the Dask batch engine, the Jupyter display).
//
// Data are shared, not copied, where a view will do: a matrix or vector held
// by a C++ object (a fit's covariance, R, time histories; an experiment's
// segments; a linear model's A, B, C, D) is returned as a read-only numpy
// array whose base is the Python object that owns the C++ one, so the array
// keeps it alive. Arrays handed in (an experiment assembled from numpy arrays)
// are copied once into the library's own storage, which owns its data.
//
// Errors: flightid::InputError becomes flightid.InputError (a ValueError with
// .file, .line and .column), flightid::NumericalError flightid.NumericalError
// (an ArithmeticError). The long computations (fit, batch row, trim, design,
// simulate) release the GIL, so Python threads and Dask workers run them at
// once.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "flightid/core/parameter_set.h"
#include "flightid/models/compiled_model.h"

namespace flightid::python {

namespace py = pybind11;

// Read-only numpy views of data owned by `owner` (the array's base).
py::array MatrixView(const Eigen::MatrixXd& m, py::handle owner);
py::array VectorView(const Eigen::VectorXd& v, py::handle owner);
py::array VectorView(const std::vector<double>& v, py::handle owner);

// A compiled model file, shared by the experiments, fits and linear models
// made from it.
struct Model {
  std::shared_ptr<const CompiledModel> compiled;
};

// Model parameter values: the model file's, then those of `parameters` (a
// dict name -> SI value, a Fit, or None) matched by name. InputError for a
// name the model does not have.
std::vector<double> ParameterValues(const CompiledModel& model,
                                    const py::object& parameters);

// A ParameterSet as a list of dicts (name, kind, segment, value, unit, free,
// lower, upper, prior_mean, prior_sigma).
py::list ParameterList(const ParameterSet& parameters);

void BindErrors(py::module_& m);
void BindModel(py::module_& m);
void BindExperiment(py::module_& m);
void BindFit(py::module_& m);
void BindTools(py::module_& m);

}  // namespace flightid::python
