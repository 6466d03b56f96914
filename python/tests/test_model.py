"""Models, trim, linearization, modes, simulation and design: the library's functions from
Python give what the command line prints for the same inputs."""
import filecmp

import numpy as np
import pytest

import flightid
from conftest import SOURCE

POINT_MASS = str(SOURCE / "datasets/models/longitudinal_point_mass.yaml")
SIX_DOF = str(SOURCE / "datasets/models/six_dof.yaml")


def test_trim_of_the_point_mass_model_at_its_design_point():
    # As tests/apps cli_trim: V = 104.67 m/s, theta = 0.05 rad; the model file's design point
    # has FE = 8000 N (datasets/models/longitudinal_point_mass.yaml), printed as 7999.99...
    model = flightid.load_model(POINT_MASS)
    trim = flightid.trim(model, given={"V": 104.67, "theta": 0.05, "FE": 1000},
                         free=["alpha", "de", "FE"], zero=["V_dot", "alpha_dot", "q_dot"])
    assert trim["trimmed"], trim["message"]
    # The trim's residual norm is within TrimOptions::residual_tolerance (1e-6, SI).
    assert trim["residual_norm"] <= 1e-6
    assert trim["inputs"]["FE"] == pytest.approx(8000, abs=0.02)
    assert "FE" in trim["text"]


def test_linearize_and_modes_of_the_six_dof_model_at_its_trim(cli, tmp_path):
    model = flightid.load_model(SIX_DOF)
    trim = flightid.trim(model, given={"u": 100, "theta": 0.05, "FE": 1000},
                         free=["u", "w", "de", "FE"], zero=["u_dot", "w_dot", "q_dot"],
                         hold={"V": 104.67})
    assert trim["trimmed"]
    at = {**trim["states"], **trim["inputs"]}
    linear = flightid.linearize(model, at=at)
    assert linear.A.shape == (len(model.states), len(model.states))
    assert not linear.A.flags.writeable and np.shares_memory(linear.A, linear.A)
    blocks = flightid.aircraft_blocks(linear, at=at)
    # Wings level: the blocks are the whole linear model (tests/apps cli_trim_linearize).
    assert blocks["coupling"] == 0
    modes = {m["kind"]: m for block in ("longitudinal", "lateral")
             for m in flightid.modes(blocks[block])}
    # The command line's figures for the same trim (tests/apps cli_trim_linearize): the Dutch
    # roll at -0.1525 +- 1.711j, printed to 4 digits.
    dutch = modes["Dutch roll"]["eigenvalue"]
    assert round(dutch.real, 4) == -0.1525 and round(abs(dutch.imag), 3) == 1.711
    assert "short period" in modes


def test_modes_of_a_derivative_table_match_the_command_line(cli):
    table = SOURCE / "datasets/aircraft/nt33a/derivatives.csv"
    modes = {m["kind"]: m for m in flightid.modes(table)}
    text = cli("modes", f"--model={table}").stdout
    assert "%.4g" % modes["short period"]["natural_frequency"] in text


def test_model_simulate_is_the_fits_model_output():
    e = flightid.load_experiment(str(SOURCE / "datasets/experiments/nt33a-longitudinal/"
                                               "experiment.yaml"))
    result = flightid.fit(e)
    history = result.time_histories[0]
    y = result.model.simulate(history["inputs"], history["dt"], parameters=result)
    names = [name for name, _ in result.model.outputs]
    columns = [names.index(n) for n in result.output_names]
    # The fit's model outputs are this simulation (same RK4, same parameters, zero initial
    # state): equal to rounding, 1e-12 of the largest output.
    np.testing.assert_allclose(y[:, columns], history["model"], rtol=0,
                               atol=1e-12 * np.abs(history["model"]).max())
    with pytest.raises(flightid.InputError, match="did you mean 'Mq'"):
        result.model.simulate(history["inputs"], history["dt"], parameters={"Mqq": 1.0})


def test_simulate_a_maneuver_gives_the_bundled_log_byte_for_byte(tmp_path):
    maneuver = SOURCE / "datasets/flights/nt33a-longitudinal-3211/maneuver.yaml"
    flight = flightid.simulate(str(maneuver), seed=2026, log=str(tmp_path / "log.csv"))
    assert filecmp.cmp(tmp_path / "log.csv",
                       SOURCE / "datasets/flights/nt33a-longitudinal-3211/log.csv", shallow=False)
    assert flight["samples"] == 1501
    assert not flight["columns"]["alpha_deg"].flags.writeable


def test_design_three_orthogonal_multisines():
    # As tests/apps cli_design: peak 2 deg, relative peak factors below Schroeder's.
    d = flightid.design(inputs=["de", "da", "dr"], band=(0.1, 2), period=20, limit=2, unit="deg")
    assert list(d["signals"]) == ["de", "da", "dr"]
    for p in d["properties"]:
        assert p["peak"] == pytest.approx(2.0, abs=0.01)
        assert p["relative_peak_factor"] < p["schroeder_peak_factor"]
    assert d["csv"].startswith("time_s,de_deg,da_deg,dr_deg\n")
