"""Experiments from files and from numpy arrays, and the errors of bad input."""
import numpy as np
import pytest

import flightid
from conftest import SOURCE

NT33A = str(SOURCE / "datasets/experiments/nt33a-longitudinal/experiment.yaml")
MODEL = str(SOURCE / "datasets/models/nt33a_longitudinal_body.yaml")


def test_segments_are_views_in_si():
    e = flightid.load_experiment(NT33A)
    assert e.output_names == ["u", "alpha", "q", "theta", "az"]
    segment = e.segments[0]
    assert segment["name"] == "3211" and segment["dt"] == pytest.approx(0.04, rel=1e-12)
    assert not segment["measured"].flags.writeable
    assert np.shares_memory(segment["measured"], e.segments[0]["measured"])
    # alpha is logged in deg (alpha_deg); the experiment holds rad: the first logged sample,
    # 0.00347632999 deg (datasets/flights/nt33a-longitudinal-3211/log.csv), times pi/180.
    assert segment["measured"][0, 1] == pytest.approx(0.00347632999 * np.pi / 180, rel=1e-15)
    assert "ok" not in e.describe() and "3211" in e.describe()


def test_an_experiment_of_arrays_fits_to_the_same_bits_as_its_file():
    """The same samples handed over as numpy arrays, without a CSV, give the same fit."""
    from_file = flightid.load_experiment(NT33A)
    s = from_file.segments[0]
    data = {"de": s["inputs"][:, 0]}
    for j, name in enumerate(from_file.output_names):
        data[name] = s["measured"][:, j]
    arrays = flightid.experiment(
        MODEL, {"name": "3211", "time": s["time"], "data": data,
                "initial_state": {"u": 0, "w": 0, "q": 0, "theta": 0}},
        fit=from_file.fit_options)
    a, b = flightid.fit(arrays), flightid.fit(from_file)
    assert a.estimates == b.estimates  # bit for bit: the same data and the same code
    np.testing.assert_array_equal(a.covariance, b.covariance)
    np.testing.assert_array_equal(a.R, b.R)


def test_array_experiment_errors_name_what_is_wrong():
    t = np.arange(100) * 0.04
    with pytest.raises(flightid.InputError, match="'q' has 99 samples, 'time' 100"):
        flightid.experiment(MODEL, {"time": t, "data": {"q": t[:-1]}})
    with pytest.raises(flightid.InputError, match="unknown key 'windw' \\(did you mean 'window'"):
        flightid.experiment(MODEL, {"time": t, "data": {}, "windw": (0, 1)})
    with pytest.raises(flightid.InputError, match="'de'"):
        flightid.experiment(MODEL, {"time": t, "data": {"u": t}})


def test_input_errors_carry_file_line_and_column(cli):
    bad = SOURCE / "tests/data/bad/model_unknown_symbol.yaml"
    with pytest.raises(flightid.InputError) as error:
        flightid.load_model(str(bad))
    assert isinstance(error.value, ValueError)
    assert error.value.file == str(bad) and error.value.line > 0 and error.value.column > 0
    assert "unknown symbol 'Mqq' (did you mean 'Mq'?)" in str(error.value)
    # The message the command line prints for the same file.
    result = cli("check", bad, check=False)
    assert result.returncode == 2
    assert str(error.value) in result.stderr
    assert f"{bad}:{error.value.line}:{error.value.column}:" in str(error.value)


def test_check_describes_every_kind_of_file():
    # What it found, then the verdict and the next step.
    assert flightid.check(NT33A).endswith("ok: model, data and channel map are consistent\n"
                                          f"next: flightid fit {NT33A} --out=DIR\n")
    assert "ok: the model file compiles" in flightid.check(MODEL)
    assert "ok: every value has a known unit" in flightid.check(
        str(SOURCE / "datasets/aircraft/nt33a/derivatives.csv"))
