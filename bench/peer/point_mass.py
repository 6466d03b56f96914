#!/usr/bin/python3
"""The hard-start point-mass output-error fit written the way engineers write it in Python.

The fit of bench/peer/point_mass_hard_start/experiment.yaml: the nonlinear longitudinal
point-mass model of datasets/models/longitudinal_point_mass.yaml (states V, alpha, theta, q;
inputs de, FE; outputs V, alpha, theta, q, qdot, ax, az; 11 free coefficients), 600 samples at
10 Hz from the trim state, the start values far from the truth. The model is not written out
here: its constants, definitions, state equations and output equations are read from the model
file (python3-yaml) and turned into two numpy functions, so the peers fly the same equations as
flightid. The experiment file gives the log, its columns and units, the initial state and the
fitted outputs.

The two peers and the integration are those of output_error_peers.py. The textbook peer
simulates one parameter vector at a time (scipy least_squares differences it). The careful peer
has exact sensitivities of the discrete simulation by complex steps (Squire & Trapp, "Using
complex variables to estimate derivatives of real functions", SIAM Review 40(1), 1998;
Martins, Sturdza & Alonso, ACM TOMS 29(3), 2003): parameter j is perturbed by i h with h = 1e-30
(no subtraction, so no cancellation: dy/dtheta_j = Im y / h to machine precision, as flightid's
dual numbers give), all 11 perturbed vectors in one vectorized complex RK4 loop.

    point_mass.py textbook|careful EXPERIMENT.YAML START.CSV   -> JSON on stdout
START.CSV is flightid's estimates.csv (columns name, value, start, ...): the start values are read
from it, so every program starts from the same point.
"""
import ast
import math
import os
import re
import sys

import numpy as np
import yaml

from output_error_peers import careful, read_start, report, rk4_history, textbook

# The functions of model files (docs/model-file.md) this peer evaluates, as numpy's: analytic,
# so complex steps pass through them. abs, min, max, tables and the atmosphere are refused.
FUNCTIONS = {f: "np." + f for f in ("sin", "cos", "tan", "sqrt", "exp", "log")}
FUNCTIONS.update({"asin": "np.arcsin", "acos": "np.arccos", "atan": "np.arctan",
                  "atan2": "np.arctan2"})
# Unit symbols to SI (lib/flightid/core/units.cc); the SI ones are 1.
UNITS = {"-": 1.0, "1": 1.0, "m": 1.0, "kg": 1.0, "s": 1.0, "N": 1.0, "rad": 1.0, "Pa": 1.0,
         "K": 1.0, "deg": math.pi / 180.0, "ft": 0.3048}


def si_factor(unit):
    """The factor to SI of a unit such as kg*m^2, m/s^2, 1/rad or deg/s."""
    factor, sign = 1.0, 1
    for token in re.findall(r"[*/]|[^*/]+", str(unit).replace(" ", "")):
        if token in "*/":
            sign = 1 if token == "*" else -1
            continue
        symbol, _, power = token.partition("^")
        if symbol not in UNITS:
            sys.exit(f"point_mass.py: unit '{unit}': symbol '{symbol}' is not one this peer "
                     f"converts ({', '.join(UNITS)})")
        factor *= UNITS[symbol] ** (sign * float(power or 1))
    return factor


def python_expression(text, where):
    """A model-file expression as numpy code, and the names it uses."""
    code = str(text).strip().replace("^", "**")
    try:
        tree = ast.parse(code, mode="eval")
    except SyntaxError as e:
        sys.exit(f"{where}: cannot read '{text}' ({e.msg})")
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
                sys.exit(f"{where}: '{text}': this peer evaluates only "
                         f"{', '.join(FUNCTIONS)}")
            node.func.id = FUNCTIONS[node.func.id]
        elif isinstance(node, ast.Name) and not node.id.startswith("np."):
            names.add(node.id)
    return ast.unparse(tree), names


