#include "flightid/trim/operating_point.h"

#include <Eigen/Dense>
#include <cmath>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/core/names.h"
#include "flightid/models/linearize.h"

namespace flightid {

OperatingPoint ZeroOperatingPoint(const CompiledModel& model) {
  OperatingPoint zero;
  zero.x.assign(static_cast<size_t>(model.num_states()), 0.0);
  zero.u.assign(static_cast<size_t>(model.num_inputs()), 0.0);
  zero.description = "zero (a linear model: the same everywhere)";
  return zero;
}

MeanFlightConditionSums::MeanFlightConditionSums(int states, int inputs)
    : states_(states),
      inputs_(inputs),
      sum_(Eigen::VectorXd::Zero(states + inputs)),
      sum2_(Eigen::VectorXd::Zero(states + inputs)) {}

void MeanFlightConditionSums::Add(const Eigen::VectorXd& z) {
  FLIGHTID_CHECK(z.size() == sum_.size());
  sum_ += z;
  sum2_ += z.cwiseProduct(z);
  count_ += 1;
}

MeanFlightCondition MeanFlightConditionSums::Condition() const {
  FLIGHTID_CHECK(count_ > 0);
  const Eigen::VectorXd mean = sum_ / count_;
  const Eigen::VectorXd deviation =
      (sum2_ / count_ - mean.cwiseProduct(mean)).cwiseMax(0.0).cwiseSqrt();
  const int n = states_, m = inputs_;
  MeanFlightCondition c;
  c.state_mean.assign(mean.data(), mean.data() + n);
  c.state_deviation.assign(deviation.data(), deviation.data() + n);
  c.input_mean.assign(mean.data() + n, mean.data() + n + m);
  c.input_deviation.assign(deviation.data() + n, deviation.data() + n + m);
  return c;
}

OperatingPoint TrimNearMeanCondition(const CompiledModel& model,
                                     const std::vector<double>& parameters,
                                     const MeanFlightCondition& c) {
  const int n = model.num_states(), m = model.num_inputs();
  FLIGHTID_CHECK(static_cast<int>(c.state_mean.size()) == n);
  FLIGHTID_CHECK(static_cast<int>(c.input_mean.size()) == m);
  Eigen::VectorXd z0(n + m), scale(n + m);
  auto deviation = [](double mean, double s) {
    return std::max(std::isfinite(s) ? s : 0.0, 1e-6 + 1e-3 * std::abs(mean));
  };
  for (int i = 0; i < n; ++i) {
    const double mean = c.state_mean[static_cast<size_t>(i)];
    z0[i] = mean;
    scale[i] = deviation(mean, c.state_deviation[static_cast<size_t>(i)]);
  }
  for (int i = 0; i < m; ++i) {
    const double mean = c.input_mean[static_cast<size_t>(i)];
    z0[n + i] = mean;
    scale[n + i] = deviation(mean, c.input_deviation[static_cast<size_t>(i)]);
  }
  auto split = [&](const Eigen::VectorXd& z, std::vector<double>* x,
                   std::vector<double>* u) {
    x->assign(z.data(), z.data() + n);
    u->assign(z.data() + n, z.data() + n + m);
  };
  OperatingPoint point;
  point.description = "trim nearest the mean flight condition";
  std::vector<double> x, u;
  split(z0, &x, &u);
  // The dynamic states, from the structure of A at the mean condition.
  StateSpaceModel at_mean;
  try {
    at_mean = LinearizeModel(model, parameters, x, u);
  } catch (const NumericalError&) {
    throw NumericalError("the model " + model.definition().name +
                         " is not finite at the data's mean flight condition: "
                         "give the operating point (--at)");
  }
  std::vector<bool> dynamic(static_cast<size_t>(n), true);
  for (bool changed = true; changed;) {
    changed = false;
    for (int i = 0; i < n; ++i) {
      if (!dynamic[static_cast<size_t>(i)]) continue;
      bool used = false;
      for (int j = 0; j < n && !used; ++j)
        used = dynamic[static_cast<size_t>(j)] && at_mean.A(j, i) != 0.0;
      if (!used) {
        dynamic[static_cast<size_t>(i)] = false;
        changed = true;
      }
    }
  }
  std::vector<int> rows;
  for (int i = 0; i < n; ++i) {
    if (dynamic[static_cast<size_t>(i)]) {
      rows.push_back(i);
      point.dynamic_states.push_back(
          model.definition().states[static_cast<size_t>(i)].name);
    }
  }
  const Eigen::VectorXd w_inv = scale;
  Eigen::VectorXd z = z0;
  const int r = static_cast<int>(rows.size());
  for (int iteration = 0; iteration < 50; ++iteration) {
    split(z, &x, &u);
    const StateSpaceModel lin = LinearizeModel(model, parameters, x, u);
    std::vector<double> w(static_cast<size_t>(model.workspace_size())),
        xdot(static_cast<size_t>(n));
    model.InitializeWorkspace(w.data());
    model.Derivatives(x.data(), u.data(), parameters.data(), w.data(),
                      xdot.data());
    Eigen::VectorXd f(r);
    Eigen::MatrixXd J(r, n + m);
    for (int k = 0; k < r; ++k) {
      const int i = rows[static_cast<size_t>(k)];
      f[k] = xdot[static_cast<size_t>(i)];
      J.row(k) << lin.A.row(i), lin.B.row(i);
    }
    point.residual_norm = f.norm();
    if (!std::isfinite(point.residual_norm)) break;
    const double scale_f = 1e-12 * (1.0 + (J.cwiseAbs() * w_inv).maxCoeff());
    if (point.residual_norm <= scale_f) {
      point.x = x, point.u = u, point.xdot = xdot;
      return point;
    }
    const Eigen::MatrixXd JW = J * w_inv.asDiagonal();
    const Eigen::VectorXd y =
        JW.completeOrthogonalDecomposition().solve(J * (z - z0) - f);
    z = z0 + w_inv.cwiseProduct(y);
  }
  throw NumericalError(
      "no trim of " + model.definition().name +
      " near the data's mean flight condition (residual " +
      FormatNumber("%.3g", point.residual_norm) +
      " SI after 50 iterations): give the operating point (--at)");
}

void NamedOperatingPoint(const CompiledModel& model,
                         const std::map<std::string, double>& values,
                         const std::string& source,
                         std::vector<double>* x,
                         std::vector<double>* u) {
  const ModelDefinition& d = model.definition();
  x->assign(d.states.size(), 0.0);
  u->assign(d.inputs.size(), 0.0);
  for (const auto& [name, value] : values) {
    const int i = model.FindState(name), j = model.FindInput(name);
    if (i >= 0) {
      (*x)[static_cast<size_t>(i)] = value;
    } else if (j >= 0) {
      (*u)[static_cast<size_t>(j)] = value;
    } else {
      std::vector<std::string> names;
      for (const auto& q : d.states) names.push_back(q.name);
      for (const auto& q : d.inputs) names.push_back(q.name);
      throw InputError(source + ": '" + name +
                       "' is neither a state nor an input of " + d.file +
                       DidYouMean(name, names));
    }
  }
}

}  // namespace flightid
