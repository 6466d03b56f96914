"""flightid.fit against `flightid fit`: the same estimates, standard errors and R to the last
digit the command prints, and the result's arrays as views of the C++ FitSummary."""
import re
import shutil

import numpy as np
import pytest

import flightid
from conftest import SOURCE

NT33A = "datasets/experiments/nt33a-longitudinal/experiment.yaml"
NT33A_PATH = str(SOURCE / NT33A)


def significant_digits(token):
    """Significant digits of a printed number ('-0.0394107' -> 6, '2.86e-05' -> 3)."""
    mantissa = token.lstrip("+-").split("e")[0].replace(".", "").lstrip("0")
    return max(1, len(mantissa))


def same_digits(value, token):
    """`value` printed with as many significant digits as `token` is `token`."""
    return "%.*g" % (significant_digits(token), value) == token


@pytest.fixture(scope="module")
def nt33a_fit():
    return flightid.fit(flightid.load_experiment(NT33A_PATH))


def test_nt33a_estimates_equal_the_command_lines_to_the_last_printed_digit(nt33a_fit, cli):
    text = cli("fit", NT33A).stdout
    rows = re.findall(r"^  (\w+) +(-?[0-9.e+-]+) +([0-9.e+-]+) +([0-9.e+-]+) +[0-9.]+ ", text,
                      re.M)
    assert len(rows) == 10, text  # the 10 free derivatives of the experiment
    for name, value, sigma, corrected in rows:
        assert same_digits(nt33a_fit.estimates[name], value), (name, value)
        assert same_digits(nt33a_fit.sigma[name], sigma), (name, sigma)
        assert same_digits(nt33a_fit.corrected_sigma[name], corrected), (name, corrected)
    r_line = re.search(r"noise covariance R \(diagonal\): (.*)", text).group(1)
    printed = dict(re.findall(r"(\w+) ([0-9.e+-]+) \(", r_line))
    assert list(printed) == nt33a_fit.output_names
    for j, name in enumerate(nt33a_fit.output_names):
        assert same_digits(nt33a_fit.R[j], printed[name]), (name, printed[name])
    assert nt33a_fit.converged and nt33a_fit.termination == "converged"
    # The whole printed report but its first line, which holds the wall time.
    assert nt33a_fit.full_report().split("\n", 1)[1] in text


def test_arrays_are_read_only_views_of_the_result(nt33a_fit):
    covariance = nt33a_fit.covariance
    assert covariance.shape == (10, 10)
    assert not covariance.flags.writeable
    # Two reads share one buffer: the C++ matrix, not a copy per access.
    assert np.shares_memory(covariance, nt33a_fit.covariance)
    assert np.shares_memory(nt33a_fit.R, nt33a_fit.R)
    history = nt33a_fit.time_histories[0]
    assert np.shares_memory(history["measured"], nt33a_fit.time_histories[0]["measured"])
    assert history["model"].shape == (1501, 5) and history["time"].shape == (1501,)
    # The view keeps the result alive after the last Python reference to it is gone.
    view = flightid.fit(flightid.load_experiment(NT33A_PATH)).covariance
    assert np.all(np.isfinite(view)) and view.base is not None
    # sigma = sqrt(diag(C)) for the free estimates: one correctly rounded square root.
    for k, name in enumerate(nt33a_fit.free_names):
        assert nt33a_fit.sigma[name] == np.sqrt(covariance[k, k])


def test_metrics_and_parameters(nt33a_fit):
    metrics = {m["output"]: m for m in nt33a_fit.metrics}
    assert set(metrics) == {"u", "alpha", "q", "theta", "az"}
    # R is the mean square residual of each output: (1/N) sum v^2 = rms^2 (Jategaonkar 2015,
    # eq. 4.30) with the same residuals, so equal to rounding of the two sums (1e-12 relative).
    for j, name in enumerate(nt33a_fit.output_names):
        assert metrics[name]["rms"] ** 2 == pytest.approx(nt33a_fit.R[j], rel=1e-12)
    fixed = [p for p in nt33a_fit.parameters if not p["free"]]
    assert {p["name"] for p in fixed} == {"Mwdot", "Zwdot", "Zq"}
    assert all(p["sigma"] == 0 for p in fixed)


def test_fit_options_from_a_dict(nt33a_fit):
    e = flightid.load_experiment(NT33A_PATH)
    held = flightid.fit(e, {"interpolation": "zoh"})
    assert held.converged and held.estimates != nt33a_fit.estimates
    # Equation error needs every state measured; the experiment has no channel for w.
    with pytest.raises(flightid.InputError, match="state 'w' of segment 3211 has no channel") as e_:
        flightid.fit(e, flightid.FitOptions(method="equation_error"))
    assert e_.value.file == NT33A_PATH
    with pytest.raises(flightid.InputError, match="did you mean 'method'"):
        flightid.fit(e, {"methd": "equation_error"})
    with pytest.raises(flightid.InputError, match="is not one of"):
        flightid.FitOptions(method="least_squares")


def test_a_loaded_folder_is_written_again_but_never_over_an_input(tmp_path):
    # Issue 21: what a session loaded is not an input of a later save (each call that writes
    # starts its own list of inputs), but the files a fit was made from are. The small
    # short-period experiment of tests/data/bad, copied: a refusal that failed would replace it.
    for name in ("good.csv", "good_model.yaml"):
        shutil.copy(SOURCE / "tests/data/bad/support" / name, tmp_path / name)
    (tmp_path / "exp.yaml").write_text(
        "model: good_model.yaml\ntime: time\ndata: [good.csv]\n"
        "channels: {alpha: alpha, q: q, de: de}\nfit: {outputs: [alpha, q]}\n")
    fit = flightid.fit(flightid.load_experiment(str(tmp_path / "exp.yaml")))
    folder = str(tmp_path / "fit")
    fit.save(folder)
    flightid.load_fit(folder)
    fit.save(folder)
    data = tmp_path / "good.csv"
    before = data.read_bytes()
    with pytest.raises(flightid.InputError, match="is the input"):
        flightid.simulate(str(SOURCE / "tests/data/stepwise/maneuver.yaml"), fit=fit,
                          log=str(data))
    assert data.read_bytes() == before


def test_save_and_load_fit_round_trip(nt33a_fit, tmp_path, cli):
    nt33a_fit.save(str(tmp_path / "fit"))
    loaded = flightid.load_fit(str(tmp_path / "fit"))
    assert loaded.estimates == nt33a_fit.estimates
    np.testing.assert_array_equal(loaded.covariance, nt33a_fit.covariance)
    # The command line reads the folder Python wrote, and prints the modes Python computes.
    text = cli("modes", f"--parameters={tmp_path / 'fit'}").stdout
    table = text.split("modes of the identified model")[1]
    for mode in loaded.modes():
        row = re.search(mode["kind"] + r" +\S+ ± \S+ +(\S+) ± (\S+) +(\S+) ± (\S+)", table)
        assert row, (mode["kind"], table)
        wn, wn_sigma, zeta, zeta_sigma = row.groups()
        assert same_digits(mode["natural_frequency"], wn)
        assert same_digits(mode["natural_frequency_sigma"], wn_sigma)
        assert same_digits(mode["damping_ratio"], zeta)
        assert same_digits(mode["damping_ratio_sigma"], zeta_sigma)
