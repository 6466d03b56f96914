// Cost functions of output-error identification
// (flightid/identify/output_error.h).
//
// SegmentCost: the residuals v_k = z_k - (y_k(theta, x0) + b) of one maneuver,
// on the parameter blocks [free model parameters] and [this segment's free
// initial states and biases]. The Jacobian is exact: the simulation runs with
// ceres::Jet<double, N>, N the smallest compiled size that holds the unknowns
// (more unknowns are taken in chunks of 32, one simulation each). WeightedCost:
// multiplies the residual of output j by 1/sqrt(R_jj), the measurement-noise
// weighting, outside the simulation functor (as COLMAP's covariance-weighted
// cost functions). PriorCost: (theta_i - mu) / sigma, a Gaussian prior on one
// parameter.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "flightid/identify/experiment.h"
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

struct SegmentLayout {
  std::vector<int> free_states;   // state indices estimated for this segment
  std::vector<int> bias_outputs;  // fitted-output indices with a bias
  int size() const {
    return static_cast<int>(free_states.size() + bias_outputs.size());
  }
};

class SegmentCost : public ceres::CostFunction {
 public:
  SegmentCost(const SharedProblem* shared,
              const Segment* segment,
              SegmentLayout layout);

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override;

  const SegmentLayout& layout() const { return layout_; }
  // Unweighted residuals, samples x outputs.
  Eigen::MatrixXd Residuals(const double* theta, const double* local) const;
  // -1, or the first sample where the simulation is not finite.
  int FirstNonFiniteSample(const double* theta, const double* local) const;

 private:
  template <int N>
  bool EvaluateWithJets(const double* theta,
                        const double* local,
                        double* residuals,
                        double** jacobians) const;
  const double* Local(double const* const* parameters) const;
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
  int num_free_;  // shared unknowns
};

class WeightedCost : public ceres::CostFunction {
 public:
  WeightedCost(const ceres::CostFunction* inner,
               std::shared_ptr<const std::vector<double>> weights,
               int outputs);
  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override;

 private:
  const ceres::CostFunction* inner_;
  std::shared_ptr<const std::vector<double>> weights_;
  int outputs_;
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
