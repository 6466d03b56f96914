// Cost functions of output-error identification
// (flightid/identify/output_error.h).
//
// SegmentCost: the residuals v_k = z_k - (y_k(theta, x0) + b) of one maneuver,
// on the parameter blocks [free model parameters, estimated channel shifts]
// and [this segment's free initial states and biases]. A shifted input is
// interpolated in the simulation; for a shifted output the simulated output is
// interpolated at t_k + s and compared with the sample z_k as recorded
// (flightid/identify/channel_shift.h), both in the scalar of the evaluation,
// so d v / d shift is exact too. The Jacobian is exact: the simulation runs
// with ceres::Jet<double, N>, N the smallest compiled size that holds the
// unknowns (more unknowns are taken in chunks of 32, one simulation each). With
// `weights` the residual of output j is multiplied by w_j = 1/sqrt(R_jj), the
// measurement-noise weighting (the weights are shared and updated between
// noise relaxations).
//
// CompressedSegmentCost: the same least-squares term in square-root
// information form (Bierman 1977, ch. 5; the "data compression" of Maine &
// Iliff's MMLE, which accumulates the information matrix instead of keeping
// the sensitivities). With r the m weighted residuals and J = dr/du their
// Jacobian on the p unknowns, A = J^T J = R^T R and b = J^T r, the p + 1
// residuals
//     [ R^-T b ;  sqrt(r^T r - |R^-T b|^2) ]   with Jacobian   [ R ; 0 ]
// have the same cost |r|^2 / 2, gradient J^T r and Gauss-Newton model
// |r + J d|^2 as the m original ones (the last residual is the part of r
// outside the range of J), so Levenberg-Marquardt takes the same steps. A, b
// and r^T r are accumulated per output while the sensitivities are simulated;
// no m x p matrix is ever formed, for Ceres or for the cost. The returned
// Jacobian is that of the linear model, not the derivative of R^-T b: use
// SegmentCost for gradient checks.
//
// PriorCost: (theta_i - mu) / sigma, a Gaussian prior on one parameter.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "flightid/identify/channel_shift.h"
#include "flightid/identify/cost_functions/sample_rows.h"
#include "flightid/identify/experiment.h"
#include "flightid/identify/parameter_layout.h"
#include "flightid/simulate/model_simulation.h"

namespace flightid {

// What the segments of a time-domain fit share about the model (output
// error's SharedProblem, filter error's FilterShared).
struct SharedModel {
  const CompiledModel* model = nullptr;
  std::vector<int> outputs;          // model output index per fitted output
  std::vector<int> free_parameters;  // model parameter index per shared unknown
  std::vector<double>
      parameter_values;  // all model parameters (fixed ones are used as is)
  InputInterpolation interpolation = InputInterpolation::kLinear;
};

struct SharedProblem : SharedModel {
  // The estimated shifts (Experiment::shifts): shared unknowns after the
  // free model parameters.
  std::vector<ChannelShift> shifts;
};

// A segment's inputs with the input shifts among `shifts` at `values` (one per
// shift, seconds).
template <typename T>
ShiftedInputs<T> InputsWithShifts(const Segment& segment,
                                  const std::vector<ChannelShift>& shifts,
                                  const T* values) {
  const size_t m = static_cast<size_t>(segment.inputs.cols());
  std::vector<const ShiftSource*> sources(m, nullptr);
  std::vector<T> at(m, T(0.0));
  for (size_t i = 0; i < shifts.size(); ++i) {
    if (!shifts[i].input) continue;
    sources[static_cast<size_t>(shifts[i].index)] = &segment.shift_sources[i];
    at[static_cast<size_t>(shifts[i].index)] = values[i];
  }
  return ShiftedInputs<T>(segment.inputs, segment.dt, std::move(sources),
                          std::move(at));
}

class SegmentCost : public ceres::CostFunction {
 public:
  SegmentCost(const SharedProblem* shared,
              const Segment* segment,
              SegmentLayout layout,
              std::shared_ptr<const std::vector<double>> weights = nullptr);

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override;

