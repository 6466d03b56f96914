#include "flightid/validate/validation.h"

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/core/json_writer.h"
#include "flightid/io/fit_files.h"
#include "flightid/io/parameter_table.h"
#include "flightid/models/derivative_table.h"
#include "flightid/modes/aircraft_modes.h"

namespace flightid {

namespace {

std::string Fmt(const char* f, double v) { return FormatNumber(f, v); }

// Names of a derivative table that describe the flight condition, not a
// derivative.
const std::set<std::string>& ConditionNames() {
  static const std::set<std::string> s = {
      "V",    "qbar", "alpha0",   "gamma0", "W",  "m",  "g",   "S",      "b",
      "cbar", "mach", "altitude", "Ix",     "Iy", "Iz", "Ixz", "de_trim"};
  return s;
}

}  // namespace

int ValidationReport::passed() const {
  int n = 0;
  for (const auto& d : derivatives) n += d.pass;
  return n;
}
int ValidationReport::failed() const {
  return static_cast<int>(derivatives.size()) - passed();
}

bool ValidationOptions::IsValid(std::string* why) const {
  if (sigma_limit > 0 && std::isfinite(sigma_limit)) return true;
  if (why) *why = "the sigma limit must be positive";
  return false;
}

ValidationReport Validate(const FitSummary& fit,
                          const std::string& fit_label,
                          const FittedModes& modes,
                          const io::ParameterTable& table,
                          const ValidationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("validate: " + why);
  const std::string& reference_path = table.path();
  const double sigma_limit = options.sigma_limit;
  ValidationReport report;
  report.reference_path = reference_path;
  report.fit_dir = fit_label;
  report.sigma_limit = sigma_limit;
  std::set<std::string> matched;
  for (const auto& e : fit.estimates) {
    if (e.kind != ParameterKind::kModel) continue;
    const io::TableEntry* ref = table.Find(e.name);
    if (!ref) {
      if (e.free) report.unmatched_estimates.push_back(e.name);
      continue;
    }
    matched.insert(e.name);
    std::string why;
    const auto unit = ParseUnit(e.unit, &why);
    if (!unit)
      throw InputError(fit_label + "/fit.json", 0, 0,
                       "estimate " + e.name + ": " + why);
    if (unit->dimension != ref->unit.dimension) {
      throw InputError(reference_path, ref->line, 3,
                       e.name + " has unit '" + ref->unit_text +
                           "' in the table but '" + e.unit +
                           "' in the fit: the dimensions differ");
    }
    DerivativeCheck c;
    c.name = e.name;
    c.unit = e.unit;
    c.line = ref->line;
    c.estimate = e.value * unit->to_si;
    c.sigma = e.free ? e.standard_error * unit->to_si : 0.0;
    c.reference = ref->value;
    if (ref->extra_si.count("sigma"))
      c.reference_sigma = ref->extra_si.at("sigma");
    if (ref->extra_si.count("tolerance")) {
      c.has_tolerance = true;
      c.tolerance = ref->extra_si.at("tolerance");
    }
    c.difference = c.estimate - c.reference;
    const double combined =
        std::sqrt(c.sigma * c.sigma + c.reference_sigma * c.reference_sigma);
    c.sigmas = combined > 0 ? c.difference / combined : std::nan("");
    c.relative = c.reference != 0 ? c.difference / c.reference : std::nan("");
    c.pass =
        c.has_tolerance
            ? std::abs(c.difference) <= c.tolerance
            : (combined > 0 ? std::abs(c.difference) < sigma_limit * combined
                            : c.difference == 0);
    if (!e.free)
      continue;  // fixed values are inputs of the fit, not results: listed as
                 // matched only
    report.derivatives.push_back(c);
  }
  for (const auto& entry : table.entries()) {
    if (entry.name.rfind("mode.", 0) == 0 ||
        ConditionNames().count(entry.name) || matched.count(entry.name))
      continue;
    report.unmatched_reference.push_back(entry.name);
  }

  // Modes of the identified model with confidence intervals.
  for (const auto& m : modes.modes)
    report.modes.push_back({m, modes.model_name});
  if (modes.family == ModeFamily::kUnknown) {
    report.notes.push_back("the states of " + modes.model_name +
                           " are not a recognized longitudinal or lateral set: "
                           "modes unclassified");
  }
  try {
    const AircraftData aircraft = InterpretDerivativeTable(table);
    for (const auto& p : aircraft.published_modes) {
      ModeKind kind;
      if (!FromString(p.mode, &kind)) continue;
      for (const auto& im : report.modes) {
        if (im.mode.mode.kind != kind) continue;
        ModeCheck c;
        c.mode = p.mode;
        c.quantity = p.quantity;
        c.unit = p.quantity == "wn" ? "rad/s" : p.unit;
        c.estimate = ModeQuantity(im.mode.mode.characteristics, p.quantity);
        c.sigma = im.mode.Sigma(p.quantity);
        c.reference = p.value;
        c.relative = (c.estimate - c.reference) / c.reference;
        c.sigmas =
            c.sigma > 0 ? (c.estimate - c.reference) / c.sigma : std::nan("");
        c.source = "published (table line " + std::to_string(p.line) + ")";
        report.mode_checks.push_back(c);
        break;
      }
    }
  } catch (const InputError& e) {
    report.notes.push_back(
        std::string("the reference table is not a derivative table flightid "
                    "can model (") +
        e.what() + "): no published modes compared");
  }
  return report;
}

std::string ValidationReport::FormatText() const {
  std::ostringstream o;
  char b[320];
  o << "validation of " << fit_dir << " against " << reference_path << "\n";
  o << "rule: |estimate - reference| < " << Fmt("%g", sigma_limit)
    << " combined sigma (sqrt(sigma_est^2 + sigma_ref^2)), or the table's "
       "tolerance\n\n";
  std::snprintf(b, sizeof(b),
                "  %-10s %14s %11s %14s %11s %12s %8s %9s  %-6s %s\n", "name",
                "estimate", "sigma", "reference", "ref sigma", "difference",
                "in sigma", "relative", "result", "unit (SI)");
  o << b;
  for (const auto& d : derivatives) {
    std::snprintf(
        b, sizeof(b),
        "  %-10s %14.6g %11.3g %14.6g %11.3g %12.4g %8.2f %8.2f%%  %-6s %s\n",
        d.name.c_str(), d.estimate, d.sigma, d.reference, d.reference_sigma,
        d.difference, d.sigmas, 100 * d.relative, d.pass ? "pass" : "FAIL",
        d.unit.c_str());
    o << b;
  }
  o << "  " << passed() << " of " << derivatives.size()
    << " derivatives pass\n";
  if (!unmatched_estimates.empty()) {
    o << "  estimates with no reference value:";
    for (const auto& n : unmatched_estimates) o << " " << n;
    o << "\n";
  }
  if (!unmatched_reference.empty()) {
    o << "  reference values with no estimate:";
    for (const auto& n : unmatched_reference) o << " " << n;
    o << "\n";
  }
  o << "\nmodes of the identified model (1-sigma, first-order from the "
       "covariance)\n";
  std::vector<ModeWithUncertainty> identified;
  for (const auto& m : modes) identified.push_back(m.mode);
  o << FormatModesWithUncertainty(identified);
  if (!mode_checks.empty()) {
    o << "\n  "
      << "mode agreement with the published values\n";
    std::snprintf(b, sizeof(b), "  %-28s %12s %10s %12s %9s %9s  %s\n",
                  "quantity", "identified", "sigma", "published", "relative",
                  "in sigma", "source");
    o << b;
    for (const auto& c : mode_checks) {
      const std::string label = c.mode + " " + c.quantity + " (" + c.unit + ")";
      std::snprintf(b, sizeof(b),
                    "  %-28s %12.4g %10.2g %12.4g %8.2f%% %9.2f  %s\n",
                    label.c_str(), c.estimate, c.sigma, c.reference,
                    100 * c.relative, c.sigmas, c.source.c_str());
      o << b;
    }
  }
  if (!mode_checks.empty()) {
    o << "  (no pass/fail for modes: published modal values are printed to 3 "
         "digits, so their rounding\n"
         "   alone, up to 0.5 %, can exceed the identified sigma)\n";
  }
  for (const auto& n : notes) o << "note: " << n << "\n";
  return o.str();
}

std::string ValidationReport::ToJson(const std::string& folder) const {
  JsonWriter j;
  j.BeginObject()
      .Field("written_in", io::AbsoluteFolder(folder))
      .Field("reference", io::PathRelativeTo(reference_path, folder))
      .Field("fit", fit_dir)
      .Field("sigma_limit", sigma_limit)
      .Field("passed", passed())
      .Field("failed", failed());
  j.Key("derivatives").BeginArray();
  for (const auto& d : derivatives) {
    j.BeginObject()
        .Field("name", d.name)
        .Field("unit", d.unit)
        .Field("estimate", d.estimate)
        .Field("sigma", d.sigma)
        .Field("reference", d.reference)
        .Field("reference_sigma", d.reference_sigma)
        .Field("difference", d.difference)
        .Field("sigmas", d.sigmas)
        .Field("relative", d.relative)
        .Field("pass", d.pass)
        .Field("table_line", d.line)
        .EndObject();
  }
  j.EndArray();
  j.Key("modes").BeginArray();
  for (const auto& m : modes) {
    const auto& c = m.mode.mode.characteristics;
    j.BeginObject()
        .Field("kind", ToString(m.mode.mode.kind))
        .Field("eigenvalue_real_per_s", c.eigenvalue.real())
        .Field("eigenvalue_imag_per_s", c.eigenvalue.imag())
        .Field("natural_frequency_rad_per_s", c.natural_frequency)
        .Field("natural_frequency_sigma", m.mode.natural_frequency_sigma)
        .Field("damping_ratio", c.damping_ratio)
        .Field("damping_ratio_sigma", m.mode.damping_ratio_sigma)
        .Field("inverse_time_constant_per_s", c.inverse_time_constant)
        .Field("inverse_time_constant_sigma",
               m.mode.inverse_time_constant_sigma)
        .EndObject();
  }
  j.EndArray();
  j.Key("mode_checks").BeginArray();
  for (const auto& c : mode_checks) {
    j.BeginObject()
        .Field("mode", c.mode)
        .Field("quantity", c.quantity)
        .Field("unit", c.unit)
        .Field("identified", c.estimate)
        .Field("sigma", c.sigma)
        .Field("published", c.reference)
        .Field("relative", c.relative)
        .Field("sigmas", c.sigmas)
        .Field("source", c.source)
        .EndObject();
  }
  j.EndArray();
  j.Key("unmatched_estimates").BeginArray();
  for (const auto& n : unmatched_estimates) j.String(n);
  j.EndArray().Key("unmatched_reference").BeginArray();
  for (const auto& n : unmatched_reference) j.String(n);
  j.EndArray().Key("notes").BeginArray();
  for (const auto& n : notes) j.String(n);
  j.EndArray().EndObject();
  return j.str();
}

}  // namespace flightid
