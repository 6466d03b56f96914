// Multiple shooting for output error
// (flightid/identify/internal/multiple_shooting.h). A start from which a
// piece diverges gives a summary with termination kFailure and no estimates.
#include "flightid/identify/internal/multiple_shooting.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "flightid/core/format.h"
#include "flightid/identify/internal/output_error_core.h"

namespace flightid::internal {

FitSummary MultipleShootingFit(const Experiment& e,
                               const ParameterSet& start,
                               const OutputErrorOptions& options,
                               bool uncertainty,
                               const FitSummary* from) {
  Experiment pieces;
  pieces.spec = e.spec;
  pieces.model = e.model;
  pieces.parameters = e.parameters;
  pieces.fit_outputs = e.fit_outputs;
  pieces.notes = e.notes;
  pieces.shifts = e.shifts;
  Continuity continuity;
  const int n = e.model->num_states();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(n);
  Eigen::VectorXi count = Eigen::VectorXi::Zero(n);
  for (const Segment& seg : e.segments) {
    const int length = std::max(
        5, static_cast<int>(std::lround(options.shooting_interval_s / seg.dt)));
    int first_piece = -1;
    for (int begin = 0; begin + 2 < seg.samples(); begin += length) {
      const int end = std::min(begin + length, seg.samples() - 1);
      Segment p;
      p.name = seg.name + "#" + std::to_string(begin);
      p.file = seg.file;
      p.dt = seg.dt;
      p.time.assign(seg.time.begin() + begin, seg.time.begin() + end + 1);
      p.inputs = seg.inputs.middleRows(begin, end - begin + 1);
      p.measured = seg.measured.middleRows(begin, end - begin + 1);
      if (seg.measured_states.rows() > 0)
        p.measured_states =
            seg.measured_states.middleRows(begin, end - begin + 1);
      // A shifted channel is interpolated in the whole segment's record.
      p.shift_sources = seg.shift_sources;
      for (ShiftSource& source : p.shift_sources) source.offset += begin;
      p.initial_state =
          begin == 0 ? seg.initial_state : Eigen::VectorXd::Zero(n);
      for (int i = 0; i < n && p.measured_states.rows() > 0; ++i) {
        if (std::isfinite(p.measured_states(0, i)))
          p.initial_state[i] = p.measured_states(0, i);
      }
      if (from) {
        for (const auto& est : from->estimates) {
          if (est.kind == ParameterKind::kInitialState &&
              est.segment == p.name && est.index >= 0 && est.index < n)
            p.initial_state[est.index] = est.value;
        }
      }
      p.initial_state_free.assign(static_cast<size_t>(n), true);
      const int index = static_cast<int>(pieces.segments.size());
      if (first_piece >= 0) continuity.pairs.push_back({index - 1, index});
      first_piece = first_piece < 0 ? index : first_piece;
      pieces.segments.push_back(std::move(p));
      if (end == seg.samples() - 1) break;
    }
    for (int i = 0; i < n && seg.measured_states.rows() > 0; ++i) {
      for (int k = 0; k < seg.samples(); ++k) {
        if (std::isfinite(seg.measured_states(k, i))) {
          sum[i] += seg.measured_states(k, i) * seg.measured_states(k, i);
          ++count[i];
        }
      }
    }
  }
  continuity.weights.resize(n);
  for (int i = 0; i < n; ++i) {
    const double rms = count[i] > 0 ? std::sqrt(sum[i] / count[i]) : 1.0;
    continuity.weights[i] = options.continuity_weight / std::max(rms, 1e-9);
  }
  // The pieces start from measured states: only a non-finite simulation
  // counts as diverging (no envelope test).
  if (auto diverged =
          StartDivergence(pieces, start, options.interpolation, false)) {
    FitSummary failed;
    failed.termination = FitTermination::kFailure;
    failed.message = *diverged;
    return failed;
  }
  FitSummary s =
      EstimateOutputErrorCore(pieces, start, options, continuity, uncertainty);
  s.warnings.insert(
      s.warnings.begin(),
      "multiple shooting: " + std::to_string(pieces.segments.size()) +
          " pieces of " + FormatNumber("%.3g", options.shooting_interval_s) +
          " s with estimated initial states and continuity constraints");
  return s;
}

}  // namespace flightid::internal
