// Cost functions of output-error identification
// (flightid/identify/output_error.h).
//
// SegmentCost: the residuals v_k = z_k - (y_k(theta, x0) + b) of one maneuver,
// on the parameter blocks [free model parameters] and [this segment's free
// initial states and biases]. The Jacobian is exact: the simulation runs with
// ceres::Jet<double, N>, N the smallest compiled size that holds the unknowns
// (more unknowns are taken in chunks of 32, one simulation each). With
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

#include "flightid/identify/experiment.h"
#include "flightid/identify/parameter_layout.h"
#include "flightid/simulate/model_simulation.h"

namespace flightid {

struct SharedProblem {
  const CompiledModel* model = nullptr;
  std::vector<int> outputs;          // model output index per fitted output
  std::vector<int> free_parameters;  // model parameter index per shared unknown
  std::vector<double>
      parameter_values;  // all model parameters (fixed ones are used as is)
  InputInterpolation interpolation = InputInterpolation::kLinear;
};

// Receives the simulated rows of one sample k: the ny unweighted residuals
// (first chunk only, else null) and d(residual)/d(unknown) for the unknown
// columns [c0, c1), row-major ny x (c1 - c0).
class SampleRows {
 public:
  virtual ~SampleRows() = default;
  virtual void Sample(int k,
                      int c0,
                      int c1,
                      const double* residuals,
                      const double* derivatives) = 0;
};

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
  // The factor of residual row k * ny + j: w_j times the row's robust weight.
  double RowWeight(int row, bool weighted) const;
  double SampleWeight(int row) const {
    return sample_weights_ ? (*sample_weights_)[static_cast<size_t>(row)] : 1.0;
  }
  double OutputWeight(int j) const {
    return weights_ ? (*weights_)[static_cast<size_t>(j)] : 1.0;
  }
  // Unweighted residuals, samples x outputs.
  Eigen::MatrixXd Residuals(const double* theta, const double* local) const;
  // The weighted residuals (num_residuals()) and their Jacobian on all the
  // unknowns, [shared | local], row-major num_residuals() x num_unknowns().
  bool WeightedJacobian(const double* theta,
                        const double* local,
                        double* residuals,
                        double* jacobian) const;
  // The weighted Jacobian by output and unknown, [shared | local]:
  // (*columns)[j][c][k] = w d(residual of output j at sample k)/du_c.
  using Columns = std::vector<std::vector<std::vector<double>>>;
  bool WeightedColumns(const double* theta,
                       const double* local,
                       Columns* columns) const;
  // Simulates the sensitivities and hands every sample's rows to `rows`.
  // With `restart_interval` > 0 the simulation restarts every that many
  // samples from the measured states (Segment::measured_states, where finite;
  // the other states carry on): the start phase of output error
  // (flightid/identify/internal/output_error_core.h, GaussNewtonWithNoise).
  bool SimulateRows(const double* theta,
                    const double* local,
                    SampleRows* rows,
                    int restart_interval = 0) const;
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
  template <int N>
  bool EvaluateWithJets(const double* theta,
                        const double* local,
                        SampleRows* rows,
                        int restart_interval) const;
  // The model parameters, initial state and output biases of the current
  // unknowns (double).
  void Unknowns(const double* theta,
                const double* local,
                std::vector<double>* p,
                std::vector<double>* x0,
                std::vector<double>* bias) const;

  const SharedProblem* shared_;
  const Segment* segment_;
  SegmentLayout layout_;
  std::shared_ptr<const std::vector<double>> weights_, sample_weights_;
  int num_free_;  // shared unknowns
};

// Accumulates, per fitted output j over the segment's rows, A_j = sum g g^T
// (lower triangle), b_j = sum g r and c_j = sum r^2, with g = s dr/du and
// r = s * residual (s the robust sample weight, 1 without), for every unknown
// of the segment. The rows are gathered in blocks of kBlock samples and added
// to A_j with one rank-k update (a BLAS-3 product instead of one outer
// product per row); call Flush() after the simulation.
class OutputNormalSums : public SampleRows {
 public:
  static constexpr int kBlock = 64;
  OutputNormalSums(const SegmentCost& cost,
                   std::vector<Eigen::MatrixXd>* A,
                   std::vector<Eigen::VectorXd>* b,
                   std::vector<double>* c);
  void Sample(int k,
              int c0,
              int c1,
              const double* residuals,
              const double* derivatives) override;
  void Flush();

 private:
  const SegmentCost& cost_;
  const int ny_, p_;
  std::vector<Eigen::MatrixXd>& A_;
  std::vector<Eigen::VectorXd>& b_;
  std::vector<double>& c_;
  std::vector<Eigen::MatrixXd> G_;  // p x kBlock per output
  std::vector<Eigen::VectorXd> r_;
  int filled_ = 0, block_ = kBlock;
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

  // The sums depend on the robust sample weights: call after changing them.
  // (The output weights are applied when the residuals are formed: the sums
  // of a relaxation pass's start point serve the next pass too.)
  void Invalidate() const { sums_.valid = false; }

 private:
  // Per fitted output j over its rows: A_j = sum g g^T, b_j = sum g r,
  // c_j = sum r^2, with g = s * dr/du and r = s * residual (s the robust
  // sample weight), at the unknowns (theta, local). Ceres evaluates a residual
  // block from one thread at a time, so the cache needs no lock.
  struct Sums {
    bool valid = false;
    std::vector<double> theta, local;
    std::vector<Eigen::MatrixXd> A;
    std::vector<Eigen::VectorXd> b;
    std::vector<double> c;
  };
  bool Accumulate(const double* theta, const double* local) const;

  const SegmentCost* cost_;
  const bool combine_outputs_;
  mutable Sums sums_;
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
    const T* theta = k > 0 ? parameters[0] : nullptr;
    const T* mine = parameters[k > 0 ? 1 : 0];
    const T* theirs = parameters[k > 0 ? 2 : 1];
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
    if (SimulateOutputs(*s.model, piece_->inputs, piece_->dt, s.interpolation,
                        p.data(), x0.data(), s.outputs, workspace, y.data(),
                        xf.data()) >= 0) {
      return false;
    }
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
