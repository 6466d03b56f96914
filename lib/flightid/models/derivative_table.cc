#include "flightid/models/derivative_table.h"

#include <map>

#include "flightid/core/error.h"
#include "flightid/core/names.h"

namespace flightid {

namespace {

const std::map<std::string, Dimension>& Schema() {
  static const std::map<std::string, Dimension> schema = [] {
    std::map<std::string, Dimension> s = {
        {"V", dim::kVelocity},
        {"qbar", dim::kPressure},
        {"alpha0", dim::kNone},
        {"gamma0", dim::kNone},
        {"W", dim::kForce},
        {"m", dim::kMass},
        {"g", dim::kAcceleration},
        {"S", dim::kArea},
        {"b", dim::kLength},
        {"cbar", dim::kLength},
        {"mach", dim::kNone},
        {"altitude", dim::kLength},
        {"Ix", dim::kInertia},
        {"Iy", dim::kInertia},
        {"Iz", dim::kInertia},
        {"Ixz", dim::kInertia},
        {"de_trim", dim::kNone},
        // longitudinal, both axes
        {"Xu", dim::kFrequency},
        {"Zu", dim::kFrequency},
        {"Mu", dim::kPerLengthTime},
        {"Mq", dim::kFrequency},
        {"Zq", dim::kVelocity},
        // stability axes
        {"Xa", dim::kAcceleration},
        {"Za", dim::kAcceleration},
        {"Zadot", dim::kVelocity},
        {"Ma", dim::kAngularAcceleration},
        {"Madot", dim::kFrequency},
        // body axes
        {"Xw", dim::kFrequency},
        {"Zw", dim::kFrequency},
        {"Zwdot", dim::kNone},
        {"Mw", dim::kPerLengthTime},
        {"Mwdot", dim::kPerLength},
        // lateral, unprimed
        {"Yb", dim::kAcceleration},
        {"Yp", dim::kVelocity},
        {"Yr", dim::kVelocity},
        {"Lb", dim::kAngularAcceleration},
        {"Lp", dim::kFrequency},
        {"Lr", dim::kFrequency},
        {"Nb", dim::kAngularAcceleration},
        {"Np", dim::kFrequency},
        {"Nr", dim::kFrequency},
        // lateral, primed body axes
        {"Yv", dim::kFrequency},
        {"Yp_star", dim::kNone},
        {"Yr_star", dim::kNone},
    };
    for (const char* c : {"de", "dt"}) {
      s[std::string("X") + c] = dim::kAcceleration;
      s[std::string("Z") + c] = dim::kAcceleration;
      s[std::string("M") + c] = dim::kAngularAcceleration;
    }
    for (const char* c : {"da", "dr"}) {
      s[std::string("Y") + c] = dim::kAcceleration;
      s[std::string("Y") + c + "_star"] = dim::kFrequency;
      for (const char* m : {"L", "N"}) {
        s[std::string(m) + c] = dim::kAngularAcceleration;
        s[std::string(m) + c + "_prime"] = dim::kAngularAcceleration;
      }
    }
    for (const char* m : {"L", "N"}) {
      s[std::string(m) + "b_prime"] = dim::kAngularAcceleration;
      s[std::string(m) + "p_prime"] = dim::kFrequency;
      s[std::string(m) + "r_prime"] = dim::kFrequency;
    }
    return s;
  }();
  return schema;
}

const std::map<std::string, std::string>& Aliases() {
  static const std::map<std::string, std::string> a = {
      {"Xalpha", "Xa"},       {"Zalpha", "Za"},       {"Malpha", "Ma"},
      {"Zalphadot", "Zadot"}, {"Malphadot", "Madot"}, {"Ybeta", "Yb"},
      {"Lbeta", "Lb"},        {"Nbeta", "Nb"}};
  return a;
}

const std::map<std::string, Dimension>& ModeQuantities() {
  static const std::map<std::string, Dimension> q = {
      {"wn", dim::kFrequency},
      {"zeta", dim::kNone},
      {"inverse_time_constant", dim::kFrequency},
      {"time_constant", dim::kTime},
      {"period", dim::kTime},
      {"t_half", dim::kTime}};
  return q;
}

const std::vector<std::string> kModeNames = {
    "short_period", "phugoid", "roll", "spiral", "dutch_roll", "roll_spiral"};

std::vector<std::string> KnownNames() {
  std::vector<std::string> names;
  for (const auto& [n, d] : Schema()) names.push_back(n);
  for (const auto& [n, d] : Aliases()) names.push_back(n);
  for (const auto& m : kModeNames) {
    for (const auto& [q, d] : ModeQuantities())
      names.push_back("mode." + m + "." + q);
  }
  return names;
}

}  // namespace

AircraftData InterpretDerivativeTable(const io::ParameterTable& table) {
  AircraftData a;
  a.title = table.title();
  a.path = table.path();
  std::map<std::string, double> v;
  for (const auto& e : table.entries()) {
    std::string name = e.name;
    if (name.rfind("mode.", 0) == 0) {
      const size_t dot = name.find('.', 5);
      const std::string mode =
          dot == std::string::npos ? "" : name.substr(5, dot - 5);
      const std::string quantity =
          dot == std::string::npos ? "" : name.substr(dot + 1);
      const auto q = ModeQuantities().find(quantity);
      bool known_mode = false;
      for (const auto& m : kModeNames) known_mode = known_mode || m == mode;
      if (!known_mode || q == ModeQuantities().end()) {
        throw InputError(table.path(), e.line, 1,
                         "unknown modal value '" + name + "'" +
                             DidYouMean(name, KnownNames()) +
                             "; expected mode.<mode>.<quantity>");
      }
      if (e.unit.dimension != q->second) {
        throw InputError(table.path(), e.line, 3,
                         name + " has unit '" + e.unit_text +
                             "' but needs a unit of " + q->second.SiUnit());
      }
      a.published_modes.push_back(
          {mode, quantity, e.value, q->second.SiUnit(), e.note, e.line});
      continue;
    }
    if (Aliases().count(name)) name = Aliases().at(name);
    const auto it = Schema().find(name);
    if (it == Schema().end()) {
      throw InputError(
          table.path(), e.line, 1,
          "unknown name '" + e.name + "'" + DidYouMean(e.name, KnownNames()));
    }
    if (e.unit.dimension != it->second) {
      throw InputError(table.path(), e.line, 3,
                       e.name + " has unit '" + e.unit_text + "' (" +
                           e.unit.dimension.SiUnit() +
                           ") but needs a unit of " + it->second.SiUnit());
    }
    if (v.count(name)) {
      throw InputError(table.path(), e.line, 1,
                       e.name + " is given twice (also as an alias)");
    }
    v[name] = e.value;
  }
  auto has = [&](const std::string& n) { return v.count(n) > 0; };
  auto get = [&](const std::string& n) { return has(n) ? v.at(n) : 0.0; };
  auto line_of = [&](std::initializer_list<const char*> names) {
    for (const char* n : names) {
      if (const auto* e = table.Find(n)) return e->line;
    }
    return 0;
  };

  a.condition.airspeed = get("V");
  a.condition.alpha0 = get("alpha0");
  a.condition.gamma0 = get("gamma0");
  if (has("g")) a.condition.gravity = get("g");
  a.mass = has("m") ? get("m") : get("W") / 9.80665;
  a.Ix = get("Ix"), a.Iy = get("Iy"), a.Iz = get("Iz"), a.Ixz = get("Ixz");

  const bool body =
      has("Xw") || has("Zw") || has("Zwdot") || has("Mw") || has("Mwdot");
  const bool stab =
      has("Xa") || has("Za") || has("Zadot") || has("Ma") || has("Madot");
  if (body && stab) {
    throw InputError(
        table.path(), line_of({"Xa", "Za", "Zadot", "Ma", "Madot"}), 1,
        "the table mixes body-axis (Xw, Zw, Mw...) and stability-axis (Xa, Za, "
        "Ma...) longitudinal derivatives; keep one set");
  }
  std::vector<LongitudinalControl> lon_controls;
  for (const char* c : {"de", "dt"}) {
    const std::string X = std::string("X") + c, Z = std::string("Z") + c,
                      M = std::string("M") + c;
    if (has(X) || has(Z) || has(M))
      lon_controls.push_back({c, get(X), get(Z), get(M)});
  }
  if (body) {
    LongitudinalBodyDerivatives d;
    d.Xu = get("Xu"), d.Xw = get("Xw"), d.Zu = get("Zu"), d.Zw = get("Zw");
    d.Zwdot = get("Zwdot"), d.Zq = get("Zq"), d.Mu = get("Mu"),
    d.Mw = get("Mw");
    d.Mwdot = get("Mwdot"), d.Mq = get("Mq"), d.controls = lon_controls;
    a.longitudinal_body = d;
  } else if (stab || has("Xu") || has("Mq")) {
    LongitudinalStabilityDerivatives d;
    d.Xu = get("Xu"), d.Xa = get("Xa"), d.Zu = get("Zu"), d.Za = get("Za");
    d.Zadot = get("Zadot"), d.Zq = get("Zq"), d.Mu = get("Mu"),
    d.Ma = get("Ma");
    d.Madot = get("Madot"), d.Mq = get("Mq"), d.controls = lon_controls;
    a.longitudinal_stability = d;
  }

  bool primed = false, unprimed = false;
  for (const auto& [n, value] : v) {
    if (n.size() > 6 && n.compare(n.size() - 6, 6, "_prime") == 0)
      primed = true;
    if ((n[0] == 'L' || n[0] == 'N') && n.find("_prime") == std::string::npos)
      unprimed = true;
  }
  if (primed && unprimed) {
    throw InputError(
        table.path(), 0, 0,
        "the table mixes primed (Lp_prime...) and unprimed (Lp...) lateral "
        "derivatives; keep one set");
  }
  const double V = a.condition.airspeed;
  if ((a.HasLongitudinal() || primed || unprimed) && !(V > 0.0)) {
    throw InputError(table.path(), 0, 0,
                     "the table has derivatives but no airspeed V");
  }
  if (primed) {
    LateralPrimedDerivatives d;
    d.Yv = has("Yv") ? get("Yv") : get("Yb") / V;
    d.Yp_star = has("Yp_star") ? get("Yp_star") : get("Yp") / V;
    d.Yr_star = has("Yr_star") ? get("Yr_star") : get("Yr") / V;
    d.Lb = get("Lb_prime"), d.Lp = get("Lp_prime"), d.Lr = get("Lr_prime");
    d.Nb = get("Nb_prime"), d.Np = get("Np_prime"), d.Nr = get("Nr_prime");
    for (const char* c : {"da", "dr"}) {
      const std::string s(c);
      if (has("L" + s + "_prime") || has("N" + s + "_prime") ||
          has("Y" + s + "_star") || has("Y" + s)) {
        const double y =
            has("Y" + s + "_star") ? get("Y" + s + "_star") : get("Y" + s) / V;
        d.controls.push_back(
            {s, y, get("L" + s + "_prime"), get("N" + s + "_prime")});
      }
    }
    a.lateral_primed = d;
  } else if (unprimed) {
    if (!(a.Ix > 0.0 && a.Iz > 0.0)) {
      throw InputError(table.path(), 0, 0,
                       "unprimed lateral derivatives (Lp, Nr, ...) need the "
                       "inertias Ix and Iz "
                       "(and Ixz, default 0)");
    }
    LateralStabilityDerivatives d;
    d.Yb = get("Yb"), d.Yp = get("Yp"), d.Yr = get("Yr");
    d.Lb = get("Lb"), d.Lp = get("Lp"), d.Lr = get("Lr");
    d.Nb = get("Nb"), d.Np = get("Np"), d.Nr = get("Nr");
    d.Ix = a.Ix, d.Iz = a.Iz, d.Ixz = a.Ixz;
    for (const char* c : {"da", "dr"}) {
      const std::string s(c);
      if (has("Y" + s) || has("L" + s) || has("N" + s)) {
        d.controls.push_back({s, get("Y" + s), get("L" + s), get("N" + s)});
      }
    }
    a.lateral_stability = d;
  }
  return a;
}

AircraftData ReadAircraftTable(const std::string& path) {
  return InterpretDerivativeTable(io::ReadParameterTable(path));
}

std::optional<LongitudinalStabilityDerivatives> ApproximationLongitudinalSet(
    const AircraftData& a) {
  if (a.longitudinal_stability) return a.longitudinal_stability;
  if (!a.longitudinal_body) return std::nullopt;
  const auto& b = *a.longitudinal_body;
  const double V = a.condition.airspeed;
  LongitudinalStabilityDerivatives d;
  d.Xu = b.Xu, d.Zu = b.Zu, d.Mu = b.Mu, d.Mq = b.Mq, d.Zq = b.Zq;
  d.Xa = V * b.Xw, d.Za = V * b.Zw, d.Ma = V * b.Mw, d.Madot = V * b.Mwdot,
  d.Zadot = V * b.Zwdot;
  d.controls = b.controls;
  return d;
}

std::optional<LateralPrimedDerivatives> ApproximationLateralSet(
    const AircraftData& a) {
  if (a.lateral_primed) return a.lateral_primed;
  if (a.lateral_stability)
    return PrimedFromStability(*a.lateral_stability, a.condition.airspeed);
  return std::nullopt;
}

std::vector<StateSpaceModel> BuildLinearModels(const AircraftData& a,
                                               const std::string& axes) {
  if (axes != "native" && axes != "body" && axes != "stability") {
    throw InputError("unknown axes '" + axes +
                     "' (expected body, stability or native)");
  }
  std::vector<StateSpaceModel> models;
  const FlightCondition& fc = a.condition;
  if (a.longitudinal_body) {
    StateSpaceModel m = LongitudinalBodyModel(fc, *a.longitudinal_body);
    models.push_back(axes == "stability" ? LongitudinalBodyToStability(m, fc)
                                         : m);
  } else if (a.longitudinal_stability) {
    StateSpaceModel m =
        LongitudinalStabilityModel(fc, *a.longitudinal_stability);
    models.push_back(axes == "body" ? LongitudinalStabilityToBody(m, fc) : m);
  }
  if (a.lateral_primed) {
    StateSpaceModel m = LateralBodyPrimedModel(fc, *a.lateral_primed);
    models.push_back(axes == "stability" ? LateralBodyToStability(m, fc) : m);
  } else if (a.lateral_stability) {
    StateSpaceModel m = LateralStabilityModel(fc, *a.lateral_stability);
    models.push_back(axes == "body" ? LateralStabilityToBody(m, fc) : m);
  }
  return models;
}

}  // namespace flightid
