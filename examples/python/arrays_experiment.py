"""An experiment without any file but the model: a short-period flight simulated from numpy
arrays, noise added with numpy, and the derivatives identified from the arrays.

    PYTHONPATH=build/python python3 examples/python/arrays_experiment.py
"""
import pathlib

import numpy as np

import flightid

model_file = (pathlib.Path(__file__).resolve().parents[2] / "datasets/models/short_period_bias.yaml")
model = flightid.load_model(str(model_file))

# A 3-2-1-1 on the elevator, 1 s time unit, 2 deg, at 50 Hz for 12 s.
dt = 0.02
t = np.arange(0, 12, dt)
de = np.zeros_like(t)
for start, length, sign in [(1, 3, 1), (4, 2, -1), (6, 1, 1), (7, 1, -1)]:
    de[(t >= start) & (t < start + length)] = sign * np.radians(2.0)
truth = {"Z0": 0.0, "M0": 0.0, "Mq": -1.5, "Ma": -3.0}
y = model.simulate(de[:, None], dt, parameters=truth)

rng = np.random.default_rng(1)
alpha = y[:, 0] + rng.normal(0, np.radians(0.05), t.size)
q = y[:, 1] + rng.normal(0, np.radians(0.1), t.size)
experiment = flightid.experiment(str(model_file),
                                 {"name": "3211", "time": t,
                                  "data": {"de": de, "alpha": alpha, "q": q}},
                                 fit=flightid.FitOptions(outputs=["alpha", "q"]))
fit = flightid.fit(experiment)
print(fit.brief_report())
for name, value in truth.items():
    estimate, sigma = fit.estimates[name], fit.sigma[name]
    print(f"  {name:4s} truth {value:+.4f}  estimate {estimate:+.4f} ± {sigma:.2g} "
          f"({(estimate - value) / sigma:+.1f} sigma)")