  const SegmentLayout& layout() const { return layout_; }
  int num_unknowns() const { return num_free_ + layout_.size(); }
  int num_shared() const { return num_free_; }
  int num_outputs() const { return static_cast<int>(shared_->outputs.size()); }
  int segment_samples() const { return num_residuals() / num_outputs(); }
  // Per-row factors on top of the output weights (robust reweighting, the
  // square roots of the IRLS weights); null: none.
  void set_sample_weights(std::shared_ptr<const std::vector<double>> weights) {
    sample_weights_ = std::move(weights);
  }
  // The factors of the residual rows: w_j times the row's robust weight, or
  // (without `output_weights`) the robust weight alone.
  RowWeights row_weights(bool output_weights) const {
    return {output_weights ? weights_.get() : nullptr, sample_weights_.get()};
  }
  double OutputWeight(int j) const {
    return weights_ ? (*weights_)[static_cast<size_t>(j)] : 1.0;
  }
  // Unweighted residuals, samples x outputs.
  Eigen::MatrixXd Residuals(const double* theta, const double* local) const;
  // The same from the rows WeightedResiduals wrote (sample after sample).
  Eigen::MatrixXd ResidualMatrix(const double* rows) const;
  // The weighted Jacobian by output and unknown, [shared | local]:
  // (*columns)[j][c][k] = w d(residual of output j at sample k)/du_c.
  using Columns = SensitivityColumns;
  bool WeightedColumns(const double* theta,
                       const double* local,
                       Columns* columns) const;
  // Simulates the sensitivities and hands every sample's rows to `rows`.
  // With `restart_interval` > 0 the simulation restarts every that many
  // samples from the measured states (Segment::measured_states, where finite;
  // the other states carry on): the start phase of output error
  // (flightid/identify/internal/output_error_core.h, GaussNewtonWithNoise).
  // With column_threads() >= 2 the sensitivities come from two half-width
  // simulations at once (SimulateRowsOnThreads), the same rows to the bit.
  bool SimulateRows(const double* theta,
                    const double* local,
                    SampleRows* rows,
                    int restart_interval = 0) const;
  // The threads SimulateRows may use for one evaluation (1: this one). For a
  // fit with fewer segments than threads, whose segments are not evaluated
  // in parallel.
  void set_column_threads(int threads) { column_threads_ = threads; }
  int column_threads() const { return column_threads_; }
  // -1, or the first sample where the simulation is not finite or leaves the
  // envelope (an output more than 10 x its measured range away from the data).
  int FirstNonFiniteSample(const double* theta,
                           const double* local,
                           bool envelope = true) const;
  // The weighted (or not) residuals from a simulation with doubles;
  // `restart_interval` as in SimulateRows.
  bool WeightedResiduals(const double* theta,
                         const double* local,
                         double* residuals,
                         bool weighted,
                         int restart_interval = 0) const;
  // True when some state of the segment is measured (restarts change the
  // simulation).
  bool HasMeasuredStates() const;
  const double* Local(double const* const* parameters) const;

 private:
  // The rows with the unknown columns [c0, c1) seeded (the residuals with
  // the chunk that starts at column 0).
  template <int N>
  bool EvaluateWithJets(const double* theta,
                        const double* local,
                        SampleRows* rows,
                        int restart_interval,
                        int c0,
                        int c1) const;
  // The model parameters, initial state and output biases of the current
  // unknowns (double).
  void Unknowns(const double* theta,
                const double* local,
                std::vector<double>* p,
                std::vector<double>* x0,
                std::vector<double>* bias) const;

  // s_j / dt of each shifted output at the shifts in theta (samples).
  std::vector<double> ShiftOffsets(const double* theta) const;

  // Simulates with doubles at the unknowns, the inputs shifted as theta says.
  template <typename Sink>
  int SimulateDoubles(const double* theta,
                      const std::vector<double>& p,
                      const std::vector<double>& x0,
                      Sink&& sink,
                      int restart_interval = 0) const;

  const SharedProblem* shared_;
  const Segment* segment_;
  SegmentLayout layout_;
  std::shared_ptr<const std::vector<double>> weights_, sample_weights_;
  int num_free_;   // shared unknowns: the free model parameters and shifts
  int num_model_;  // the free model parameters among them
  bool input_shifts_ = false, output_shifts_ = false;
  int column_threads_ = 1;
  // Per fitted output, the index of its shift in SharedProblem::shifts, or
  // -1.
  std::vector<int> output_shift_;
};

class CompressedSegmentCost : public ceres::CostFunction {
 public:
  // `cost` must outlive this. With `combine_outputs` the sums are formed for
  // the output weights of each evaluation and not kept: the form for many
  // short segments (the pieces of multiple shooting), where kept per-output
  // sums (outputs x p^2 numbers each) would be the largest part of the fit's
  // memory, and a simulation is cheap.
  explicit CompressedSegmentCost(const SegmentCost* cost,
                                 bool combine_outputs = false);

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override;

  // Forms the sums at (theta, local) unless they are there already, so that
  // the next Evaluate there only combines them; nothing for combined sums,
  // which are not kept. For OutputErrorProblem's evaluation callback, which
  // prepares every segment in parallel. False when the simulation fails.
  bool Prepare(const double* theta, const double* local) const;

  // The cost alone at (theta, local), kept for the next Evaluate there
  // without Jacobians: the evaluation callback forms every segment's in
  // parallel before Ceres evaluates a trial point (one simulation with
  // doubles each), and a point Ceres evaluates twice is simulated once.
  // False when the simulation fails.
  bool PrepareCost(const double* theta, const double* local) const;

  // Takes per-output sums formed elsewhere at (theta, local) as its own, as
  // Accumulate would have formed them: A_j (lower triangle), b_j, c_j over the
  // segment's rows with the robust sample weights and without the output
  // weights (what the Gauss-Newton schedule's linearization forms: its probe
  // hands its start point's sums to the relaxation that runs from there).
  // Nothing for combined sums.
  void AdoptSums(const double* theta,
                 const double* local,
                 std::vector<Eigen::MatrixXd> A,
                 std::vector<Eigen::VectorXd> b,
                 std::vector<double> c) const;

