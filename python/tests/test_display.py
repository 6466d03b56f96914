"""Jupyter display: a fit renders as its report (tables and plots), in an iframe."""
import html
import re

import flightid
from conftest import SOURCE


def test_a_fit_renders_as_its_report_with_modes():
    e = flightid.load_experiment(str(SOURCE / "datasets/experiments/nt33a-lateral/experiment.yaml"))
    result = flightid.fit(e)
    shown = result._repr_html_()
    assert shown.startswith("<iframe") and shown.endswith("</iframe>")
    report = html.unescape(re.search(r'srcdoc="(.*)"', shown, re.S).group(1))
    assert report == result.report_html()
    assert "<h1>Identification report" in report
    assert "Modes of the identified model" in report and "Dutch roll" in report
    # One plot of the inputs per segment, then measured/model, residual and autocorrelation
    # for each of the fitted outputs of each segment.
    plots = len(e.segments) * (1 + 3 * len(e.output_names))
    assert report.count("<svg ") == plots
    assert "<script" not in report


def test_an_experiment_renders_as_its_check():
    e = flightid.load_experiment(str(SOURCE / "datasets/experiments/nt33a-lateral/experiment.yaml"))
    assert e.describe().splitlines()[0] in html.unescape(e._repr_html_())
