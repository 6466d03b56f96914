#include "flightid/modes/modal_analysis.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "flightid/core/error.h"

namespace flightid {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A root is "complex" when its imaginary part is above this fraction of its
// magnitude.
constexpr double kComplexTolerance = 1e-9;

struct RootGroup {
  int index;  // eigenvalue index (upper member for a pair)
  bool pair;
  double magnitude;
};

}  // namespace

std::string ToString(ModeKind kind) {
  switch (kind) {
    case ModeKind::kShortPeriod:
      return "short_period";
    case ModeKind::kPhugoid:
      return "phugoid";
    case ModeKind::kRoll:
      return "roll";
    case ModeKind::kSpiral:
      return "spiral";
    case ModeKind::kDutchRoll:
      return "dutch_roll";
    case ModeKind::kRollSpiral:
      return "roll_spiral";
    case ModeKind::kUnclassified:
      return "unclassified";
  }
  return "unclassified";
}

std::string DisplayName(ModeKind kind) {
  std::string s = ToString(kind);
  std::replace(s.begin(), s.end(), '_', ' ');
  if (kind == ModeKind::kDutchRoll) s = "Dutch roll";
  if (kind == ModeKind::kRollSpiral) s = "roll-spiral";
  return s;
}

bool FromString(const std::string& name, ModeKind* kind) {
  for (ModeKind k : {ModeKind::kShortPeriod, ModeKind::kPhugoid,
                     ModeKind::kRoll, ModeKind::kSpiral, ModeKind::kDutchRoll,
                     ModeKind::kRollSpiral, ModeKind::kUnclassified}) {
    if (ToString(k) == name) {
      *kind = k;
      return true;
    }
  }
  return false;
}

ModeFamily FamilyFromStates(const std::vector<Signal>& states) {
  static const std::set<std::string> longitudinal = {
      "u", "u_over_V", "w", "alpha", "q", "theta", "V"};
  static const std::set<std::string> lateral = {"beta", "v", "p", "r", "phi"};
  bool all_lon = !states.empty(), all_lat = !states.empty();
  for (const auto& s : states) {
    all_lon = all_lon && longitudinal.count(s.name);
    all_lat = all_lat && lateral.count(s.name);
  }
  if (all_lon) return ModeFamily::kLongitudinal;
  if (all_lat) return ModeFamily::kLateral;
  return ModeFamily::kUnknown;
}

ModeCharacteristics Characterize(std::complex<double> lambda) {
  ModeCharacteristics c;
  if (lambda.imag() < 0.0) lambda = std::conj(lambda);
  c.eigenvalue = lambda;
  const double sigma = lambda.real();
  c.natural_frequency = std::abs(lambda);
  c.oscillatory =
      lambda.imag() > kComplexTolerance * std::max(1e-300, c.natural_frequency);
  c.damped_frequency = c.oscillatory ? lambda.imag() : 0.0;
  c.damping_ratio =
      c.natural_frequency > 0.0 ? -sigma / c.natural_frequency : kNaN;
  if (!c.oscillatory)
    c.damping_ratio = sigma < 0 ? 1.0 : (sigma > 0 ? -1.0 : kNaN);
  c.period = c.oscillatory ? 2.0 * kPi / c.damped_frequency : kInf;
  c.time_constant = sigma != 0.0 ? -1.0 / sigma : kInf;
  c.inverse_time_constant = -sigma;
  c.time_to_half = sigma < 0.0 ? std::log(2.0) / -sigma : kNaN;
  c.time_to_double = sigma > 0.0 ? std::log(2.0) / sigma : kNaN;
  return c;
}

const Mode* ModalAnalysis::Find(ModeKind kind) const {
  for (const auto& m : modes) {
    if (m.kind == kind) return &m;
  }
  return nullptr;
}

ModalAnalysis AnalyzeModes(const StateSpaceModel& model) {
  return AnalyzeModes(model, FamilyFromStates(model.states));
}

