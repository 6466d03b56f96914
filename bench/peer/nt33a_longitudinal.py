#!/usr/bin/python3
"""The bundled NT-33A longitudinal output-error fit written the way engineers write it in Python.

The fit of datasets/experiments/nt33a-longitudinal/experiment.yaml: the linear body-axis model of
datasets/models/nt33a_longitudinal_body.yaml (states u, w, q, theta; input de; outputs u, alpha, q,
theta, az; 10 free derivatives, Mwdot fixed), 1501 samples at 25 Hz, initial state zero, the
criterion of maximum-likelihood output error with an unknown diagonal noise covariance R
(Maine & Iliff 1986; Jategaonkar 2015, ch. 4): minimize sum_k v_k' R^-1 v_k with R the mean square
residual per output, re-estimated until det R stops changing. The simulation is that of flightid:
classic RK4 at the sample step, the input linear between samples.

The two peers and the integration are those of output_error_peers.py; here the model and its
forward-difference sensitivities: the nominal and all perturbed parameter vectors propagated
through one vectorized RK4 loop (one Python loop over time for the whole Jacobian). The textbook
peer simulates one parameter vector at a time.

    nt33a_longitudinal.py textbook|careful LOG.CSV START.CSV [OUTPUTS]   -> JSON on stdout
START.CSV is flightid's estimates.csv (columns name, value, start, ...): the start values are read
from it, so both programs start from the same point. OUTPUTS: the fitted outputs, a subset of
u,alpha,q,theta,az (default all five), as in the experiment's `fit: outputs:`.
"""
import sys

import numpy as np

from output_error_peers import careful, read_start, report, rk4_history, textbook

FT = 0.3048
DEG = np.pi / 180.0
G = 9.80665
V = 228.0 * FT
ALPHA0 = 2.20 * DEG
THETA0 = ALPHA0  # gamma0 = 0
U0, W0 = V * np.cos(ALPHA0), V * np.sin(ALPHA0)
FREE = ["Xu", "Xw", "Zu", "Zw", "Mu", "Mw", "Mq", "Xde", "Zde", "Mde"]
MWDOT, ZWDOT, ZQ = -0.004987, 0.0, 0.0


OUTPUTS = ["u", "alpha", "q", "theta", "az"]
COLUMNS = {"u": ("u_mps", 1.0), "alpha": ("alpha_deg", DEG), "q": ("q_dps", DEG),
           "theta": ("theta_deg", DEG), "az": ("az_mps2", 1.0)}
FITTED = list(range(5))  # indices into OUTPUTS, set by main()


def load(path):
    data = np.genfromtxt(path, delimiter=",", names=True, comments="#")
    t = data["time_s"]
    de = data["elevator_deg"] * DEG
    z = np.column_stack([data[COLUMNS[OUTPUTS[i]][0]] * COLUMNS[OUTPUTS[i]][1] for i in FITTED])
    return t, de, z


def matrices(theta):
    """A, B, C, D of the model file for parameter rows theta (P x 10): arrays (P,4,4) ... ."""
    theta = np.atleast_2d(theta)
    Xu, Xw, Zu, Zw, Mu, Mw, Mq, Xde, Zde, Mde = theta.T
    P = theta.shape[0]
    one, zero = np.ones(P), np.zeros(P)
    s = 1.0 / (1.0 - ZWDOT)
    w_row = np.stack([Zu * s, Zw * s, (U0 + ZQ) * s * one, -G * np.sin(THETA0) * s * one], axis=1)
    w_b = Zde * s
    A = np.stack([
        np.stack([Xu, Xw, -W0 * one, -G * np.cos(THETA0) * one], axis=1),
        w_row,
        np.stack([Mu, Mw, Mq, zero], axis=1) + MWDOT * w_row,
        np.stack([zero, zero, one, zero], axis=1),
    ], axis=1)
    B = np.stack([Xde, w_b, Mde + MWDOT * w_b, zero], axis=1)
    C = np.zeros((P, 5, 4))
    C[:, 0, 0] = 1.0
    C[:, 1, 0], C[:, 1, 1] = -W0 / V**2, U0 / V**2
    C[:, 2, 2] = 1.0
    C[:, 3, 3] = 1.0
    C[:, 4, :] = w_row + np.array([0.0, 0.0, -U0, G * np.sin(THETA0)])
    D = np.zeros((P, 5))
    D[:, 4] = w_b
    return A, B, C[:, FITTED, :], D[:, FITTED]


# ----------------------------------------------------------------------------------------------
# textbook: one parameter vector at a time, scipy least_squares
def simulate(theta, t, de):
    A, B, C, D = (m[0] for m in matrices(theta))
    xs = rk4_history(lambda x, u: A @ x + B * u, np.zeros(4), de, t[1] - t[0])
    return xs @ C.T + np.outer(de, D)


# ----------------------------------------------------------------------------------------------
# careful: every perturbation in one vectorized simulation, Gauss-Newton, SIDPAC-style R update
def simulate_batch(thetas, t, de):
    A, B, C, D = matrices(thetas)
    xs = rk4_history(lambda X, u: np.matmul(A, X[:, :, None])[:, :, 0] + B * u,
                     np.zeros((thetas.shape[0], 4)), de, t[1] - t[0])
    return np.einsum("pij,kpj->kpi", C, xs) + de[:, None, None] * D[None, :, :]


def fd_sensitivities(theta, t, de):
    """Outputs and forward-difference sensitivities (relative step 1e-6) in one batch."""
    h = 1e-6 * np.maximum(np.abs(theta), 1e-4)
    Y = simulate_batch(np.vstack([theta, theta + np.diag(h)]), t, de)
    return Y[:, 0, :], (Y[:, 1:, :] - Y[:, :1, :]) / h[None, :, None]


def main():
    method, log, start_csv = sys.argv[1], sys.argv[2], sys.argv[3]
    if len(sys.argv) > 4:
        FITTED[:] = [OUTPUTS.index(name) for name in sys.argv[4].split(",")]
    t, de, z = load(log)
    start = read_start(start_csv, FREE)
    if method == "textbook":
        report(method, FREE, textbook, lambda th: simulate(th, t, de), z, start)
    else:
        report(method, FREE, careful, lambda th: fd_sensitivities(th, t, de), z, start)


if __name__ == "__main__":
    main()
