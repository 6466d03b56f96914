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
// when the start values diverge.
OutputErrorSummary EstimateOutputErrorCore(const Experiment& experiment,
                                           const OutputErrorOptions& options,
                                           const Continuity& continuity);

}  // namespace flightid::internal
