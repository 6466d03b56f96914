#include "flightid/report/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace flightid {

std::string HtmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

std::vector<double> NiceTicks(double lo, double hi, int count) {
  if (!(hi > lo)) {
    const double d = std::max(1e-12, std::abs(lo) * 0.1 + 1e-12);
    lo -= d, hi += d;
  }
  const double raw = (hi - lo) / std::max(1, count);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step;
       t += step) {
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  }
  return ticks;
}

std::vector<double> LogTicks(double lo, double hi) {
  std::vector<double> ticks;
  if (!(lo > 0) || !(hi >= lo)) return ticks;
  const bool fine = hi / lo <= 100.0;
  for (int k = static_cast<int>(std::floor(std::log10(lo)));
       k <= static_cast<int>(std::ceil(std::log10(hi))); ++k) {
    const double decade = std::pow(10.0, k);
    for (double m : {1.0, 2.0, 5.0}) {
      if (m != 1.0 && !fine) continue;
      const double t = m * decade;
      if (t >= lo * (1 - 1e-9) && t <= hi * (1 + 1e-9)) ticks.push_back(t);
    }
  }
  return ticks;
}

namespace {
std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.4g", v);
  return b;
}
std::string Coord(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.1f", v);
  return b;
}
}  // namespace

std::string RenderSvg(const LinePlot& p) {
  const double left = 64, right = 12, top = 24, bottom = 40;
  const double w = p.width - left - right, h = p.height - top - bottom;
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  // Positions along x: the values, or their logarithms on a log axis.
  auto tx = [&](double x) {
    return p.log_x ? (x > 0 ? std::log10(x) : NAN) : x;
  };
  for (const auto& s : p.series) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(tx(s.x[i])) || !std::isfinite(s.y[i])) continue;
      xmin = std::min(xmin, tx(s.x[i])), xmax = std::max(xmax, tx(s.x[i]));
      ymin = std::min(ymin, s.y[i]), ymax = std::max(ymax, s.y[i]);
    }
    if (s.stems) ymin = std::min(ymin, 0.0), ymax = std::max(ymax, 0.0);
  }
  for (double l : p.horizontal_lines)
    ymin = std::min(ymin, l), ymax = std::max(ymax, l);
  if (xmin > xmax) xmin = 0, xmax = 1, ymin = 0, ymax = 1;
  // Tick labels, and their positions (the logarithms on a log axis).
  std::vector<double> xt =
      p.log_x ? LogTicks(std::pow(10.0, xmin), std::pow(10.0, xmax))
              : NiceTicks(xmin, xmax, p.wide ? 12 : 8);
  const std::vector<double> yt = NiceTicks(ymin, ymax, 5);
  std::vector<double> xt_at = xt;
  if (p.log_x) {
    for (double& t : xt_at) t = std::log10(t);
  } else {
    xmin = std::min(xmin, xt.front()), xmax = std::max(xmax, xt.back());
  }
  if (!(xmax > xmin)) xmin -= 0.5, xmax += 0.5;
  ymin = std::min(ymin, yt.front()), ymax = std::max(ymax, yt.back());
  auto X = [&](double x) { return left + (x - xmin) / (xmax - xmin) * w; };
  auto Y = [&](double y) { return top + (ymax - y) / (ymax - ymin) * h; };
  std::ostringstream o;
  o << "<svg class=\"plot" << (p.wide ? " wide" : "")
    << "\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << p.width
    << "\" height=\"" << p.height << "\" viewBox=\"0 0 " << p.width << " "
    << p.height << "\">";
  o << "<text x=\"" << left << "\" y=\"16\" class=\"title\">"
    << HtmlEscape(p.title) << "</text>";
  o << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << w
    << "\" height=\"" << h << "\" fill=\"none\" stroke=\"#999\"/>";
  for (size_t i = 0; i < xt.size(); ++i) {
    const double t = xt_at[i];
    o << "<line x1=\"" << Coord(X(t)) << "\" y1=\"" << top + h << "\" x2=\""
      << Coord(X(t)) << "\" y2=\"" << top << "\" stroke=\"#eee\"/><text x=\""
      << Coord(X(t)) << "\" y=\"" << top + h + 14
      << "\" text-anchor=\"middle\" class=\"tick\">" << Num(xt[i]) << "</text>";
  }
  for (double t : yt) {
    o << "<line x1=\"" << left << "\" y1=\"" << Coord(Y(t)) << "\" x2=\""
      << left + w << "\" y2=\"" << Coord(Y(t))
      << "\" stroke=\"#eee\"/><text x=\"" << left - 4 << "\" y=\""
      << Coord(Y(t) + 4) << "\" text-anchor=\"end\" class=\"tick\">" << Num(t)
      << "</text>";
  }
  for (double l : p.horizontal_lines) {
    o << "<line x1=\"" << left << "\" y1=\"" << Coord(Y(l)) << "\" x2=\""
      << left + w << "\" y2=\"" << Coord(Y(l))
      << "\" stroke=\"#888\" stroke-dasharray=\"4 3\"/>";
  }
  o << "<text x=\"" << left + w / 2 << "\" y=\"" << p.height - 6
    << "\" text-anchor=\"middle\" class=\"label\">" << HtmlEscape(p.x_label)
    << "</text>";
  o << "<text transform=\"translate(14," << top + h / 2
    << ") rotate(-90)\" text-anchor=\"middle\" class=\"label\">"
    << HtmlEscape(p.y_label) << "</text>";
  for (const auto& s : p.series) {
    if (s.stems) {
      for (size_t i = 0; i < s.x.size(); ++i) {
        o << "<line x1=\"" << Coord(X(tx(s.x[i]))) << "\" y1=\"" << Coord(Y(0))
          << "\" x2=\"" << Coord(X(tx(s.x[i]))) << "\" y2=\""
          << Coord(Y(s.y[i])) << "\" stroke=\"" << s.color << "\"/>";
      }
      continue;
    }
    // Thin the polyline to at most ~2 points per pixel column.
    const size_t stride =
        std::max<size_t>(1, s.x.size() / static_cast<size_t>(2 * w));
    o << "<polyline fill=\"none\" stroke=\"" << s.color
      << "\" stroke-width=\"1.2\""
      << (s.dashed ? " stroke-dasharray=\"5 3\"" : "") << " points=\"";
    for (size_t i = 0; i < s.x.size(); i += stride) {
      if (std::isfinite(s.y[i]) && std::isfinite(tx(s.x[i])))
        o << Coord(X(tx(s.x[i]))) << "," << Coord(Y(s.y[i])) << " ";
    }
    o << "\"/>";
  }
  double lx = left + 8;
  for (const auto& s : p.series) {
    o << "<line x1=\"" << lx << "\" y1=\"" << top + 10 << "\" x2=\"" << lx + 16
      << "\" y2=\"" << top + 10 << "\" stroke=\"" << s.color
      << "\" stroke-width=\"2\"/><text x=\"" << lx + 20 << "\" y=\"" << top + 14
      << "\" class=\"legend\">" << HtmlEscape(s.name) << "</text>";
    lx += 30 + 7.0 * static_cast<double>(s.name.size());
  }
  o << "</svg>";
  return o.str();
}

}  // namespace flightid
