// The uncertainty and the summary of a filter-error fit (filter_error.h):
// Cramer-Rao bounds from the innovations, the estimates of F with their
// sigmas, and the log of the filter. Used by filter_error.cc only.
#pragma once

#include "flightid/core/fit_summary.h"
#include "flightid/identify/filter_error.h"
#include "flightid/identify/internal/filter_error_problem.h"
#include "flightid/identify/internal/output_error_core.h"

namespace flightid::internal {

// The covariance, corrected covariance and identifiability of output error.
using FilterUncertainty = Uncertainty;

// Cramer-Rao bounds from the innovations and the colored-residual
// correction, in the order [shared | local[0] | local[1] | ...], the
// intensities q = F^2 mapped to F.
FilterUncertainty FilterErrorUncertainty(const FilterErrorProblem& problem,
                                         const FilterErrorOptions& options);

// The summary of the fit at `pass` (with the sigmas when `uncertainty` is
// given).
FitSummary SummarizeFilterError(const FilterErrorProblem& problem,
                                const RelaxationResult& relaxation,
                                const FilterPass& pass,
                                const Eigen::VectorXd& R,
                                const FilterUncertainty* uncertainty,
                                const FilterErrorOptions& options);

}  // namespace flightid::internal
