// Minimal SVG line plots for self-contained HTML reports: axes with "nice" tick
// values (1, 2, 5 x 10^k), axis labels with units, a legend, optional
// horizontal bands (e.g. the
// +-2/sqrt(N) whiteness bounds of an autocorrelation).
#pragma once

#include <string>
#include <vector>

namespace flightid {

struct PlotSeries {
  std::string name;
  std::string color;  // CSS color
  std::vector<double> x, y;
  bool stems = false;  // vertical bars from 0 (autocorrelations)
  bool dashed = false;
};

struct LinePlot {
  std::string title;
  std::string x_label;  // with unit, e.g. "time (s)"
  std::string y_label;  // with unit, e.g. "alpha (rad)"
  std::vector<PlotSeries> series;
  std::vector<double> horizontal_lines;  // drawn dashed grey
  int width = 640, height = 240;
  // Scaled to the width of the page (CSS class "plot wide": width 100 %, the
  // aspect kept), with about 12 time ticks instead of 8: a time history that
  // reads without zooming.
  bool wide = false;
  // A logarithmic x axis (Bode plots): x > 0 only, ticks at 1, 2, 5 x 10^k
  // (decades alone over more than two decades).
  bool log_x = false;
};

std::string RenderSvg(const LinePlot& plot);

// Tick values covering [lo, hi] with about `count` steps of 1, 2 or 5 x 10^k.
std::vector<double> NiceTicks(double lo, double hi, int count);
// Tick values of a logarithmic axis covering [lo, hi] (lo > 0): the decades,
// and 2 and 5 times them when the range is at most two decades.
std::vector<double> LogTicks(double lo, double hi);

std::string HtmlEscape(const std::string& s);

}  // namespace flightid
