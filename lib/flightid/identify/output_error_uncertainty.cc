// The uncertainty of an output-error fit
// (flightid/identify/internal/output_error_core.h): the information matrix and
// the colored-residual middle term, assembled segment by segment from the
// weighted sensitivities, and what follows from them (Cramer-Rao and corrected
// covariances, identifiability).
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "flightid/core/error.h"
#include "flightid/identify/information.h"
#include "flightid/identify/internal/output_error_core.h"

namespace flightid::internal {

void AddSegmentInformation(const SegmentJacobian& segment,
                           Eigen::Index samples,
                           Eigen::MatrixXd* F) {
  // The segment's J^T J, output by output, column by column.
  const Eigen::Index q = static_cast<Eigen::Index>(segment.cols.size());
  Eigen::MatrixXd block = Eigen::MatrixXd::Zero(q, q);
  for (const auto& output : segment.columns) {
    for (Eigen::Index a = 0; a < q; ++a) {
      const Eigen::Map<const Eigen::VectorXd> ca(
          output[static_cast<size_t>(a)].data(), samples);
      for (Eigen::Index c = 0; c <= a; ++c) {
        block(a, c) += ca.dot(Eigen::Map<const Eigen::VectorXd>(
            output[static_cast<size_t>(c)].data(), samples));
      }
    }
  }
  block = block.selfadjointView<Eigen::Lower>();
  for (Eigen::Index a = 0; a < q; ++a) {
    for (Eigen::Index c = 0; c < q; ++c)
      (*F)(segment.cols[static_cast<size_t>(a)],
           segment.cols[static_cast<size_t>(c)]) += block(a, c);
  }
}

Eigen::MatrixXd ColoredResidualMiddle(
    std::vector<SegmentJacobian>* jacobians,
    const std::vector<Eigen::MatrixXd>& residuals,
    const std::vector<double>& weights,
    Eigen::Index p,
    Eigen::Index max_lag,
    int threads) {
  // One product per segment and output, on the threads; summed in their
  // order, so the result does not depend on the threads.
  std::vector<std::pair<size_t, Eigen::Index>> terms;
  for (size_t s = 0; s < jacobians->size(); ++s) {
    for (Eigen::Index j = 0; j < residuals[s].cols(); ++j)
      terms.emplace_back(s, j);
  }
  std::vector<Eigen::MatrixXd> products(terms.size());
  ParallelFor(static_cast<int>(terms.size()), threads, [&](int t) {
    const auto [s, j] = terms[static_cast<size_t>(t)];
    const Eigen::MatrixXd& e = residuals[s];
    const Eigen::Index lags = std::min<Eigen::Index>(e.rows() - 1, max_lag);
    products[static_cast<size_t>(t)] = ColoredResidualProduct(
        std::move((*jacobians)[s].columns[static_cast<size_t>(j)]),
        weights[static_cast<size_t>(j)] * e.col(j), lags);
  });
  Eigen::MatrixXd middle = Eigen::MatrixXd::Zero(p, p);
  for (size_t s = 0, t = 0; s < jacobians->size(); ++s) {
    const SegmentJacobian& segment = (*jacobians)[s];
    const Eigen::Index c = static_cast<Eigen::Index>(segment.cols.size());
    Eigen::MatrixXd local = Eigen::MatrixXd::Zero(c, c);
    for (Eigen::Index j = 0; j < residuals[s].cols(); ++j, ++t)
      local += products[t];
    for (Eigen::Index a = 0; a < c; ++a) {
      for (Eigen::Index b = 0; b < c; ++b)
        middle(segment.cols[static_cast<size_t>(a)],
               segment.cols[static_cast<size_t>(b)]) += local(a, b);
    }
  }
  return middle;
}

Uncertainty EstimateUncertainty(OutputErrorProblem* problem,
                                const std::vector<Eigen::MatrixXd>& residuals,
                                const OutputErrorOptions& options) {
  const ParameterLayout& layout = problem->layout();
  const int k = layout.num_shared();
  const Eigen::Index p = k + layout.num_local_total();
  const int ny = problem->num_outputs();
  // Fisher information F = J^T J of the weighted sensitivities at the
  // solution. A segment's rows touch only the shared parameters and its own
  // unknowns: its J is kept by output and column on those (memory ~ rows x
  // (k + local)) and F assembled from the blocks; continuity and prior rows
  // are added from a sparse evaluation of those residual blocks alone.
  // The segments on the fit's threads (one segment's columns on them
  // otherwise: SegmentCost::set_column_threads).
  const int threads = std::max(1, options.solver.num_threads);
  const auto& costs = problem->costs();
  std::vector<SegmentJacobian> blocks;
  int column = k;
  for (size_t seg = 0; seg < costs.size(); ++seg)
    blocks.push_back(SegmentBlock(k, costs[seg]->layout().size(), &column));
  ParallelFor(static_cast<int>(costs.size()), threads, [&](int seg) {
    const size_t q = static_cast<size_t>(seg);
    if (!costs[q]->WeightedColumns(problem->shared().data(),
                                   problem->local()[q].data(),
                                   &blocks[q].columns)) {
      throw NumericalError("the simulation of segment '" +
                           problem->experiment().segments[q].name +
                           "' failed at the solution (sensitivities)");
    }
  });
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(p, p);
  for (size_t seg = 0; seg < costs.size(); ++seg)
    AddSegmentInformation(blocks[seg], costs[seg]->num_residuals() / ny, &F);
  if (!problem->other_blocks().empty()) {
    ceres::Problem::EvaluateOptions eval;
    eval.parameter_blocks = problem->ParameterBlocks();
    eval.residual_blocks = problem->other_blocks();
    ceres::CRSMatrix crs;
    problem->problem().Evaluate(eval, nullptr, nullptr, nullptr, &crs);
    for (int r = 0; r < crs.num_rows; ++r) {
      for (int q = crs.rows[static_cast<size_t>(r)];
           q < crs.rows[static_cast<size_t>(r) + 1]; ++q) {
        for (int t = crs.rows[static_cast<size_t>(r)];
             t < crs.rows[static_cast<size_t>(r) + 1]; ++t) {
          F(crs.cols[static_cast<size_t>(q)],
            crs.cols[static_cast<size_t>(t)]) +=
              crs.values[static_cast<size_t>(q)] *
              crs.values[static_cast<size_t>(t)];
        }
      }
    }
  }
  return UncertaintyOf(F, &blocks, residuals, problem->output_weights(),
                       options.colored_residual_lags, threads);
}

SegmentJacobian SegmentBlock(int k, int nl, int* column) {
  SegmentJacobian b;
  for (int c = 0; c < k; ++c) b.cols.push_back(c);
  for (int c = 0; c < nl; ++c) b.cols.push_back(*column + c);
  *column += nl;
  return b;
}

Uncertainty UncertaintyOf(const Eigen::MatrixXd& F,
                          std::vector<SegmentJacobian>* blocks,
                          const std::vector<Eigen::MatrixXd>& residuals,
                          const std::vector<double>& weights,
                          int lags,
                          int threads) {
  const Eigen::Index p = F.rows();
  const InformationAnalysis information = AnalyzeInformation(F);
  Uncertainty u;
  u.covariance = information.covariance;
  u.unidentifiable = information.unidentifiable;
  u.corrected =
      lags > 0
          ? Eigen::MatrixXd(u.covariance *
                            ColoredResidualMiddle(blocks, residuals, weights, p,
                                                  lags, threads) *
                            u.covariance)
          : Eigen::MatrixXd::Constant(p, p,
                                      std::numeric_limits<double>::quiet_NaN());
  return u;
}

}  // namespace flightid::internal