ModalAnalysis AnalyzeModes(const StateSpaceModel& model, ModeFamily family) {
  ModalAnalysis result;
  result.family = family;
  if (model.A.rows() == 0) return result;
  if (!model.A.allFinite())
    throw NumericalError("the state matrix A has NaN or infinite entries");
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(model.A);
  if (solver.info() != Eigen::Success)
    throw NumericalError("eigenvalue computation failed");
  const Eigen::VectorXcd values = solver.eigenvalues();
  const Eigen::MatrixXcd vectors = solver.eigenvectors();

  // Group into real roots and conjugate pairs (keep the member with positive
  // imaginary part).
  std::vector<RootGroup> groups;
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    const double mag = std::abs(values[i]);
    const bool complex =
        std::abs(values[i].imag()) > kComplexTolerance * std::max(1e-300, mag);
    if (complex && values[i].imag() < 0.0) continue;
    groups.push_back({static_cast<int>(i), complex, mag});
  }
  std::sort(groups.begin(), groups.end(),
            [](const RootGroup& a, const RootGroup& b) {
              return a.magnitude < b.magnitude;
            });
  for (const auto& g : groups) {
    Mode m;
    m.characteristics = Characterize(values[g.index]);
    m.eigenvector = vectors.col(g.index);
    result.modes.push_back(m);
  }

  const int pairs = static_cast<int>(std::count_if(
      groups.begin(), groups.end(), [](const RootGroup& g) { return g.pair; }));
  const int reals = static_cast<int>(groups.size()) - pairs;
  auto& modes = result.modes;
  auto index_of = [&](const std::string& name) {
    return FindSignal(model.states, name);
  };

  if (family == ModeFamily::kLongitudinal && model.num_states() == 4) {
    if (pairs == 2) {
      modes[0].kind = ModeKind::kPhugoid;
      modes[1].kind = ModeKind::kShortPeriod;
    } else if (pairs == 1 && reals == 2) {
      const int pair = groups[0].pair ? 0 : (groups[1].pair ? 1 : 2);
      if (pair == 2) {
        modes[2].kind = ModeKind::kShortPeriod;
        modes[0].kind = modes[1].kind = ModeKind::kPhugoid;
        modes[0].note = modes[1].note = "phugoid split into two real roots";
      } else if (pair == 0) {
        modes[0].kind = ModeKind::kPhugoid;
        modes[1].kind = modes[2].kind = ModeKind::kShortPeriod;
        modes[1].note = modes[2].note =
            "short period split into two real roots (overdamped)";
      } else {
        result.warnings.push_back(
            "cannot classify the longitudinal modes: the oscillatory pair lies "
            "between the two "
            "real roots");
      }
    } else if (reals == 4) {
      modes[0].kind = modes[1].kind = ModeKind::kPhugoid;
      modes[2].kind = modes[3].kind = ModeKind::kShortPeriod;
      for (auto& m : modes) m.note = "four real roots: classified by magnitude";
      result.warnings.push_back(
          "both longitudinal modes are split into real roots; classified by "
          "root magnitude");
    }
  } else if (family == ModeFamily::kLongitudinal && model.num_states() == 2) {
    const bool short_period = index_of("alpha") >= 0 || index_of("w") >= 0;
    for (auto& m : modes)
      m.kind = short_period ? ModeKind::kShortPeriod : ModeKind::kPhugoid;
  } else if (family == ModeFamily::kLateral && model.num_states() == 4) {
    if (pairs == 1 && reals == 2) {
      int k = 0;
      for (size_t i = 0; i < modes.size(); ++i) {
        if (groups[i].pair) {
          modes[i].kind = ModeKind::kDutchRoll;
        } else {
          modes[i].kind = k++ == 0 ? ModeKind::kSpiral : ModeKind::kRoll;
        }
      }
    } else if (pairs == 2) {
      const int beta = index_of("beta"), phi = index_of("phi");
      if (beta >= 0 && phi >= 0) {
        auto ratio = [&](const Mode& m) {
          return std::abs(m.eigenvector[phi]) /
                 std::max(1e-300, std::abs(m.eigenvector[beta]));
        };
        const int rs = ratio(modes[0]) > ratio(modes[1]) ? 0 : 1;
        modes[rs].kind = ModeKind::kRollSpiral;
        modes[rs].note = "roll and spiral coupled into one oscillation";
        modes[1 - rs].kind = ModeKind::kDutchRoll;
      } else {
        result.warnings.push_back(
            "cannot classify two lateral oscillations without beta and phi");
      }
    } else {
      result.warnings.push_back(
          "cannot classify the lateral modes: " + std::to_string(reals) +
          " real roots and " + std::to_string(pairs) + " pairs");
    }
  } else if (family == ModeFamily::kLateral && model.num_states() == 1) {
    modes[0].kind = ModeKind::kRoll;
  } else {
    result.warnings.push_back(
        family == ModeFamily::kUnknown
            ? "the state names are not those of a longitudinal [u, w|alpha, q, "
              "theta] or lateral "
              "[beta, p, r, phi] model: modes are not classified"
            : "a " + std::to_string(model.num_states()) +
                  "-state model: modes are not classified");
  }
  for (const auto& m : modes) {
    if (!m.characteristics.stable() && m.kind != ModeKind::kUnclassified) {
      result.warnings.push_back(
          DisplayName(m.kind) + " mode is unstable (Re lambda = " +
          std::to_string(m.characteristics.eigenvalue.real()) + " 1/s)");
    }
  }
  return result;
}

std::vector<Phasor> EigenvectorPhasors(const Mode& mode,
                                       const StateSpaceModel& model,
                                       int normalize_on) {
  const Eigen::VectorXcd& v = mode.eigenvector;
  Eigen::Index largest = 0;
  v.cwiseAbs().maxCoeff(&largest);
  Eigen::Index k = largest;
  if (normalize_on >= 0 && normalize_on < v.size() &&
      std::abs(v[normalize_on]) > 1e-9 * std::abs(v[largest])) {
    k = normalize_on;
  }
  std::vector<Phasor> out;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    const std::complex<double> z = v[i] / v[k];
    double phase = std::arg(z) * 180.0 / kPi;
    if (phase <= -180.0) phase += 360.0;
    out.push_back({model.states[i].name, std::abs(z), phase});
  }
  return out;
}

Eigen::MatrixXd SteadyStateGain(const StateSpaceModel& model) {
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(model.A);
  if (!lu.isInvertible()) {
    throw NumericalError(
        "A is singular: the model has a pure integrator, G(0) is infinite");
  }
  return model.C * (-lu.solve(model.B)) + model.D;
}

}  // namespace flightid
