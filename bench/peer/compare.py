#!/usr/bin/python3
"""Peer comparison: flightid against the same output-error fits written in Python (numpy, scipy).

    bench/peer/compare.py FLIGHTID [--repeat N] [--check-only]

Three cases:
  1. the bundled experiment datasets/experiments/nt33a-longitudinal (the NT-33A linear
     longitudinal model, 10 free derivatives, 1501 samples, 5 outputs);
  2. bench/peer/longitudinal6000: the same model, 6000 samples at 100 Hz, 4 outputs, the size of
     the identification issue's headline case;
  3. bench/peer/point_mass_hard_start: the nonlinear longitudinal point-mass model, 11 free
     coefficients, 600 samples at 10 Hz, 7 outputs, from the hard start of issue #20.
The logs of cases 2 and 3 are first simulated with `flightid simulate`. For each:
`flightid fit` N times (median of the fit time flightid reports in fit.json, and of the whole
command: process start, CSV import, fit, colored-residual correction, writing the three output
files), then the two Python peers (bench/peer/nt33a_longitudinal.py, bench/peer/point_mass.py,
both on bench/peer/output_error_peers.py; median of their fit time alone, data already loaded;
the careful peer runs 3 times, the textbook peer 3 times on cases 1 and 3 and once on case 2,
where one run takes 20 s to a minute). The CPU times beside the wall times are those of the
process (the peers: of the fit alone), the figures to quote on a loaded machine. Checks that all
three land on the same estimates to 4 significant digits and prints Markdown tables of the
times, ratios, iterations and estimates.
Exit code 1 when estimates disagree, 77 when numpy or scipy is missing.
--check-only runs case 1 once and prints only the agreement (the ctest apps/peer_agreement).
"""
import csv
import json
import math
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
NT33A = os.path.join(HERE, "nt33a_longitudinal.py")
POINT_MASS = os.path.join(HERE, "point_mass_hard_start")
CASES = [
    {"title": "bundled NT-33A longitudinal experiment (1501 samples, 5 outputs, 10 derivatives)",
     "experiment": os.path.join(ROOT, "datasets/experiments/nt33a-longitudinal/experiment.yaml"),
     "log": os.path.join(ROOT, "datasets/flights/nt33a-longitudinal-3211/log.csv"),
     "peer": lambda log: [NT33A, log, "u,alpha,q,theta,az"], "textbook_runs": 3},
    {"title": "NT-33A longitudinal, 6000 samples at 100 Hz, 4 outputs, 10 derivatives",
     "experiment": os.path.join(HERE, "longitudinal6000/experiment.yaml"),
     "log": os.path.join(HERE, "longitudinal6000/log.csv"),
     "maneuver": os.path.join(HERE, "longitudinal6000/maneuver.yaml"),
     "peer": lambda log: [NT33A, log, "u,alpha,q,theta"], "textbook_runs": 1},
    {"title": "nonlinear longitudinal point mass from the hard start of issue #20 (600 samples at "
              "10 Hz, 7 outputs, 11 coefficients)",
     "experiment": os.path.join(POINT_MASS, "experiment.yaml"),
     "log": os.path.join(POINT_MASS, "log.csv"),
     "maneuver": os.path.join(POINT_MASS, "maneuver.yaml"),
     "peer": lambda log: [os.path.join(HERE, "point_mass.py"),
                          os.path.join(POINT_MASS, "experiment.yaml")],
     "careful": "vectorized complex-step Gauss-Newton", "textbook_runs": 3},
]


def same_to_4_digits(a, b):
    """|a - b| below half a unit of the 4th significant digit of a."""
    if a == 0:
        return b == 0
    return abs(a - b) <= 0.5 * 10 ** (math.floor(math.log10(abs(a))) - 3)


def children_cpu_seconds():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run_flightid(flightid, experiment, out):
    t0, c0 = time.perf_counter(), children_cpu_seconds()
    subprocess.run([flightid, "fit", experiment, "--out=" + out], check=True,
                   stdout=subprocess.DEVNULL)
    command, cpu = time.perf_counter() - t0, children_cpu_seconds() - c0
    with open(os.path.join(out, "fit.json")) as f:
        fit = json.load(f)
    with open(os.path.join(out, "estimates.csv")) as f:
        est = {r["name"]: r for r in csv.DictReader(f)}
    return {"fit_s": fit["wall_time_s"], "command_s": command, "command_cpu_s": cpu,
            "estimates": est, "json": fit}


