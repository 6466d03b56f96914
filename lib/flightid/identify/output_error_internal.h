// Internal to the identify layer: the output-error estimator core, which
// multiple shooting (flightid/identify/multiple_shooting.cc) calls with
// continuity residuals between pieces.
#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "flightid/core/error.h"
#include "flightid/identify/output_error.h"

namespace flightid::internal {

// The simulation from the start values is not finite or leaves the envelope.
class DivergedStart : public NumericalError {
 public:
  using NumericalError::NumericalError;
};

// Consecutive pieces (a, b) tied by continuity residuals, with one weight per
// state.
struct Continuity {
  std::vector<std::pair<int, int>> pairs;
  Eigen::VectorXd weights;
};

// Output error on `experiment` as it is (no switching); throws DivergedStart
// when the start values diverge. With `uncertainty` false the information
// matrix and everything from it (standard errors, correlations,
// identifiability) are left out: multiple shooting's estimates are usually
// only the start of a plain fit, and its information matrix over every piece's
// initial state is the largest thing such a fit would hold.
OutputErrorSummary EstimateOutputErrorCore(const Experiment& experiment,
                                           const OutputErrorOptions& options,
                                           const Continuity& continuity,
                                           bool uncertainty = true);

// The weighted Jacobian of one segment on the columns it touches.
struct SegmentJacobian {
  std::vector<int> cols;  // global column of each block column
  // [output][block column][sample] (SegmentCost::Columns): released by
  // ColoredResidualMiddle
  std::vector<std::vector<std::vector<double>>> columns;
};

// F += J^T J of the segment's columns (`samples` rows per output), on its
// global columns.
void AddSegmentInformation(const SegmentJacobian& segment,
                           Eigen::Index samples,
                           Eigen::MatrixXd* F);

// Morelli & Klein (1997) correction for colored residuals:
//   Cov = F^-1 [ sum_j J_j^T P_j J_j ] F^-1,   (P_j)_kl = rho_j(k - l)
// with J_j the weighted sensitivities of output j and rho_j the autocovariance
// of its weighted residuals within each segment, for lags up to `max_lag`
// (ColoredResidualProduct, by FFT): the middle term, p x p. Consumes the
// columns of `jacobians` (each is released once transformed).
Eigen::MatrixXd ColoredResidualMiddle(
    std::vector<SegmentJacobian>* jacobians,
    const std::vector<Eigen::MatrixXd>& residuals,  // samples x ny, unweighted
    const std::vector<double>& weights,             // per output
    Eigen::Index p,
    Eigen::Index max_lag);

}  // namespace flightid::internal
