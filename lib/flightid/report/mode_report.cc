#include "flightid/report/mode_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "flightid/core/format.h"
#include "flightid/core/json_writer.h"

namespace flightid {

std::string FormatEigenvalue(const ModeCharacteristics& c) {
  if (!c.oscillatory) return FormatSignificant(c.eigenvalue.real());
  return FormatSignificant(c.eigenvalue.real()) + " ± " +
         FormatSignificant(c.eigenvalue.imag()) + "j";
}

double AgreeingDigits(double computed, double reference) {
  if (computed == reference) return 16.0;
  const double rel =
      std::abs(computed - reference) / std::max(std::abs(reference), 1e-300);
  return std::min(16.0, std::max(0.0, -std::log10(rel)));
}

namespace {

std::string Pad(const std::string& s, size_t width) {
  // Width in characters: count UTF-8 lead bytes only (the "±" is two bytes).
  size_t chars = 0;
  for (unsigned char c : s) chars += (c & 0xC0) != 0x80;
  return chars >= width ? s + " " : s + std::string(width - chars, ' ');
}

std::string StateList(const StateSpaceModel& m) {
  std::string s = "[";
  for (size_t i = 0; i < m.states.size(); ++i) {
    s += (i ? ", " : "") + m.states[i].name + " (" + m.states[i].unit + ")";
  }
  return s + "]";
}

std::string QuantityLabel(const std::string& q) {
  if (q == "wn") return "wn";
  if (q == "inverse_time_constant") return "1/tau";
  return q;
}

void ModeRow(std::ostringstream& o,
             const std::string& name,
             const ModeCharacteristics& c,
             const std::string& note) {
  o << "  " << Pad(name, 34) << Pad(FormatEigenvalue(c), 22)
    << Pad(FormatSignificant(c.natural_frequency), 11)
    << Pad(FormatSignificant(c.damping_ratio), 9)
    << Pad(FormatSignificant(c.period), 11)
    << Pad(FormatSignificant(c.time_constant), 10)
    << Pad(FormatSignificant(c.eigenvalue.real() > 0.0 ? c.time_to_double
                                                       : c.time_to_half),
           12);
  if (c.eigenvalue.real() > 0.0) o << "(doubles) ";
  o << note << "\n";
}

void Header(std::ostringstream& o, const std::string& first) {
  o << "  " << Pad(first, 34) << Pad("eigenvalue (1/s)", 22)
    << Pad("wn (rad/s)", 11) << Pad("zeta (-)", 9) << Pad("period (s)", 11)
    << Pad("tau (s)", 10) << Pad("t_half (s)", 12) << "\n";
}

int NormalizeIndex(const StateSpaceModel& m, const std::string& name) {
  return name.empty() ? -1 : FindSignal(m.states, name);
}

}  // namespace

std::string FormatModesText(const AircraftModes& modes,
                            const ModeReportOptions& options) {
  std::ostringstream o;
  o << modes.title << "\n";
  o << "source: " << modes.source << "\n";
  for (const auto& mm : modes.models) {
    o << "\n"
      << mm.model.description << "   x = " << StateList(mm.model) << "\n";
    Header(o, "mode (full model)");
    for (const auto& m : mm.analysis.modes) {
      ModeRow(o, DisplayName(m.kind), m.characteristics, m.note);
    }
    if (!mm.approximations.empty()) {
      o << "\n";
      Header(o, "reduced-order approximation");
      for (const auto& a : mm.approximations) {
        for (size_t i = 0; i < a.roots.size(); ++i) {
          ModeRow(o, i == 0 ? a.name : "", a.roots[i], i == 0 ? a.note : "");
        }
      }
    }
    if (options.phasors) {
      o << "\n  eigenvectors (magnitude relative to the normalizing state, "
           "phase in deg)\n";
      for (const auto& m : mm.analysis.modes) {
        o << "  " << Pad(DisplayName(m.kind), 16);
        for (const auto& p : EigenvectorPhasors(
                 m, mm.model, NormalizeIndex(mm.model, options.normalize_on))) {
          o << p.state << " " << FormatSignificant(p.magnitude) << "∠"
            << FormatSignificant(p.phase_deg, 4) << "°   ";
        }
        o << "\n";
      }
    }
    if (!mm.comparisons.empty()) {
      o << "\n  " << Pad("published value", 36) << Pad("published", 12)
        << Pad("computed", 12) << Pad("difference", 12) << "digits  source\n";
      for (const auto& c : mm.comparisons) {
        const std::string label = DisplayName([&] {
                                    ModeKind k = ModeKind::kUnclassified;
                                    FromString(c.mode, &k);
                                    return k;
                                  }()) +
                                  " " + QuantityLabel(c.quantity) + " (" +
                                  c.unit + ")";
        o << "  " << Pad(label, 36) << Pad(FormatSignificant(c.published), 12)
          << Pad(FormatSignificant(c.computed), 12);
        if (c.Available()) {
          char pct[32];
          std::snprintf(pct, sizeof(pct), "%+.2f %%",
                        100.0 * c.RelativeError());
          o << Pad(pct, 12)
            << Pad(FormatSignificant(AgreeingDigits(c.computed, c.published),
                                     2),
                   8);
        } else {
          o << Pad("no such mode", 20);
        }
        o << (c.note.empty() ? "line " + std::to_string(c.line) : c.note)
          << "\n";
      }
    }
  }
  if (!modes.warnings.empty()) {
    o << "\nwarnings:\n";
    for (const auto& w : modes.warnings) o << "  - " << w << "\n";
  }
  return o.str();
}

std::string FormatModesJson(const AircraftModes& modes,
                            const ModeReportOptions& options) {
  JsonWriter j;
  j.BeginObject().Field("title", modes.title).Field("source", modes.source);
  j.Key("models").BeginArray();
  for (const auto& mm : modes.models) {
    j.BeginObject().Field("description", mm.model.description);
    j.Key("states").BeginArray();
    for (const auto& s : mm.model.states)
      j.BeginObject().Field("name", s.name).Field("unit", s.unit).EndObject();
    j.EndArray();
    j.Key("A").BeginArray();
    for (Eigen::Index r = 0; r < mm.model.A.rows(); ++r) {
      j.BeginArray();
      for (Eigen::Index c = 0; c < mm.model.A.cols(); ++c)
        j.Number(mm.model.A(r, c));
      j.EndArray();
    }
    j.EndArray();
    auto characteristics = [&j](const ModeCharacteristics& c) {
      j.Field("eigenvalue_real_per_s", c.eigenvalue.real())
          .Field("eigenvalue_imag_per_s", c.eigenvalue.imag())
          .Field("oscillatory", c.oscillatory)
          .Field("natural_frequency_rad_per_s", c.natural_frequency)
          .Field("damping_ratio", c.damping_ratio)
          .Field("damped_frequency_rad_per_s", c.damped_frequency)
          .Field("period_s", c.period)
          .Field("time_constant_s", c.time_constant)
          .Field("inverse_time_constant_per_s", c.inverse_time_constant)
          .Field("time_to_half_s", c.time_to_half)
          .Field("time_to_double_s", c.time_to_double);
    };
    j.Key("modes").BeginArray();
    for (const auto& m : mm.analysis.modes) {
      j.BeginObject().Field("kind", ToString(m.kind));
      characteristics(m.characteristics);
      j.Field("note", m.note);
      j.Key("eigenvector").BeginArray();
      for (const auto& p : EigenvectorPhasors(
               m, mm.model, NormalizeIndex(mm.model, options.normalize_on))) {
        j.BeginObject()
            .Field("state", p.state)
            .Field("magnitude", p.magnitude)
            .Field("phase_deg", p.phase_deg)
            .EndObject();
      }
      j.EndArray().EndObject();
    }
    j.EndArray();
    j.Key("approximations").BeginArray();
    for (const auto& a : mm.approximations) {
      j.BeginObject()
          .Field("name", a.name)
          .Field("kind", ToString(a.kind))
          .Field("note", a.note);
      j.Key("roots").BeginArray();
      for (const auto& r : a.roots) {
        j.BeginObject();
        characteristics(r);
        j.EndObject();
      }
      j.EndArray().EndObject();
    }
    j.EndArray();
    j.Key("published").BeginArray();
    for (const auto& c : mm.comparisons) {
      j.BeginObject()
          .Field("mode", c.mode)
          .Field("quantity", c.quantity)
          .Field("unit", c.unit)
          .Field("published", c.published)
          .Field("computed", c.computed)
          .Field("relative_error", c.Available() ? c.RelativeError() : NAN)
          .Field("table_line", c.line)
          .EndObject();
    }
    j.EndArray().EndObject();
  }
  j.EndArray();
  j.Key("warnings").BeginArray();
  for (const auto& w : modes.warnings) j.String(w);
  j.EndArray().EndObject();
  return j.str();
}

}  // namespace flightid
