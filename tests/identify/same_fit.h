// Two fits that must be the same to the bit (the same operations on the same
// numbers, e.g. on one and on two threads): the iterations, the message,
// every estimate's value and both sigmas, and det R after every step.
// Compared with ==, not within a tolerance.
#pragma once

#include <gtest/gtest.h>

#include <cmath>

#include "flightid/core/fit_summary.h"

namespace flightid::testing {

inline void ExpectSameFit(const FitSummary& a, const FitSummary& b) {
  EXPECT_EQ(a.solver_iterations, b.solver_iterations);
  EXPECT_EQ(a.message, b.message);
  ASSERT_EQ(a.estimates.size(), b.estimates.size());
  for (size_t i = 0; i < a.estimates.size(); ++i) {
    const EstimatedParameter &x = a.estimates[i], &y = b.estimates[i];
    EXPECT_EQ(x.value, y.value) << x.name;
    EXPECT_EQ(x.standard_error, y.standard_error) << x.name;
    // Both NaN (not computed) counts as the same.
    if (!(std::isnan(x.corrected_standard_error) &&
          std::isnan(y.corrected_standard_error))) {
      EXPECT_EQ(x.corrected_standard_error, y.corrected_standard_error)
          << x.name;
    }
  }
  ASSERT_EQ(a.history.size(), b.history.size());
  for (size_t i = 0; i < a.history.size(); ++i)
    EXPECT_EQ(a.history[i].det_r, b.history[i].det_r) << "step " << i;
}

}  // namespace flightid::testing
