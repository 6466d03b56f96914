#!/usr/bin/python3
"""Peer comparison: flightid against the same output-error fit written in Python (numpy, scipy).

    bench/peer/compare.py FLIGHTID [--repeat N] [--check-only]

Runs `flightid fit datasets/experiments/nt33a-longitudinal/experiment.yaml` N times (median of the
fit time flightid reports in fit.json, and of the whole command: process start, CSV import, fit,
colored-residual correction, writing the three output files), then the two Python peers of
bench/peer/nt33a_longitudinal.py (median of their fit time alone, data already loaded). Checks that
all three land on the same estimates to 4 significant digits and prints a Markdown table of the
times and ratios. Exit code 1 when the estimates disagree, 77 when numpy or scipy is missing.
--check-only runs every program once and prints only the agreement.
"""
import csv
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
EXPERIMENT = os.path.join(ROOT, "datasets/experiments/nt33a-longitudinal/experiment.yaml")
LOG = os.path.join(ROOT, "datasets/flights/nt33a-longitudinal-3211/log.csv")
PEER = os.path.join(HERE, "nt33a_longitudinal.py")


def same_to_4_digits(a, b):
    """|a - b| below half a unit of the 4th significant digit of a."""
    if a == 0:
        return b == 0
    return abs(a - b) <= 0.5 * 10 ** (math.floor(math.log10(abs(a))) - 3)


def run_flightid(flightid, out):
    t0 = time.perf_counter()
    subprocess.run([flightid, "fit", EXPERIMENT, "--out=" + out], check=True,
                   stdout=subprocess.DEVNULL)
    command = time.perf_counter() - t0
    with open(os.path.join(out, "fit.json")) as f:
        fit = json.load(f)
    with open(os.path.join(out, "estimates.csv")) as f:
        est = {r["name"]: r for r in csv.DictReader(f)}
    return fit["wall_time_s"], command, est


def run_peer(method, estimates_csv):
    p = subprocess.run([sys.executable, PEER, method, LOG, estimates_csv], check=True,
                       capture_output=True, text=True)
    return json.loads(p.stdout)


def main():
    try:
        import numpy  # noqa: F401
        import scipy  # noqa: F401
    except ImportError as e:
        print(f"peer comparison skipped: {e} (install Debian's python3-numpy and python3-scipy)")
        return 77
    flightid = sys.argv[1]
    repeat = int(sys.argv[sys.argv.index("--repeat") + 1]) if "--repeat" in sys.argv else 7
    check_only = "--check-only" in sys.argv
    if check_only:
        repeat = 1
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "fit")
        runs = [run_flightid(flightid, out) for _ in range(repeat)]
        est = runs[-1][2]
        peers = {m: [run_peer(m, os.path.join(out, "estimates.csv"))
                     for _ in range(1 if check_only else 3)] for m in ("textbook", "careful")}

    ok = True
    lines = ["| parameter | flightid | textbook | careful | σ (flightid) | unit |",
             "|---|---|---|---|---|---|"]
    for m, rs in peers.items():
        for i, name in enumerate(rs[0]["names"]):
            if not same_to_4_digits(float(est[name]["value"]), rs[0]["estimates"][i]):
                print(f"{m}: {name} = {rs[0]['estimates'][i]:.6g}, flightid {est[name]['value']}:"
                      " not the same to 4 significant digits", file=sys.stderr)
                ok = False
    names = peers["careful"][0]["names"]
    for i, name in enumerate(names):
        lines.append(f"| {name} | {float(est[name]['value']):.6g} | "
                     f"{peers['textbook'][0]['estimates'][i]:.6g} | "
                     f"{peers['careful'][0]['estimates'][i]:.6g} | "
                     f"{float(est[name]['standard_error']):.3g} | {est[name]['unit']} |")
    print("Estimates: " + ("the same to 4 significant digits" if ok else "DISAGREE"))
    if check_only:
        print("\n".join(lines))
        return 0 if ok else 1

    fit_s = statistics.median(r[0] for r in runs)
    cmd_s = statistics.median(r[1] for r in runs)
    print()
    print("| program | time (median) | flightid fit faster by | flightid command faster by |")
    print("|---|---|---|---|")
    print(f"| flightid fit (fit.json wall_time_s, {repeat} runs) | {1e3 * fit_s:.1f} ms | - | - |")
    print(f"| flightid whole command ({repeat} runs) | {1e3 * cmd_s:.1f} ms | - | - |")
    for m, label in (("textbook", "Python textbook: scipy least_squares, 2-point FD"),
                     ("careful", "Python careful: vectorized-FD Gauss-Newton")):
        s = statistics.median(r["seconds"] for r in peers[m])
        print(f"| {label} (3 runs) | {1e3 * s:.0f} ms | {s / fit_s:.0f}x | {s / cmd_s:.0f}x |")
    print()
    print("\n".join(lines))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
