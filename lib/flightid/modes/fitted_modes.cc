#include "flightid/modes/fitted_modes.h"

#include <cstdio>

#include "flightid/core/format.h"
#include "flightid/models/linearize.h"
#include "flightid/modes/modal_analysis.h"

namespace flightid {

FittedModes ModesOfFit(const FitSummary& fit,
                       const CompiledModel& model,
                       const std::vector<double>& x0,
                       const std::vector<double>& u0) {
  const ParameterSet fitted = fit.FittedParameters();
  std::vector<double> values;
  for (const auto& p : model.definition().parameters) {
    const int i = fitted.Find(p.name);
    values.push_back(i >= 0 ? fitted[i].value : p.value);
  }
  // The model parameter of each covariance entry (-1: an initial state or
  // bias, which does not enter A).
  std::vector<int> parameter_of;
  Eigen::VectorXd theta(static_cast<Eigen::Index>(fit.free_indices.size()));
  for (size_t a = 0; a < fit.free_indices.size(); ++a) {
    const EstimatedParameter& e =
        fit.estimates[static_cast<size_t>(fit.free_indices[a])];
    const int i =
        e.kind == ParameterKind::kModel ? model.FindParameter(e.name) : -1;
    parameter_of.push_back(i);
    theta[static_cast<Eigen::Index>(a)] =
        i >= 0 ? values[static_cast<size_t>(i)] : 0.0;
  }
  auto a_of_theta = [&](const Eigen::VectorXd& t) {
    std::vector<double> v = values;
    for (size_t a = 0; a < parameter_of.size(); ++a) {
      if (parameter_of[a] >= 0)
        v[static_cast<size_t>(parameter_of[a])] =
            t[static_cast<Eigen::Index>(a)];
    }
    return LinearizeModel(model, v, x0, u0).A;
  };
  FittedModes out;
  out.model_name = model.definition().name;
  out.linear = LinearizeModel(model, values, x0, u0);
  out.modes =
      ModesWithUncertainty(a_of_theta, theta, fit.covariance, out.linear);
  out.family = AnalyzeModes(out.linear).family;
  return out;
}

std::string FormatModesWithUncertainty(
    const std::vector<ModeWithUncertainty>& modes) {
  std::string text;
  char b[320];
  std::snprintf(b, sizeof(b), "  %-14s %-24s %-22s %-22s %s\n", "mode",
                "eigenvalue (1/s)", "wn (rad/s)", "zeta (-)", "1/tau (1/s)");
  text += b;
  for (const auto& m : modes) {
    const auto& c = m.mode.characteristics;
    char ev[64];
    if (c.oscillatory) {
      std::snprintf(ev, sizeof(ev), "%.4g ± %.4gj", c.eigenvalue.real(),
                    c.eigenvalue.imag());
    } else {
      std::snprintf(ev, sizeof(ev), "%.4g", c.eigenvalue.real());
    }
    const std::string wn =
        c.oscillatory ? FormatNumber("%.4g", c.natural_frequency) + " ± " +
                            FormatNumber("%.2g", m.natural_frequency_sigma)
                      : "-";
    const std::string zeta =
        c.oscillatory ? FormatNumber("%.4g", c.damping_ratio) + " ± " +
                            FormatNumber("%.2g", m.damping_ratio_sigma)
                      : "-";
    const std::string inv = FormatNumber("%.4g", c.inverse_time_constant) +
                            " ± " +
                            FormatNumber("%.2g", m.inverse_time_constant_sigma);
    std::snprintf(b, sizeof(b), "  %-14s %-24s %-22s %-22s %s\n",
                  DisplayName(m.mode.kind).c_str(), ev, wn.c_str(),
                  zeta.c_str(), inv.c_str());
    text += b;
  }
  return text;
}

}  // namespace flightid
