"""flightid: aircraft system identification from Python.

The API mirrors the C++ library (lib/flightid/), not the command line's text:

    import flightid
    e = flightid.load_experiment("datasets/experiments/nt33a-longitudinal/experiment.yaml")
    fit = flightid.fit(e)                  # FitExperiment: output error by default
    fit.estimates["Mq"], fit.sigma["Mq"]   # SI values and Cramer-Rao bounds
    fit.covariance, fit.R                  # read-only numpy views of the result
    fit.time_histories[0]["model"]         # samples x fitted outputs
    fit.modes()                            # wn, zeta, 1/tau with their sigmas
    fit                                    # in Jupyter: the HTML report

An experiment can also be assembled from numpy arrays and a model file, without a CSV:

    e = flightid.experiment("model.yaml", {"time": t, "data": {"alpha": a, "q": q, "de": de}},
                            fit=flightid.FitOptions(outputs=["alpha", "q"]))

Models: load_model, Model.simulate, trim, linearize, modes. Flight tests: simulate (a maneuver
file flown and recorded), design (input signals), check (what `flightid check` says), init (an
experiment file for your own log). Many fits: batch(manifest, client=...) on a Dask cluster.

Errors: InputError (a ValueError with .file, .line, .column) for bad user data, NumericalError
for a computation the data make impossible. All values are SI.
"""
from . import _flightid
from ._flightid import (  # noqa: F401
    Experiment,
    Fit,
    FitOptions,
    InputError,
    Model,
    NumericalError,
    StateSpace,
    __version__,
    aircraft_blocks,
    check,
    design,
    experiment,
    fit,
    linearize,
    load_experiment,
    load_fit,
    load_model,
    predict,
    read_manifest,
    simulate,
    trim,
    validate,
)
from ._batch import BatchSummary, batch  # noqa: F401
from . import _display

InputError.__module__ = "flightid"
NumericalError.__module__ = "flightid"


def modes(model):
    """The modes of a linear model: a StateSpace, a Fit (the identified model at its operating
    point, with 1-sigma intervals), or the path of a derivative table or state-space file.
    Each mode is a dict: kind, eigenvalue, natural_frequency (rad/s), damping_ratio,
    inverse_time_constant (1/s), period, time_constant, and for a fit their *_sigma."""
    if isinstance(model, Fit):
        return model.modes()
    if isinstance(model, StateSpace):
        return _flightid._modes_of_state_space(model)
    return _flightid._modes_of_table(str(model))


def init(log, model, out="", time=""):
    """An experiment file for your own log(s) (`flightid init`,
    lib/flightid/pipeline/init_pipeline.h): the channel map guessed from the column names and
    units, the segments from gaps in the time column, a YAML comment on every guess. Returns a
    dict: 'text' (the experiment's YAML), 'channels' (each guess and why), 'next' (what to edit,
    with the line), 'complete' (every input has a column); with `out` the file is also written
    there (flightid.load_experiment(out) then reads it)."""
    import os
    logs = [str(log)] if isinstance(log, (str, os.PathLike)) else [str(p) for p in log]
    if out and os.path.exists(out):
        raise InputError(f"{out}: exists; flightid.init does not replace it")
    return _flightid._init(logs, str(model), str(out), str(time))


_display.install(Fit, Experiment)

__all__ = [
    "BatchSummary", "Experiment", "Fit", "FitOptions", "InputError", "Model", "NumericalError",
    "StateSpace", "aircraft_blocks", "batch", "check", "design", "experiment", "fit", "init", "linearize",
    "load_experiment", "load_fit", "load_model", "modes", "predict", "read_manifest", "simulate",
    "trim", "validate",
]
