// Multiple shooting for output error (flightid/identify/output_error.h,
// OutputErrorOptions::multiple_shooting): the record cut into pieces with
// estimated initial states and continuity residuals, and the automatic switch
// from plain output error.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>

#include "flightid/core/error.h"
#include "flightid/identify/output_error.h"
#include "flightid/identify/output_error_internal.h"

namespace flightid {

namespace {

// Multiple shooting: every segment cut into pieces of about
// `shooting_interval_s` that share their boundary sample; each piece starts
// from its measured states (0 where unmeasured), or from the estimates of an
// earlier multiple-shooting fit `from`, all estimated; output biases are not
// carried over to the pieces. `uncertainty` as in EstimateOutputErrorCore.
OutputErrorSummary MultipleShootingFit(const Experiment& e,
                                       const OutputErrorOptions& options,
                                       bool uncertainty,
                                       const OutputErrorSummary* from) {
  Experiment pieces = e;
  pieces.segments.clear();
  internal::Continuity continuity;
  const int n = e.model->num_states();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(n);
  Eigen::VectorXi count = Eigen::VectorXi::Zero(n);
  for (const Segment& seg : e.segments) {
    const int length = std::max(
        5, static_cast<int>(std::lround(options.shooting_interval_s / seg.dt)));
    int first_piece = -1;
    for (int start = 0; start + 2 < seg.samples(); start += length) {
      const int end = std::min(start + length, seg.samples() - 1);
      Segment p;
      p.name = seg.name + "#" + std::to_string(start);
      p.file = seg.file;
      p.dt = seg.dt;
      p.time.assign(seg.time.begin() + start, seg.time.begin() + end + 1);
      p.inputs = seg.inputs.middleRows(start, end - start + 1);
      p.measured = seg.measured.middleRows(start, end - start + 1);
      if (seg.measured_states.rows() > 0)
        p.measured_states =
            seg.measured_states.middleRows(start, end - start + 1);
      p.initial_state =
          start == 0 ? seg.initial_state : Eigen::VectorXd::Zero(n);
      for (int i = 0; i < n && p.measured_states.rows() > 0; ++i) {
        if (std::isfinite(p.measured_states(0, i)))
          p.initial_state[i] = p.measured_states(0, i);
      }
      for (int i = 0; i < n && from; ++i) {
        const std::string name =
            e.model->definition().states[static_cast<size_t>(i)].name + "0";
        for (const auto& est : from->estimates) {
          if (est.kind == "initial_state" && est.segment == p.name &&
              est.name == name)
            p.initial_state[i] = est.value;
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
  OutputErrorSummary s = internal::EstimateOutputErrorCore(
      pieces, options, continuity, uncertainty);
  s.warnings.insert(
      s.warnings.begin(),
      "multiple shooting: " + std::to_string(pieces.segments.size()) +
          " pieces of " + FormatNumber("%.3g", options.shooting_interval_s) +
          " s with estimated initial states and continuity constraints");
  return s;
}

}  // namespace

namespace {

// The experiment with the model's start values replaced by a fit's parameter
// estimates: plain output error again, from where multiple shooting ended.
Experiment StartingFrom(const Experiment& e, const OutputErrorSummary& fit) {
  ModelDefinition def = e.model->definition();
  for (auto& p : def.parameters) {
    for (const auto& est : fit.estimates) {
      if (est.kind == "parameter" && est.name == p.name) p.value = est.value;
    }
  }
  Experiment retry = e;
  retry.model = std::make_shared<const CompiledModel>(def);
  return retry;
}

// A multiple-shooting fit without uncertainty is a start for plain output
// error: only its estimates are used (StartingFrom, WithUncertainty). Its time
// histories and fit metrics over every piece go before the plain fit runs.
void KeepEstimatesOnly(OutputErrorSummary* s) {
  OutputErrorSummary slim;
  slim.estimates = std::move(s->estimates);
  slim.converged = s->converged;
  slim.solver_iterations = s->solver_iterations;
  *s = std::move(slim);
}

// The multiple-shooting fit as the result: again from its own estimates,
// now with the information matrix, which the first fit left out.
OutputErrorSummary WithUncertainty(const Experiment& e,
                                   const OutputErrorOptions& options,
                                   const OutputErrorSummary& ms) {
  return MultipleShootingFit(StartingFrom(e, ms), options, true, &ms);
}

}  // namespace

OutputErrorSummary EstimateOutputError(const Experiment& e,
                                       const OutputErrorOptions& options) {
  using MS = OutputErrorOptions::MultipleShooting;
  if (options.multiple_shooting == MS::kAlways)
    return MultipleShootingFit(e, options, true, nullptr);
  std::string why;
  try {
    OutputErrorSummary plain =
        internal::EstimateOutputErrorCore(e, options, {});
    if (plain.IsSolutionUsable() || options.multiple_shooting == MS::kOff)
      return plain;
    // An unusable solution (not converged, or not identifiable): the classic
    // failure of plain output error on an unstable aircraft. Try multiple
    // shooting, then plain output error from its estimates; keep what is
    // usable.
    why = "plain output error gave no usable solution (" + plain.termination +
          ")";
    OutputErrorSummary ms = MultipleShootingFit(e, options, false, nullptr);
    if (!ms.converged) return plain;
    KeepEstimatesOnly(&ms);
    const Experiment retry = StartingFrom(e, ms);
    try {
      OutputErrorSummary again =
          internal::EstimateOutputErrorCore(retry, options, {});
      if (again.IsSolutionUsable()) {
        again.warnings.insert(again.warnings.begin(),
                              "switched to multiple shooting, then back to "
                              "plain output error from its estimates: " +
                                  why);
        return again;
      }
    } catch (const internal::DivergedStart&) {
    }
    ms = WithUncertainty(e, options, ms);
    if (!ms.IsSolutionUsable()) return plain;
    ms.warnings.insert(
        ms.warnings.begin(),
        "switched to multiple shooting (" + why +
            "); the values and sigmas are those of the multiple-shooting fit");
    return ms;
  } catch (const internal::DivergedStart& diverged) {
    if (options.multiple_shooting == MS::kOff) throw;
    OutputErrorSummary ms;
    try {
      ms = MultipleShootingFit(e, options, false, nullptr);
    } catch (const internal::DivergedStart&) {
      throw internal::DivergedStart(
          std::string(diverged.what()) +
          "; multiple shooting from these start values diverges too");
    }
    // Plain output error again, from the multiple-shooting estimates.
    KeepEstimatesOnly(&ms);
    const Experiment retry = StartingFrom(e, ms);
    why = std::string(diverged.what());
    try {
      OutputErrorSummary s =
          internal::EstimateOutputErrorCore(retry, options, {});
      s.warnings.insert(s.warnings.begin(),
                        "switched to multiple shooting, then back to plain "
                        "output error from its estimates: " +
                            why);
      s.solver_iterations += ms.solver_iterations;
      return s;
    } catch (const internal::DivergedStart&) {
      const int iterations = ms.solver_iterations;
      ms = WithUncertainty(e, options, ms);
      ms.solver_iterations += iterations;
      ms.warnings.insert(ms.warnings.begin(),
                         "switched to multiple shooting, and plain output "
                         "error still diverges from its estimates "
                         "(an unstable aircraft over this record): the values "
                         "and sigmas are those of the "
                         "multiple-shooting fit. " +
                             why);
      return ms;
    }
  }
}

}  // namespace flightid