def run_peer(method, case, estimates_csv):
    script, *args = case["peer"](case["log"])
    # -B: the peers' shared module is not compiled into the source tree.
    p = subprocess.run([sys.executable, "-B", script, method, *args[:1], estimates_csv,
                        *args[1:]], check=True, capture_output=True, text=True)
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
    ok = True
    for number, case in enumerate(CASES[:1] if check_only else CASES, start=1):
        ok = compare(flightid, number, case, 1 if check_only else repeat, check_only) and ok
    return 0 if ok else 1


def compare(flightid, number, case, repeat, check_only):
    if "maneuver" in case:
        subprocess.run([flightid, "simulate", "--maneuver=" + case["maneuver"],
                        "--log=" + case["log"], "--seed=2026"], check=True,
                       stdout=subprocess.DEVNULL)
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "fit")
        runs = [run_flightid(flightid, case["experiment"], out) for _ in range(repeat)]
        est = runs[-1]["estimates"]
        peers = {m: [run_peer(m, case, os.path.join(out, "estimates.csv"))
                     for _ in range(1 if check_only or m == "textbook" and
                                    case["textbook_runs"] == 1 else 3)]
                 for m in ("textbook", "careful")}

    ok = True
    for m, rs in peers.items():
        for i, name in enumerate(rs[0]["names"]):
            if not same_to_4_digits(float(est[name]["value"]), rs[0]["estimates"][i]):
                print(f"{m}: {name} = {rs[0]['estimates'][i]:.6g}, flightid {est[name]['value']}:"
                      " not the same to 4 significant digits", file=sys.stderr)
                ok = False
    lines = ["| parameter | flightid | textbook | careful | σ (flightid) | unit |",
             "|---|---|---|---|---|---|"]
    for i, name in enumerate(peers["careful"][0]["names"]):
        lines.append(f"| {name} | {float(est[name]['value']):.6g} | "
                     f"{peers['textbook'][0]['estimates'][i]:.6g} | "
                     f"{peers['careful'][0]['estimates'][i]:.6g} | "
                     f"{float(est[name]['standard_error']):.3g} | {est[name]['unit']} |")
    print(f"### Case {number}: {case['title']}")
    print()
    print("Estimates: " + ("the same to 4 significant digits" if ok else "DISAGREE"))
    print()
    if not check_only:
        fit_s = statistics.median(r["fit_s"] for r in runs)
        cmd_s = statistics.median(r["command_s"] for r in runs)
        cmd_cpu = statistics.median(r["command_cpu_s"] for r in runs)
        print("| program | time (median) | CPU time (median) | flightid fit faster by | "
              "flightid command faster by | the same in CPU time |")
        print("|---|---|---|---|---|---|")
        print(f"| flightid fit (fit.json wall_time_s, {repeat} runs) | {1e3 * fit_s:.1f} ms | - "
              "| - | - | - |")
        print(f"| flightid whole command ({repeat} runs) | {1e3 * cmd_s:.1f} ms | "
              f"{1e3 * cmd_cpu:.1f} ms | - | - | - |")
        for m, label in (("textbook", "Python textbook: scipy least_squares, 2-point FD"),
                         ("careful", "Python careful: " +
                          case.get("careful", "vectorized-FD Gauss-Newton"))):
            s = statistics.median(r["seconds"] for r in peers[m])
            c = statistics.median(r["cpu_seconds"] for r in peers[m])
            print(f"| {label} ({len(peers[m])} run{'s' if len(peers[m]) > 1 else ''}) | "
                  f"{1e3 * s:.0f} ms | {1e3 * c:.0f} ms | {s / fit_s:.0f}x | {s / cmd_s:.0f}x | "
                  f"{c / cmd_cpu:.0f}x |")
        print()
        print(iterations(runs[-1]["json"], peers))
        print()
    print("\n".join(lines))
    print()
    return ok


def iterations(fit, peers):
    """How far each program went: its iterations and the det R it ended on."""
    det = math.prod(r["variance"] for r in fit["noise_covariance"])
    tb, cf = peers["textbook"][0], peers["careful"][0]
    return (f"Iterations: flightid {fit['relaxations']} noise relaxations, "
            f"{fit['solver_iterations']} solver iterations (det R {det:.7g}); textbook "
            f"{tb['relaxations']} least_squares solves between noise relaxations, "
            f"{tb['simulations']} simulations (det R {tb['det_R']:.7g}); careful "
            f"{cf['iterations']} Gauss-Newton iterations and {cf['step_halvings']} step halvings "
            f"(det R {cf['det_R']:.7g}).")


if __name__ == "__main__":
    sys.exit(main())
