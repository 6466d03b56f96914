"""Every example of examples/python runs and prints what it promises."""
import os
import subprocess
import sys

import pytest

from conftest import SOURCE

EXAMPLES = SOURCE / "examples" / "python"


def run(name, *args):
    result = subprocess.run([sys.executable, str(EXAMPLES / name), *map(str, args)],
                            capture_output=True, text=True, env=os.environ, timeout=300)
    assert result.returncode == 0, result.stderr
    return result.stdout


def test_every_example_is_tested():
    assert sorted(p.name for p in EXAMPLES.glob("*.py")) == [
        "arrays_experiment.py", "dask_batch.py", "fit_nt33a.py"]


def test_fit_nt33a(tmp_path):
    out = run("fit_nt33a.py", tmp_path / "fit")
    assert "output error: converged" in out
    assert "Mq     -0.684788 ± 0.00463 1/s" in out  # the CLI's digits (test_fit.py)
    assert "short period: wn 1.595 ± 0.0013 rad/s" in out
    assert (tmp_path / "fit" / "report.html").exists()


def test_arrays_experiment():
    out = run("arrays_experiment.py")
    assert "converged" in out
    # Each estimate within 3 of its standard errors of the truth flown (the Cramer-Rao bound
    # holds for this simulated flight: white Gaussian noise, the model that made the data).
    for line in out.splitlines()[1:]:
        assert abs(float(line.split("(")[1].split()[0])) < 3, line


def test_dask_batch(tmp_path):
    pytest.importorskip("dask.distributed",
                        reason="needs Debian's python3-dask and python3-distributed")
    out = run("dask_batch.py", tmp_path)
    assert "3 rows, 0 failed" in out and (tmp_path / "manifest.summary.csv").exists()
