"""flightid.init: an experiment file for a log with unusual column names, loaded and fitted."""
import numpy as np
import pytest

import flightid
from conftest import SOURCE


def test_init_a_log_with_units_in_brackets(tmp_path):
    source = (SOURCE / "datasets/flights/nt33a-longitudinal-3211/log.csv").read_text()
    header = "Time (s),Elevator [deg],u [m/s],AoA [deg],Pitch Rate [deg/s],Theta (deg),az [m/s^2]"
    log = tmp_path / "my flight.csv"
    log.write_text(header + "\n" + source.split("\n", 1)[1])
    out = tmp_path / "my flight.experiment.yaml"
    result = flightid.init(log, SOURCE / "datasets/models/nt33a_longitudinal_body.yaml", out=out)
    guesses = {g["model_name"]: g["column"] for g in result["channels"]}
    assert guesses == {"u": "u [m/s]", "q": "Pitch Rate [deg/s]", "theta": "Theta (deg)",
                       "de": "Elevator [deg]", "alpha": "AoA [deg]", "az": "az [m/s^2]"}
    assert result["complete"] and "state w has no column" in result["next"][0]
    fit = flightid.fit(flightid.load_experiment(str(out)))
    assert fit.converged
    # The same samples as the bundled experiment, its initial state estimated instead of given
    # (w is not measured): Mq within one standard error (tests/pipeline/init_pipeline_test.cc).
    assert fit.estimates["Mq"] == pytest.approx(-0.684788, abs=fit.sigma["Mq"])
    with pytest.raises(flightid.InputError, match="exists"):
        flightid.init(log, SOURCE / "datasets/models/nt33a_longitudinal_body.yaml", out=out)
