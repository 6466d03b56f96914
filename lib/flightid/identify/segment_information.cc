// The information matrix and the colored-residual middle term of an
// output-error fit, assembled segment by segment from the weighted
// sensitivities (flightid/identify/output_error_internal.h).
#include <algorithm>
#include <utility>

#include "flightid/identify/information.h"
#include "flightid/identify/output_error_internal.h"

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
    Eigen::Index max_lag) {
  Eigen::MatrixXd middle = Eigen::MatrixXd::Zero(p, p);
  for (size_t s = 0; s < jacobians->size(); ++s) {
    SegmentJacobian& segment = (*jacobians)[s];
    const Eigen::MatrixXd& e = residuals[s];
    const Eigen::Index n = e.rows(), ny = e.cols(),
                       c = static_cast<Eigen::Index>(segment.cols.size());
    const Eigen::Index lags = std::min<Eigen::Index>(n - 1, max_lag);
    Eigen::MatrixXd local = Eigen::MatrixXd::Zero(c, c);
    for (Eigen::Index j = 0; j < ny; ++j) {
      local += ColoredResidualProduct(
          std::move(segment.columns[static_cast<size_t>(j)]),
          weights[static_cast<size_t>(j)] * e.col(j), lags);
    }
    for (Eigen::Index a = 0; a < c; ++a) {
      for (Eigen::Index b = 0; b < c; ++b)
        middle(segment.cols[static_cast<size_t>(a)],
               segment.cols[static_cast<size_t>(b)]) += local(a, b);
    }
  }
  return middle;
}

}  // namespace flightid::internal