class Model:
    """A model file as numpy functions derivatives(x, u, p) and outputs(x, u, p): x[i], u[i],
    p[i] are state, input and parameter i (scalars or arrays that broadcast together)."""

    def __init__(self, path):
        with open(path) as f:
            doc = yaml.safe_load(f)
        if "include" in doc or "tables" in doc:
            sys.exit(f"{path}: include and tables are not read by this peer")
        self.states = list(doc["states"])
        self.inputs = list(doc["inputs"])
        self.parameters = list(doc["parameters"])
        self.values = np.array([float(p["value"]) * si_factor(p.get("unit", "-"))
                                for p in doc["parameters"].values()])
        self.free = [name for name, p in doc["parameters"].items() if p.get("free", True)]
        constants = {name: float(c["value"]) * si_factor(c.get("unit", "-"))
                     for name, c in (doc.get("constants") or {}).items()}
        assigned = {}  # name -> (code, names used): definitions and x_dot equations
        for line in list(doc.get("definitions") or []) + list(doc["equations"]):
            name, _, expression = str(line).partition("=")
            assigned[name.strip()] = python_expression(expression, f"{path}: {name.strip()}")
        self.outputs = list(doc["outputs"])
        outputs = []
        for name, spec in doc["outputs"].items():
            if isinstance(spec, dict) and "equation" in spec:
                outputs.append(python_expression(spec["equation"], f"{path}: output {name}")[0])
            elif name in self.states:
                outputs.append(name)
            else:
                sys.exit(f"{path}: output {name} is neither a state nor an equation")
        derivatives = [s + "_dot" for s in self.states]
        head = ([f"    {s} = x[{i}]" for i, s in enumerate(self.states)] +
                [f"    {s} = u[{i}]" for i, s in enumerate(self.inputs)] +
                [f"    {s} = p[{i}]" for i, s in enumerate(self.parameters)] +
                [f"    {line}" for line in self._in_order(assigned, constants)])
        source = ("def derivatives(x, u, p):\n" + "\n".join(head) +
                  f"\n    return np.stack(np.broadcast_arrays({', '.join(derivatives)}))\n\n"
                  "def outputs(x, u, p):\n" + "\n".join(head) +
                  f"\n    return np.stack(np.broadcast_arrays({', '.join(outputs)}))\n")
        namespace = {"np": np, **constants}
        exec(compile(source, f"<the equations of {path}>", "exec"), namespace)
        self.derivatives, self.output_function = namespace["derivatives"], namespace["outputs"]

    def _in_order(self, assigned, constants):
        """The definitions and equations as assignments, each after what it uses."""
        known = set(self.states) | set(self.inputs) | set(self.parameters) | set(constants)
        lines, left = [], dict(assigned)
        while left:
            ready = [n for n, (_, used) in left.items() if used <= known]
            if not ready:
                sys.exit(f"unknown names or a cycle among {', '.join(left)}")
            for n in ready:
                lines.append(f"{n} = {left.pop(n)[0]}")
                known.add(n)
        return lines


def read_columns(path):
    """A flightid CSV log: {column: samples}."""
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    header = lines[0].strip().split(",")
    data = np.array([[float(c) for c in line.split(",")] for line in lines[1:]])
    return {name: data[:, i] for i, name in enumerate(header)}


def channel(columns, spec):
    """A channel of the experiment in SI: a column name, or {column:, unit:}."""
    if isinstance(spec, str):
        return columns[spec]
    if "column" not in spec:
        sys.exit("point_mass.py: this peer reads channels that name a column")
    return columns[spec["column"]] * si_factor(spec.get("unit", "-"))


class Case:
    """The experiment: one data item, its initial state, the inputs and the fitted outputs."""

    def __init__(self, experiment):
        with open(experiment) as f:
            doc = yaml.safe_load(f)
        here = os.path.dirname(os.path.abspath(experiment))
        self.model = Model(os.path.join(here, doc["model"]))
        if len(doc["data"]) != 1:
            sys.exit(f"{experiment}: this peer fits one data item")
        item = doc["data"][0]
        columns = read_columns(os.path.join(here, item["file"]))
        t = columns[doc["time"]]
        self.dt = t[1] - t[0]
        m, channels = self.model, doc["channels"]
        self.u = np.column_stack([channel(columns, channels[i]) for i in m.inputs])
        fitted = (doc.get("fit") or {}).get("outputs") or [o for o in m.outputs if o in channels]
        self.fitted = [m.outputs.index(o) for o in fitted]
        self.z = np.column_stack([channel(columns, channels[o]) for o in fitted])
        given = item.get("initial_state") or {}
        self.x0 = np.array([float(given.get(s, 0.0)) for s in m.states])
        self.free = [m.parameters.index(p) for p in m.free]

    def full(self, theta, dtype=float):
        """All parameters (the fixed at their model value) for free parameters theta."""
        p = self.model.values.astype(dtype)
        p[self.free] = theta
        return p

    def simulate(self, theta):
        """The fitted outputs (N, outputs) of one parameter vector."""
        m, p = self.model, self.full(theta)
        xs = rk4_history(lambda x, u: m.derivatives(x, u, p), self.x0, self.u, self.dt)
        return m.output_function(xs.T, self.u.T, p)[self.fitted].T

    def complex_step_sensitivities(self, theta, h=1e-30):
        """Outputs (N, outputs) and sensitivities (N, parameters, outputs), every complex step
        in one batch: column j of the state and parameter arrays carries theta + i h e_j."""
        n, m = len(theta), self.model
        P = np.repeat(self.full(theta, complex)[:, None], n, axis=1)
        P[self.free, range(n)] += 1j * h
        x0 = np.repeat(self.x0.astype(complex)[:, None], n, axis=1)
        xs = rk4_history(lambda x, u: m.derivatives(x, u, P), x0, self.u, self.dt)
        Y = m.output_function(xs.transpose(1, 0, 2), self.u.T[:, :, None],
                              P[:, None, :])[self.fitted]  # (outputs, N, n)
        return Y[:, :, 0].real.T, Y.imag.transpose(1, 2, 0) / h


def main():
    method, experiment, start_csv = sys.argv[1], sys.argv[2], sys.argv[3]
    case = Case(experiment)
    start = read_start(start_csv, case.model.free)
    if method == "textbook":
        report(method, case.model.free, textbook, case.simulate, case.z, start)
    else:
        report(method, case.model.free, careful, case.complex_step_sensitivities, case.z, start)


if __name__ == "__main__":
    main()
