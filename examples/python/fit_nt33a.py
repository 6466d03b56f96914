"""Fit the bundled NT-33A longitudinal 3-2-1-1 by output error, print each estimate with its
standard error and the identified modes, and (with a folder argument) write the fit's files and
its HTML report there.

    PYTHONPATH=build/python python3 examples/python/fit_nt33a.py [out-folder]
"""
import pathlib
import sys

import flightid

datasets = pathlib.Path(__file__).resolve().parents[2] / "datasets"
experiment = flightid.load_experiment(str(datasets / "experiments/nt33a-longitudinal/experiment.yaml"))
fit = flightid.fit(experiment)
print(fit.brief_report())
for p in fit.parameters:
    if p["free"]:
        print(f"  {p['name']:6s} {p['value']:+.6g} ± {p['sigma']:.3g} {p['unit']}")
for mode in fit.modes():
    print(f"  {mode['kind']}: wn {mode['natural_frequency']:.4g} ± "
          f"{mode['natural_frequency_sigma']:.2g} rad/s, zeta {mode['damping_ratio']:.4g} ± "
          f"{mode['damping_ratio_sigma']:.2g}")
if len(sys.argv) > 1:
    fit.save(sys.argv[1], report=True)
    print(f"wrote {sys.argv[1]}/report.html")
