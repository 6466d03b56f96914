"""What the Python peers of bench/peer share: flightid's integration scheme and the two fits.

The criterion is maximum-likelihood output error with an unknown diagonal measurement-noise
covariance R (Maine & Iliff 1986; Jategaonkar 2015, ch. 4): minimize sum_k v_k' R^-1 v_k over the
parameters with R the mean square residual per output, until det R stops changing. The simulation
is that of flightid (lib/flightid/simulate/model_simulation.h): classic RK4 at the sample step,
the input linear between samples (the mean at the half step), the outputs at sample k from the
state and input at sample k.

  textbook  scipy.optimize.least_squares (trust-region reflective, its default '2-point'
            finite-difference Jacobian: one simulation per parameter perturbation) for R fixed,
            and R re-estimated between the solves until det R changes by less than 1e-6
            (the relaxation of Jategaonkar 2015, sec. 4.10);
  careful   Gauss-Newton in numpy on a model's sensitivities (how they are computed is the
            model module's: finite differences or complex steps of one vectorized simulation),
            R re-estimated at every iteration as Jategaonkar's ml_oem2 and SIDPAC's oe.m do
            (Morelli & Klein 2016, ch. 6), the step halved while det R grows.

A model module (nt33a_longitudinal.py, point_mass.py) gives the data, the start values, a
simulation `simulate(theta) -> (N, outputs)` and `sensitivities(theta) -> (Y, S)` with Y (N,
outputs) and S (N, parameters, outputs), and calls `report`.
"""
import csv
import json
import sys
import time

import numpy as np
from scipy.optimize import least_squares


def rk4_history(f, x0, u, dt):
    """States at every sample: classic RK4 at the sample step, the input linear between samples.
    u holds one row per sample (a scalar or a vector of inputs); x0 is one state (of any shape
    f accepts: a vector, or states x parameter vectors for a batch)."""
    xs = np.empty((len(u),) + x0.shape, dtype=x0.dtype)
    x = x0
    for k in range(len(u)):
        xs[k] = x
        if k + 1 == len(u):
            break
        u0, u1 = u[k], u[k + 1]
        um = 0.5 * (u0 + u1)
        k1 = f(x, u0)
        k2 = f(x + 0.5 * dt * k1, um)
        k3 = f(x + 0.5 * dt * k2, um)
        k4 = f(x + dt * k3, u1)
        x = x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    return xs


def textbook(simulate, z, start):
    """least_squares for R fixed, R relaxed between the solves; the standard errors from the
    last solve's Jacobian of the weighted residuals."""
    simulations = 0

    def counted(th):
        nonlocal simulations
        simulations += 1
        return simulate(th)

    theta = start.copy()
    R = np.mean((z - counted(theta)) ** 2, axis=0)
    for relaxations in range(1, 31):
        w = 1.0 / np.sqrt(R)
        fun = lambda th: ((z - counted(th)) * w).ravel()
        sol = least_squares(fun, theta)
        theta = sol.x
        R_new = np.mean((z - counted(theta)) ** 2, axis=0)
        change = abs(np.prod(R_new) - np.prod(R)) / np.prod(R)
        R = R_new
        if change < 1e-6:
            break
    J = sol.jac  # of the weighted residuals at the solution
    sigma = np.sqrt(np.diag(np.linalg.inv(J.T @ J)))
    return theta, sigma, {"simulations": simulations, "relaxations": relaxations,
                          "det_R": float(np.prod(R))}


def careful(sensitivities, z, start):
    """Gauss-Newton with R = the mean square residual of the current parameters at every
    iteration; a step that raises det R (or makes the simulation diverge) is halved. Stops when
    det R changes by less than 1e-9 and the step by less than 1e-7 of each parameter. Returns
    the iterations (sensitivity evaluations that gave a step) and the halvings apart."""
    theta = start.copy()
    n = len(theta)
    det_old, step = np.inf, None
    halvings = 0
    for iteration in range(100):
        Y, S = sensitivities(theta)
        v = z - Y
        R = np.mean(v**2, axis=0)
        det = np.prod(R)  # the ML criterion once R is estimated: log det R
        if step is None and not np.isfinite(det):
            sys.exit("careful: the simulation from the start values is not finite")
        if not np.isfinite(det) or det > det_old * (1 + 1e-12):  # too far: halve the step
            step *= 0.5
            theta = theta - step
            halvings += 1
            continue
        J = (S / np.sqrt(R)[None, None, :]).transpose(0, 2, 1).reshape(-1, n)
        r = (v / np.sqrt(R)).reshape(-1)
        M = J.T @ J
        step = np.linalg.solve(M, J.T @ r)
        small = np.max(np.abs(step) / np.maximum(np.abs(theta), 1e-12)) < 1e-7
        if abs(det - det_old) / det < 1e-9 and small:
            break
        det_old = det
        theta = theta + step
    sigma = np.sqrt(np.diag(np.linalg.inv(M)))
    return theta, sigma, {"iterations": iteration + 1 - halvings, "step_halvings": halvings,
                          "det_R": float(det)}


def report(method, names, fit, *args):
    """Runs fit(*args) (textbook or careful), timing the fit alone, and writes the JSON the
    comparison (compare.py) reads on stdout."""
    t0, c0 = time.perf_counter(), time.process_time()
    with np.errstate(all="ignore"):  # diverging trial steps: their non-finite det R rejects them
        theta, sigma, info = fit(*args)
    seconds, cpu_seconds = time.perf_counter() - t0, time.process_time() - c0
    json.dump({"method": method, "seconds": seconds, "cpu_seconds": cpu_seconds, "names": names,
               "estimates": theta.tolist(), "standard_errors": sigma.tolist(), **info},
              sys.stdout)


def read_start(start_csv, names):
    """The start values of the named parameters from flightid's estimates.csv (columns name,
    value, start, ...), so that every program starts from the same point."""
    with open(start_csv) as f:
        rows = {r["name"]: r for r in csv.DictReader(f)}
    return np.array([float(rows[p]["start"]) for p in names])
