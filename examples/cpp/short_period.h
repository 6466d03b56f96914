// The short-period model file with bias terms
// (datasets/models/short_period_bias.yaml) written as a C++ model class
// (flightid/models/native_model.h): x = [alpha, q], u = [de],
// p = [Z0, Za, Zq, Zde, M0, Ma, Mq, Mde], y = [alpha, q].
#pragma once

namespace flightid::examples {

struct ShortPeriod {
  template <typename T>
  void Derivatives(const T* x, const T* u, const T* p, T* xdot) const {
    xdot[0] = p[0] + p[1] * x[0] + (1.0 + p[2]) * x[1] + p[3] * u[0];
    xdot[1] = p[4] + p[5] * x[0] + p[6] * x[1] + p[7] * u[0];
  }
  template <typename T>
  void Outputs(const T* x, const T*, const T*, const T*, T* y) const {
    y[0] = x[0];
    y[1] = x[1];
  }
};

}  // namespace flightid::examples
