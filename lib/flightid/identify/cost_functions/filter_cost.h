// Cost functions of the filter-error method (flightid/identify/filter_error.h).
//
// FilterSegmentCost: the whitened innovations r_k = L nu_k of one maneuver,
// nu_k = z_k - (y_pred,k + b), on the parameter blocks [free model parameters
// | free process-noise terms | free ln R_j] and [this segment's free initial
// states and biases]. The weighting L is either
//   - held fixed (SetWhitening: L^T L = B^-1, B the innovation covariance of
//     the last relaxation), so the cost 1/2 sum_k nu_k^T B^-1 nu_k is a
//     least-squares problem for Ceres; or
//   - with FilterShared::concentrated, that of the evaluation's own filter,
//     L = (det B)^(1/(2 ny)) chol(B)^-1 with B = C P C^T + R a function of
//     the unknowns (Jets through the Riccati solution and the Cholesky
//     factor): sum_k |r_k|^2 = (det B)^(1/ny) sum_k nu_k^T B^-1 nu_k is the
//     negative log-likelihood with the common scale of F^2 and R
//     concentrated out (flightid/identify/filter_error.h).
//
// The filter (Jategaonkar 2015, sec. 5.3; Maine & Iliff, NASA TP-1563, 1980)
// runs at the sample step:
//   prediction   x_pred,k+1 = one RK4 step from x_hat,k with u_k, u_k+1
//                (flightid/simulate/model_simulation.h: for an affine model
//                the transition matrices Phi, P, Q, g of the simulation, else
//                RK4 over the model tape)
//   output       y_pred,k = h(x_pred,k, u_k)
//   correction   x_hat,k = x_pred,k + K nu_k
// with x_pred,0 the segment's initial state. The gain is that of the
// steady-state filter of the model linearized at the segment's initial state
// and mean input (exact for an affine model): A = df/dx, C = dh/dx (autodiff;
// nested Jets for a nonlinear model, so the Jacobian includes dA/dtheta),
// Phi = the RK4 transition of x' = A x (its Taylor polynomial of order 4), the
// one-step process-noise covariance by Simpson's rule
//   Q = h/6 (Phi Qc Phi^T + 4 Phi_h/2 Qc Phi_h/2^T + Qc),
//   Qc = sum_t q_t b_t b_t^T, q_t = F_t^2 (FilterShared),
// b_t the unit vector of a state with process noise or the column df/du_j
// of an input with noise (FilterShared),
// and P, K, B from the discrete Riccati equation
// (flightid/identify/internal/riccati.h) with the measurement-noise covariance
// R = diag(R_j) (fixed between relaxations, or partly estimated as ln R_j).
// States the fitted outputs do not depend on (in the linearization, directly or
// through other states: e.g. the position of a 6-DOF model) are left out of the
// Riccati equation and keep a zero gain. With F = 0 the gain is 0 and the
// filter is the output-error simulation.
//
// Every quantity, the gain included, is computed with ceres::Jet when the
// Jacobian is asked for: the sensitivities of the innovations are exact
// (chunks of at most 32 unknowns, one filter run each).
//
// CompressedFilterCost: the same term in square-root information form
// (segment_cost.h: p + 1 residuals [R^-T J^T r ; |r_perp|] with Jacobian
// [R ; 0], R^T R = J^T J), accumulated while the sensitivities are computed.
// With the concentrated weighting R^T R = J^T J + the expected curvature of
// the weighting that J^T J lacks (filter_cost.cc, AddWeightingCurvature): the
// gradient J^T r and the cost are those of the term, so the optimum is too;
// only the steps change (Gauss-Newton's are twice Newton's in the directions
// that change B, and the iterates zigzag).
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "flightid/identify/cost_functions/segment_cost.h"
#include "flightid/identify/experiment.h"
#include "flightid/identify/parameter_layout.h"

namespace flightid {

// What the segments of a filter-error fit share.
struct FilterShared : SharedModel {
  // The process-noise terms. Term t enters the state noise_states[t]
  // (x_i' = f_i + F_t w_t, F_t in (state unit)/sqrt(s)), or, when that is -1,
  // the input noise_inputs[t] (u_j + F_t w_t: x' = f + (df/du_j) F_t w_t,
  // F_t in (input unit) sqrt(s); a gust input that the data hold at zero).
  // Their intensities q_t = F_t^2 (the fixed ones are used as is), and the
  // term of each free one (those follow the free model parameters in the
  // shared block, as q_t >= 0). The likelihood is smooth in q, linear in it
  // through Qc = sum_t q_t b_t b_t^T, also at q_t = 0; in F it is flat at
  // F_t = 0 (its gradient and its Jacobian column vanish there), so a step
  // projected onto the bound F_t = 0 could never leave it again, even where
  // the cost falls as F_t grows: a saddle taken for the optimum.
  std::vector<int> noise_states;
  std::vector<int> noise_inputs;
  std::vector<double> noise_intensities;
  std::vector<int> free_noise;
  // R, the measurement-noise variance per fitted output (SI^2); the outputs
  // in free_measurement_noise take theirs from the shared block instead, as
  // ln R_j after the free F.
  Eigen::VectorXd measurement_variance;
  std::vector<int> free_measurement_noise;
  // The weighting of the concentrated likelihood (above) instead of the
  // fixed whitening.
  bool concentrated = false;

