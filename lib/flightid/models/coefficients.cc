#include "flightid/models/coefficients.h"

#include <vector>

namespace flightid {

namespace {

// dimensional = Scale(ref) * coefficient.
enum class Scale {
  kForce,
  kForceRate,
  kPitch,
  kPitchRate,
  kRollAngle,
  kRollRate,
  kYawAngle,
  kYawRate,
  kLateralForceRate
};

double Factor(Scale s, const ReferenceQuantities& r) {
  const double qs = r.dynamic_pressure * r.wing_area;
  switch (s) {
    case Scale::kForce:
      return qs / r.mass;
    case Scale::kForceRate:
      return qs * r.chord / (2.0 * r.mass * r.airspeed);
    case Scale::kLateralForceRate:
      return qs * r.span / (2.0 * r.mass * r.airspeed);
    case Scale::kPitch:
      return qs * r.chord / r.Iy;
    case Scale::kPitchRate:
      return qs * r.chord * r.chord / (2.0 * r.Iy * r.airspeed);
    case Scale::kRollAngle:
      return qs * r.span / r.Ix;
    case Scale::kRollRate:
      return qs * r.span * r.span / (2.0 * r.Ix * r.airspeed);
    case Scale::kYawAngle:
      return qs * r.span / r.Iz;
    case Scale::kYawRate:
      return qs * r.span * r.span / (2.0 * r.Iz * r.airspeed);
  }
  return 0.0;
}

struct Pair {
  const char* dimensional;
  const char* coefficient;
  Scale scale;
};

const std::vector<Pair>& Pairs() {
  static const std::vector<Pair> pairs = {
      {"Xa", "CXa", Scale::kForce},
      {"Xq", "CXq", Scale::kForceRate},
      {"Xadot", "CXadot", Scale::kForceRate},
      {"Xde", "CXde", Scale::kForce},
      {"Za", "CZa", Scale::kForce},
      {"Zq", "CZq", Scale::kForceRate},
      {"Zadot", "CZadot", Scale::kForceRate},
      {"Zde", "CZde", Scale::kForce},
      {"Ma", "Cma", Scale::kPitch},
      {"Mq", "Cmq", Scale::kPitchRate},
      {"Madot", "Cmadot", Scale::kPitchRate},
      {"Mde", "Cmde", Scale::kPitch},
      {"Yb", "CYb", Scale::kForce},
      {"Yp", "CYp", Scale::kLateralForceRate},
      {"Yr", "CYr", Scale::kLateralForceRate},
      {"Yda", "CYda", Scale::kForce},
      {"Ydr", "CYdr", Scale::kForce},
      {"Lb", "Clb", Scale::kRollAngle},
      {"Lp", "Clp", Scale::kRollRate},
      {"Lr", "Clr", Scale::kRollRate},
      {"Lda", "Clda", Scale::kRollAngle},
      {"Ldr", "Cldr", Scale::kRollAngle},
      {"Nb", "Cnb", Scale::kYawAngle},
      {"Np", "Cnp", Scale::kYawRate},
      {"Nr", "Cnr", Scale::kYawRate},
      {"Nda", "Cnda", Scale::kYawAngle},
      {"Ndr", "Cndr", Scale::kYawAngle},
  };
  return pairs;
}

// The u-derivatives: dimensional = Factor * (2 C0 + Cu) / V with Factor the
// angle scale.
struct SpeedPair {
  const char* dimensional;
  const char* coefficient;
  const char* trim;
  Scale scale;
};
const std::vector<SpeedPair>& SpeedPairs() {
  static const std::vector<SpeedPair> pairs = {
      {"Xu", "CXu", "CX0", Scale::kForce},
      {"Zu", "CZu", "CZ0", Scale::kForce},
      {"Mu", "Cmu", "Cm0", Scale::kPitch},
  };
  return pairs;
}

double Get(const NamedValues& v, const char* name) {
  const auto it = v.find(name);
  return it == v.end() ? 0.0 : it->second;
}

}  // namespace

bool ReferenceQuantities::Check(std::string* why) const {
  const std::pair<const char*, double> positive[] = {
      {"dynamic pressure", dynamic_pressure},
      {"wing area", wing_area},
      {"mass", mass},
      {"airspeed", airspeed}};
  for (const auto& [name, value] : positive) {
    if (!(value > 0.0)) {
      if (why) *why = std::string(name) + " must be positive";
      return false;
    }
  }
  return true;
}

NamedValues DimensionalFromCoefficients(const NamedValues& c,
                                        const ReferenceQuantities& ref) {
  NamedValues out;
  for (const auto& p : Pairs()) {
    if (c.count(p.coefficient))
      out[p.dimensional] = Factor(p.scale, ref) * c.at(p.coefficient);
  }
  for (const auto& p : SpeedPairs()) {
    if (c.count(p.coefficient)) {
      out[p.dimensional] = Factor(p.scale, ref) *
                           (2.0 * Get(c, p.trim) + c.at(p.coefficient)) /
                           ref.airspeed;
    }
  }
  return out;
}

NamedValues CoefficientsFromDimensional(const NamedValues& d,
                                        const ReferenceQuantities& ref,
                                        const NamedValues& trim) {
  NamedValues out;
  for (const auto& p : Pairs()) {
    if (d.count(p.dimensional))
      out[p.coefficient] = d.at(p.dimensional) / Factor(p.scale, ref);
  }
  for (const auto& p : SpeedPairs()) {
    if (d.count(p.dimensional)) {
      out[p.coefficient] =
          d.at(p.dimensional) * ref.airspeed / Factor(p.scale, ref) -
          2.0 * Get(trim, p.trim);
    }
  }
  return out;
}

NamedValues StabilityAxisFromLiftDrag(const NamedValues& ld) {
  NamedValues out;
  out["CX0"] = -Get(ld, "CD0");
  out["CZ0"] = -Get(ld, "CL0");
  out["CXa"] = Get(ld, "CL0") - Get(ld, "CDa");
  out["CZa"] = -Get(ld, "CLa") - Get(ld, "CD0");
  out["CXu"] = -Get(ld, "CDu");
  out["CZu"] = -Get(ld, "CLu");
  out["CZq"] = -Get(ld, "CLq");
  out["CZadot"] = -Get(ld, "CLadot");
  out["CXde"] = -Get(ld, "CDde");
  out["CZde"] = -Get(ld, "CLde");
  return out;
}

}  // namespace flightid