  // The sums depend on the robust sample weights: call after changing them.
  // (The output weights are applied when the residuals are formed: the sums
  // of a relaxation pass's start point serve the next pass too.)
  void Invalidate() const {
    sums_.at.Clear();
    cost_cache_.at.Clear();
  }

 private:
  // Per fitted output j over its rows: A_j = sum g g^T, b_j = sum g r,
  // c_j = sum r^2, with g = s * dr/du and r = s * residual (s the robust
  // sample weight), at the unknowns (theta, local). Ceres evaluates a residual
  // block from one thread at a time, so the cache needs no lock.
  struct Sums {
    EvaluationPoint at;
    std::vector<Eigen::MatrixXd> A;
    std::vector<Eigen::VectorXd> b;
    std::vector<double> c;
  };
  bool Accumulate(const double* theta, const double* local) const;
  // Whether the sums are those at (theta, local).
  bool HoldsSumsAt(const double* theta, const double* local) const;

  // |r| (the first residual of a cost-only evaluation) at (theta, local) for
  // the output weights `weights`.
  struct CostCache {
    EvaluationPoint at;
    std::vector<double> weights;
    bool ok = false;
    double norm = 0;
  };
  bool HoldsCostAt(const double* theta, const double* local) const;

  const SegmentCost* cost_;
  const bool combine_outputs_;
  mutable Sums sums_;
  mutable CostCache cost_cache_;
};
// Multiple shooting: w_i (x_end,i(theta, x0 of this piece) - x0_i(next piece)),
// on the blocks [shared parameters], [this piece's unknowns], [the next piece's
// unknowns]. Used through ceres::DynamicAutoDiffCostFunction, so the simulation
// runs with Jets.
class ContinuityFunctor {
 public:
  ContinuityFunctor(const SharedProblem* shared,
                    const Segment* piece,
                    SegmentLayout piece_layout,
                    const Segment* next,
                    SegmentLayout next_layout,
                    Eigen::VectorXd weights);

  template <typename T>
  bool operator()(T const* const* parameters, T* residuals) const {
    const SharedProblem& s = *shared_;
    const int k = static_cast<int>(s.free_parameters.size());
    const bool shared_block = k + s.shifts.size() > 0;
    const T* theta = shared_block ? parameters[0] : nullptr;
    const T* mine = parameters[shared_block ? 1 : 0];
    const T* theirs = parameters[shared_block ? 2 : 1];
    std::vector<T> p(s.parameter_values.size());
    for (size_t i = 0; i < p.size(); ++i) p[i] = T(s.parameter_values[i]);
    for (int i = 0; i < k; ++i)
      p[static_cast<size_t>(s.free_parameters[static_cast<size_t>(i)])] =
          theta[i];
    const Eigen::Index n = piece_->initial_state.size();
    std::vector<T> x0(static_cast<size_t>(n)), next0(static_cast<size_t>(n)),
        xf(static_cast<size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) {
      x0[static_cast<size_t>(i)] = T(piece_->initial_state[i]);
      next0[static_cast<size_t>(i)] = T(next_->initial_state[i]);
    }
    for (size_t q = 0; q < piece_layout_.free_states.size(); ++q)
      x0[static_cast<size_t>(piece_layout_.free_states[q])] = mine[q];
    for (size_t q = 0; q < next_layout_.free_states.size(); ++q)
      next0[static_cast<size_t>(next_layout_.free_states[q])] = theirs[q];
    std::vector<T> y(static_cast<size_t>(piece_->samples()) * s.outputs.size()),
        workspace;
    const int bad =
        s.shifts.empty()
            ? SimulateOutputs(*s.model, piece_->inputs, piece_->dt,
                              s.interpolation, p.data(), x0.data(), s.outputs,
                              workspace, y.data(), xf.data())
            : SimulateOutputs(*s.model,
                              InputsWithShifts(*piece_, s.shifts, theta + k),
                              piece_->dt, s.interpolation, p.data(), x0.data(),
                              s.outputs, workspace, y.data(), xf.data());
    if (bad >= 0) return false;
    for (Eigen::Index i = 0; i < n; ++i) {
      residuals[i] = T(weights_[i]) * (xf[static_cast<size_t>(i)] -
                                       next0[static_cast<size_t>(i)]);
    }
    return true;
  }

 private:
  const SharedProblem* shared_;
  const Segment* piece_;
  const Segment* next_;
  SegmentLayout piece_layout_, next_layout_;
  Eigen::VectorXd weights_;
};

class PriorCost : public ceres::CostFunction {
 public:
  PriorCost(int block_size, int index, double mean, double sigma);
  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override;

 private:
  int index_;
  double mean_, sigma_;
};

}  // namespace flightid
