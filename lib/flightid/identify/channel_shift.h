// Time shifts of channels as unknowns of a fit (`shift: estimate` in an
// experiment's channel map; ParameterKind::kShift).
//
// Convention, as for a fixed `shift:`: a shift s moves the samples of a
// channel s seconds later, the channel used at time t being the recorded one
// at t - s. A sensor that lags the truth by tau (recorded(t) = truth(t - tau),
// the `delay:` of flightid/simulate/maneuver_file.h) is corrected by
// s = -tau.
//
// An input's shift enters the simulation, an output's the residual:
//   u_i(t_k) = u_i,rec(t_k - s_i),    v_jk = z_j(t_k) - y_j(t_k + s_j),
// the same relation z_j(t_k - s_j) ~ y_j(t_k) on the output's side read the
// other way: the recorded input is interpolated between its samples, and for
// an output the simulated (smooth) output y_j, never the noisy measurement.
// Interpolating the measurement would average the noise of neighbouring
// samples (at half a sample the spline below keeps 0.64 of its variance),
// lower the cost between samples and draw the estimate toward half-sample
// shifts. Both are interpolated by the cubic Hermite spline of Catmull and
// Rom (tangents (y_(n+1) - y_(n-1)) / 2; Keys 1981 with a = -1/2): at
// x = n + f samples, 0 <= f < 1,
//   y(x) = y_n + f m_n + f^2 (-3 y_n - 2 m_n + 3 y_(n+1) - m_(n+1))
//          + f^3 (2 y_n + m_n - 2 y_(n+1) + m_(n+1)),
//   m_n = (y_(n+1) - y_(n-1)) / 2,
// which passes through the samples and has a continuous slope, so the cost is
// continuously differentiable in s (linear interpolation, used for a fixed
// shift, has kinks at whole samples). The position (x = o + k - s/dt for an
// input, k + s/dt for a model output) is formed in the scalar type T: with
// ceres::Jet the sensitivity dy/ds = -+(dy/dx)/dt is exact, without finite
// differences, and a simulated output's samples carry their own Jets (its
// sensitivities to every other unknown), so the product rule through the
// spline's weights gives d v / d theta too. Before the first sample and after
// the last the value is held (slope 0); the end tangents use the end sample
// itself for the missing neighbour. For an output the record is the
// simulation's: the model is held at its first sample where t_k + s falls
// before it, at its last where after.
//
// A channel is shifted within its own record: a segment's samples (or, for
// the pieces of multiple shooting, the whole segment they were cut from) are
// the source, so a shift never reaches across a gap into another recording.
// (For an output in multiple shooting the record held is the piece's
// simulation.)
#pragma once

#include <ceres/jet.h>

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace flightid {

// One estimated shift: which channel, and where it acts.
struct ChannelShift {
  std::string channel;  // the model name (an input or a fitted output)
  bool input = true;    // a model input; else a fitted output
  int index = 0;        // model input index, or fitted-output index
  double start = 0.0;   // s
  double lower = -1.0, upper = 1.0;  // s
  int line = 0;                      // of the channel in the experiment file
  // "shift_<channel>", the parameter's name.
  std::string Name() const { return "shift_" + channel; }
};

// The unshifted samples of an estimated-shift channel over the record a
// segment belongs to, and where the segment's first sample lies in it.
struct ShiftSource {
  std::shared_ptr<const Eigen::VectorXd> samples;
  int offset = 0;
};

namespace internal {
inline double Floor(double x) { return std::floor(x); }
template <typename S, int N>
inline double Floor(const ceres::Jet<S, N>& x) {
  return std::floor(x.a);
}
}  // namespace internal

// The record y(i), i = 0 .. n - 1 (a callable: double samples, or Jets of a
// simulated output carrying their own sensitivities), at sample position
// `position` (fractional samples from its first), by the Catmull-Rom spline
// above, held at the ends. R: the result type (T, or the Jet of the samples).
template <typename R, typename SampleAt, typename T>
R CatmullRomOf(const SampleAt& y, int n, const T& position) {
  using S = std::decay_t<decltype(y(0))>;
  if (n == 1) return R(y(0));
  const double x0 = internal::Floor(position);
  if (x0 < 0.0) return R(y(0));
  if (x0 >= n - 1) return R(y(n - 1));
  const int i = static_cast<int>(x0);
  const T f = position - x0;
  const S ym = y(i > 0 ? i - 1 : 0), y0 = y(i), y1 = y(i + 1),
          y2 = y(i + 2 < n ? i + 2 : n - 1);
  const S m0 = 0.5 * (y1 - ym), m1 = 0.5 * (y2 - y0);
  const S c2 = -3.0 * y0 - 2.0 * m0 + 3.0 * y1 - m1;
  const S c3 = 2.0 * y0 + m0 - 2.0 * y1 + m1;
  return y0 + f * (m0 + f * (c2 + f * c3));
}

// The record y (n samples) at `position`, as CatmullRomOf.
template <typename T>
T CatmullRom(const double* y, int n, const T& position) {
  return CatmullRomOf<T>([y](int i) { return y[i]; }, n, position);
}

// Sample k of a segment shifted by s (T: double or a Jet carrying ds).
template <typename T>
T ShiftedSample(const ShiftSource& source, int k, double dt, const T& shift) {
  const Eigen::VectorXd& y = *source.samples;
  return CatmullRom(y.data(), static_cast<int>(y.size()),
                    T(static_cast<double>(source.offset + k)) - shift / dt);
}

// A segment's inputs with the shifts of some applied, read lazily (no copy
// of the history; a Jet matrix of a long record would be large): the input
// history type of the simulation (flightid/simulate/model_simulation.h).
template <typename T>
class ShiftedInputs {
 public:
  using Scalar = T;
  // sources[i] and shifts[i]: input i's source and shift, or null (input i
  // is read from `inputs` as it is).
  ShiftedInputs(const Eigen::MatrixXd& inputs,
                double dt,
                std::vector<const ShiftSource*> sources,
                std::vector<T> shifts)
      : inputs_(inputs),
        dt_(dt),
        sources_(std::move(sources)),
        shifts_(std::move(shifts)) {}

  Eigen::Index rows() const { return inputs_.rows(); }
  T operator()(Eigen::Index k, int i) const {
    const ShiftSource* source = sources_[static_cast<size_t>(i)];
    if (source == nullptr) return T(inputs_(k, i));
    return ShiftedSample(*source, static_cast<int>(k), dt_,
                         shifts_[static_cast<size_t>(i)]);
  }

 private:
  const Eigen::MatrixXd& inputs_;
  double dt_;
  std::vector<const ShiftSource*> sources_;
  std::vector<T> shifts_;
};

}  // namespace flightid