  int num_shared() const {
    return static_cast<int>(free_parameters.size() + free_noise.size() +
                            free_measurement_noise.size());
  }
};

// The filter of one evaluation (values).
struct FilterDiagnostics {
  Eigen::MatrixXd gain;                   // K, states x outputs
  Eigen::MatrixXd state_covariance;       // P of the prediction, states^2
  Eigen::MatrixXd output_covariance;      // C P C^T
  Eigen::MatrixXd innovation_covariance;  // B = C P C^T + R
  // The distribution column of each process-noise term (states x terms): a
  // unit vector, or df/du_j.
  Eigen::MatrixXd noise_columns;
  std::vector<int> filtered_states;  // the states in the Riccati equation
  int riccati_iterations = 0;
};

// The innovation covariance of an evaluation and its derivatives.
struct InnovationCovariance {
  Eigen::MatrixXd B;            // ny x ny
  Eigen::MatrixXd derivatives;  // ny^2 x unknowns, column c = vec(dB/du_c)
};

class FilterSegmentCost : public ceres::CostFunction {
 public:
  FilterSegmentCost(const FilterShared* shared,
                    const Segment* segment,
                    SegmentLayout layout);

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override;

  // The weighting L (outputs x outputs, lower triangular): r = L nu.
  void SetWhitening(const Eigen::MatrixXd& whitening) {
    whitening_ = whitening;
  }
  const Eigen::MatrixXd& whitening() const { return whitening_; }
  const SegmentLayout& layout() const { return layout_; }
  const Segment& segment() const { return *segment_; }
  int num_shared() const { return shared_->num_shared(); }
  int num_unknowns() const { return num_shared() + layout_.size(); }
  int num_outputs() const { return static_cast<int>(shared_->outputs.size()); }
  bool concentrated() const { return shared_->concentrated; }
  const double* Local(double const* const* parameters) const;

  // The unweighted innovations (samples x outputs) from a run with doubles,
  // and the filter's covariances and gain; false when the filter fails (the
  // Riccati equation has no solution, or a state or output is not finite).
  // `predicted_states`, when given, receives x_pred (samples x states).
  bool Innovations(const double* shared,
                   const double* local,
                   Eigen::MatrixXd* innovations,
                   FilterDiagnostics* diagnostics = nullptr,
                   Eigen::MatrixXd* predicted_states = nullptr) const;
  // The filter's covariances and gain alone (no run over the samples); false
  // when the Riccati equation has no stabilizing solution.
  bool SteadyState(const double* shared,
                   const double* local,
                   FilterDiagnostics* diagnostics) const;
  // The whitened innovations (num_residuals()) from a run with doubles.
  bool WhitenedResiduals(const double* shared,
                         const double* local,
                         double* residuals) const;
  // The whitened innovations' Jacobian by row: each sample's rows to `rows`
  // (residuals with the first chunk of columns only), as SegmentCost does,
  // on column_threads() threads as SegmentCost::SimulateRows.
  // `covariance`, when given, receives the innovation covariance B (ny x ny)
  // and its derivative by every unknown (ny^2 x unknowns, column-major B).
  bool SimulateRows(const double* shared,
                    const double* local,
                    SampleRows* rows,
                    InnovationCovariance* covariance = nullptr) const;
  void set_column_threads(int threads) { column_threads_ = threads; }
  // The whitened Jacobian by output and unknown, [shared | local]:
  // (*columns)[j][c][k] = d r_j,k / du_c.
  bool WhitenedColumns(const double* shared,
                       const double* local,
                       SegmentCost::Columns* columns) const;

 private:
  // The rows with the unknown columns [c0, c1) seeded.
  template <int N>
  bool EvaluateWithJets(const double* shared,
                        const double* local,
                        SampleRows* rows,
                        int c0,
                        int c1,
                        InnovationCovariance* covariance) const;

  const FilterShared* shared_;
  const Segment* segment_;
  SegmentLayout layout_;
  Eigen::MatrixXd whitening_;
  Eigen::VectorXd mean_input_;  // the linearization's input
  int column_threads_ = 1;
};

class CompressedFilterCost : public ceres::CostFunction {
 public:
  // `cost` must outlive this.
  explicit CompressedFilterCost(const FilterSegmentCost* cost);

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override;

  // The sums depend on the weighting and on R: call after changing either.
  void Invalidate() const {
    sums_.at.Clear();
    last_cost_.at.Clear();
  }

 private:
  // A = sum g g^T, b = sum g r, c = sum r^2 over the whitened rows at
  // (shared, local). Ceres evaluates a residual block from one thread at a
  // time, so the cache needs no lock.
  struct Sums {
    EvaluationPoint at;
    std::vector<Eigen::MatrixXd> A;  // one group (NormalSums)
    std::vector<Eigen::VectorXd> b;
    std::vector<double> c;
  };
  bool Accumulate(const double* shared, const double* local) const;

  // The last cost-only evaluation: Ceres' projected line search evaluates
  // the cost at the full step, and the trust-region step evaluates it there
  // again when the line search keeps it.
  struct Cost {
    EvaluationPoint at;
    double norm = 0;
  };

  const FilterSegmentCost* cost_;
  mutable Sums sums_;
  mutable Cost last_cost_;
};

}  // namespace flightid
