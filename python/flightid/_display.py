"""Jupyter display: a Fit renders as its identification report (the tables and SVG plots of
lib/flightid/report/html_report.h), an Experiment as what `flightid check` prints.

The report is a whole HTML document with its own style sheet; it is shown in an iframe (srcdoc)
so that its CSS does not restyle the notebook around it. It has no scripts and loads nothing."""
import html


def _fit_html(fit):
    report = fit.report_html()
    return ('<iframe style="width:100%;height:640px;border:1px solid #ccc" srcdoc="'
            + html.escape(report, quote=True) + '"></iframe>')


def _experiment_html(experiment):
    return "<pre>" + html.escape(experiment.describe()) + "</pre>"


def install(fit_class, experiment_class):
    fit_class._repr_html_ = _fit_html
    experiment_class._repr_html_ = _experiment_html
