#include "flightid/identify/stepwise_regression.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cstdio>
#include <memory>

#include "flightid/identify/equation_error.h"

namespace flightid {

namespace {

// The normal equations of one state equation: G = X'X, b = X'y, yy = y'y.
struct Normal {
  Eigen::MatrixXd G;
  Eigen::VectorXd b;
  double yy = 0, sst = 0;
  int samples = 0;
};

// SSE of the least-squares fit on the columns `set` (indices into G).
double Sse(const Normal& eq, const std::vector<int>& set) {
  if (set.empty()) return eq.yy;
  const Eigen::Index s = static_cast<Eigen::Index>(set.size());
  Eigen::MatrixXd G(s, s);
  Eigen::VectorXd b(s);
  for (Eigen::Index i = 0; i < s; ++i) {
    b[i] = eq.b[set[static_cast<size_t>(i)]];
    for (Eigen::Index j = 0; j < s; ++j)
      G(i, j) = eq.G(set[static_cast<size_t>(i)], set[static_cast<size_t>(j)]);
  }
  const Eigen::VectorXd theta = G.ldlt().solve(b);
  return std::max(eq.yy - b.dot(theta), 0.0);
}

}  // namespace

StepwiseResult SelectTermsStepwise(const Experiment& e,
                                   const StepwiseOptions& options) {
  return SelectTermsStepwise(e, e.parameters, options);
}

StepwiseResult SelectTermsStepwise(const Experiment& e,
                                   const ParameterSet& parameters,
                                   const StepwiseOptions& options) {
  const EquationRegression reg = BuildEquationRegression(e, parameters);
  const ModelDefinition& def = e.model->definition();
  const int n = reg.states, k = static_cast<int>(reg.free.size());
  // Which equations each free parameter enters.
  std::vector<std::vector<int>> enters(static_cast<size_t>(k));
  for (int j = 0; j < k; ++j) {
    for (int i = 0; i < n; ++i) {
      for (Eigen::Index t = 0; t < reg.rows; ++t) {
        if (reg.Phi(t * n + i, j) != 0.0) {
          enters[static_cast<size_t>(j)].push_back(i);
          break;
        }
      }
    }
  }
  auto name = [&](int j) {
    return def.parameters[static_cast<size_t>(reg.free[static_cast<size_t>(j)])]
        .name;
  };
  StepwiseResult result;
  for (int i = 0; i < n; ++i) {
    StepwiseEquation out;
    out.equation = def.states[static_cast<size_t>(i)].name + "_dot";
    std::vector<int> columns;  // free parameters in this equation
    for (int j = 0; j < k; ++j) {
      const auto& in = enters[static_cast<size_t>(j)];
      if (std::find(in.begin(), in.end(), i) != in.end()) columns.push_back(j);
    }
    if (columns.empty()) continue;
    // This equation's rows and the normal equations of its columns.
    Eigen::MatrixXd X(reg.rows, static_cast<Eigen::Index>(columns.size()));
    Eigen::VectorXd y(reg.rows), xdot(reg.rows);
    for (Eigen::Index t = 0; t < reg.rows; ++t) {
      y[t] = reg.Y[t * n + i];
      xdot[t] = reg.Xdot[t * n + i];
      for (size_t c = 0; c < columns.size(); ++c)
        X(t, static_cast<Eigen::Index>(c)) = reg.Phi(t * n + i, columns[c]);
    }
    Normal eq;
    eq.G = X.transpose() * X;
    eq.b = X.transpose() * y;
    eq.yy = y.squaredNorm();
    // R^2 of the state derivative itself (the fixed terms explain their part).
    eq.sst = (xdot.array() - xdot.mean()).matrix().squaredNorm();
    eq.samples = static_cast<int>(reg.rows);
    out.samples = eq.samples;
    std::vector<int> set, candidates;
    for (size_t c = 0; c < columns.size(); ++c) {
      if (enters[static_cast<size_t>(columns[c])].size() > 1) {
        set.push_back(static_cast<int>(c));  // shared: always in
        out.shared.push_back(name(columns[c]));
      } else {
        candidates.push_back(static_cast<int>(c));
      }
    }
    auto r2 = [&](double sse) { return eq.sst > 0 ? 1.0 - sse / eq.sst : 1.0; };
    auto in_set = [&](int c) {
      return std::find(set.begin(), set.end(), c) != set.end();
    };
    for (int step = 0; step < options.max_steps; ++step) {
      bool changed = false;
      const double sse = Sse(eq, set);
      int best = -1;
      double best_f = 0;
      for (int c : candidates) {
        if (in_set(c)) continue;
        std::vector<int> more = set;
        more.push_back(c);
        const double s1 = Sse(eq, more);
        const double dof = eq.samples - static_cast<double>(more.size());
        const double f = s1 > 0 ? (sse - s1) / (s1 / dof) : 1e300;
        if (f > best_f) best_f = f, best = c;
      }
      if (best >= 0 && best_f >= options.f_in) {
        set.push_back(best);
        result.steps.push_back({out.equation, true, name(columns[best]), best_f,
                                r2(Sse(eq, set))});
        changed = true;
      }
      // The weakest selected candidate, if it no longer pulls its weight.
      const double sse_now = Sse(eq, set);
      const double dof = eq.samples - static_cast<double>(set.size());
      int worst = -1;
      double worst_f = 1e300;
      for (int c : set) {
        if (std::find(candidates.begin(), candidates.end(), c) ==
            candidates.end())
          continue;
        std::vector<int> less;
        for (int d : set) {
          if (d != c) less.push_back(d);
        }
        const double f =
            sse_now > 0 ? (Sse(eq, less) - sse_now) / (sse_now / dof) : 1e300;
        if (f < worst_f) worst_f = f, worst = c;
      }
      if (worst >= 0 && worst_f < options.f_out && worst != best) {
        set.erase(std::find(set.begin(), set.end(), worst));
        result.steps.push_back({out.equation, false, name(columns[worst]),
                                worst_f, r2(Sse(eq, set))});
        changed = true;
      }
      if (!changed) break;
    }
    out.sse = Sse(eq, set);
    out.r_squared = r2(out.sse);
    // PRESS from the hat diagonal of the final model.
    if (!set.empty()) {
      Eigen::MatrixXd Xs(reg.rows, static_cast<Eigen::Index>(set.size()));
      for (size_t c = 0; c < set.size(); ++c)
        Xs.col(static_cast<Eigen::Index>(c)) = X.col(set[c]);
      const Eigen::LDLT<Eigen::MatrixXd> G(Xs.transpose() * Xs);
      const Eigen::VectorXd theta = G.solve(Xs.transpose() * y);
      const Eigen::MatrixXd GinvXt = G.solve(Xs.transpose());
      const Eigen::VectorXd e_t = y - Xs * theta;
      for (Eigen::Index t = 0; t < reg.rows; ++t) {
        const double h = Xs.row(t).dot(GinvXt.col(t));
        const double loo = e_t[t] / std::max(1.0 - h, 1e-12);
        out.press += loo * loo;
      }
    } else {
      out.press = eq.yy;
    }
    for (int c : candidates) {
      (in_set(c) ? out.selected : out.dropped).push_back(name(columns[c]));
    }
    for (const auto& d : out.dropped) result.dropped.push_back(d);
    result.equations.push_back(out);
  }
  return result;
}

ParameterSet WithoutDroppedTerms(const ParameterSet& parameters,
                                 const StepwiseResult& r) {
  ParameterSet out = parameters;
  for (const auto& name : r.dropped) {
    const int i = out.Find(name);
    if (i < 0) continue;
    out[i].free = false;
    out[i].value = 0.0;
  }
  return out;
}

std::string FormatStepwise(const StepwiseResult& r) {
  std::string text = "stepwise regression (partial F to enter and to stay):\n";
  char line[200];
  for (const StepwiseStep& s : r.steps) {
    std::snprintf(line, sizeof(line),
                  "  %-10s %-7s %-10s F = %10.4g  R^2 = %.5f\n",
                  s.equation.c_str(), s.added ? "add" : "remove",
                  s.parameter.c_str(), s.partial_f, s.r_squared);
    text += line;
  }
  for (const StepwiseEquation& q : r.equations) {
    std::string kept, dropped;
    for (const auto& p : q.selected) kept += " " + p;
    for (const auto& p : q.shared) kept += " " + p + "(shared)";
    for (const auto& p : q.dropped) dropped += " " + p;
    std::snprintf(line, sizeof(line),
                  "  %s: R^2 = %.5f, PRESS = %.4g (SI^2, %d samples); kept:",
                  q.equation.c_str(), q.r_squared, q.press, q.samples);
    text += line + (kept.empty() ? std::string(" none") : kept) +
            "; dropped:" + (dropped.empty() ? std::string(" none") : dropped) +
            "\n";
  }
  return text;
}

}  // namespace flightid
