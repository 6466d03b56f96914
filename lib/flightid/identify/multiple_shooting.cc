// Multiple shooting for output error
// (flightid/identify/internal/multiple_shooting.h). A start from which a
// piece diverges gives a summary with termination kFailure and no estimates.
#include "flightid/identify/internal/multiple_shooting.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/identify/fit_metrics.h"
#include "flightid/identify/internal/output_error_core.h"

namespace flightid::internal {
namespace {

// The result over the experiment's segments, as the pipeline and the fit's
// files expect it: a segment's model outputs are its pieces' joined (where
// two pieces share a sample, the later piece's, from its estimated initial
// state), and the fit metrics are those of the joined outputs against the data
// (shifted by the estimated shifts). The initial states of the pieces stay
// among the estimates.
void JoinPieces(const Experiment& e,
                const std::vector<int>& segment_of_piece,
                FitSummary* s) {
  if (s->segments.size() != segment_of_piece.size()) return;  // a failure
  std::vector<SegmentTimeHistory> joined(e.segments.size());
  std::vector<Eigen::MatrixXd> model_outputs(e.segments.size());
  std::vector<int> filled(e.segments.size(), 0);
  for (size_t g = 0; g < e.segments.size(); ++g) {
    model_outputs[g].resize(e.segments[g].samples(),
                            static_cast<Eigen::Index>(s->output_names.size()));
    joined[g].name = e.segments[g].name;
  }
  for (size_t k = 0; k < segment_of_piece.size(); ++k) {
    const size_t g = static_cast<size_t>(segment_of_piece[k]);
    const Eigen::MatrixXd& piece = s->segments[k].model;
    const int first = filled[g] == 0 ? 0 : filled[g] - 1;  // the shared one
    model_outputs[g].middleRows(first, piece.rows()) = piece;
    filled[g] = first + static_cast<int>(piece.rows());
  }
  ParameterSet shifts;
  for (const auto& est : s->estimates) {
    if (est.kind == ParameterKind::kShift) shifts.Add(est);
  }
  const Experiment shifted = e.shifts.empty()
                                 ? Experiment()
                                 : WithShiftsApplied(e, ShiftValues(e, shifts),
                                                     ShiftedChannels::kInputs);
  s->fits = ComputeFitMetrics(e.shifts.empty() ? e : shifted, model_outputs,
                              s->output_names, s->output_units);
  for (size_t g = 0; g < e.segments.size(); ++g)
    joined[g].model = std::move(model_outputs[g]);
  s->segments = std::move(joined);
}

}  // namespace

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
  std::vector<int> segment_of_piece;
  const int n = e.model->num_states();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(n);
  Eigen::VectorXi count = Eigen::VectorXi::Zero(n);
  for (const Segment& seg : e.segments) {
    const int length = std::max(
        5, static_cast<int>(std::lround(options.shooting_interval_s / seg.dt)));
    int first_piece = -1;
    for (int begin = 0; begin + 2 < seg.samples(); begin += length) {
      int end = std::min(begin + length, seg.samples() - 1);
      // A tail too short for a piece of its own (3 samples) joins the last
      // piece: every sample is in a piece.
      if (seg.samples() - 1 - end < 2) end = seg.samples() - 1;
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
      segment_of_piece.push_back(static_cast<int>(&seg - e.segments.data()));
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
  // One piece has no continuity to hold it: its simulation must also stay
  // within the envelope, as plain output error's (an error, as there).
  if (continuity.pairs.empty()) {
    if (auto diverged = StartDivergence(pieces, start, options.interpolation))
      throw NumericalError(*diverged);
  }
  FitSummary s =
      EstimateOutputErrorCore(pieces, start, options, continuity, uncertainty);
  // The result (with uncertainty) is over the experiment's segments; a start
  // for plain output error keeps its pieces.
  if (uncertainty) JoinPieces(e, segment_of_piece, &s);
  s.warnings.insert(
      s.warnings.begin(),
      "multiple shooting: " + std::to_string(pieces.segments.size()) +
          " pieces of " + FormatNumber("%.3g", options.shooting_interval_s) +
          " s with estimated initial states and continuity constraints");
  return s;
}

}  // namespace flightid::internal
