// The nonlinear longitudinal point-mass model file
// (datasets/models/longitudinal_point_mass.yaml) written as a C++ model class
// (flightid/models/native_model.h): the same equations, term for term, with
// the file's constants in SI. Use it with the file's definition for the names,
// units and parameters:
//   CompiledModel(io::ReadModelFile(".../longitudinal_point_mass.yaml"),
//                 MakeNativeDynamics(flightid::examples::LongitudinalPointMass{}))
// x = [V, alpha, theta, q], u = [de, FE], p = [CD0, CDV, CDa, CL0, CLV, CLa,
// Cm0, CmV, Cma, Cmq, Cmde], y = [V, alpha, theta, q, qdot, ax, az].
#pragma once

#include <cmath>

namespace flightid::examples {

struct LongitudinalPointMass {
  double m = 7472.0, Iy = 49000.0, S = 30.48, cbar = 2.29, rho = 0.81935,
         V0 = 104.67, g = 9.80665, sigmaT = 3.0 * (M_PI / 180.0);

  // qbar and the coefficients CD, CL, Cm (the file's definitions).
  template <typename T>
  void Coefficients(const T* x, const T* u, const T* p, T* c) const {
    const T &V = x[0], &alpha = x[1], &q = x[3], &de = u[0];
    c[0] = 0.5 * rho * (V * V);
    c[1] = p[0] + p[1] * V / V0 + p[2] * alpha;
    c[2] = p[3] + p[4] * V / V0 + p[5] * alpha;
    c[3] = p[6] + p[7] * V / V0 + p[8] * alpha + p[9] * q * cbar / (2 * V0) +
           p[10] * de;
  }
  template <typename T>
  void Derivatives(const T* x, const T* u, const T* p, T* xdot) const {
    using std::cos, std::sin;
    T c[4];
    Coefficients(x, u, p, c);
    const T &qbar = c[0], &CD = c[1], &CL = c[2], &Cm = c[3];
    const T &V = x[0], &alpha = x[1], &theta = x[2], &q = x[3], &FE = u[1];
    const T gamma = theta - alpha;
    xdot[0] =
        -qbar * S * CD / m + FE * cos(alpha + sigmaT) / m - g * sin(gamma);
    xdot[1] = -qbar * S * CL / (m * V) + q + g * cos(gamma) / V -
              FE * sin(alpha + sigmaT) / (m * V);
    xdot[2] = q;
    xdot[3] = qbar * S * cbar * Cm / Iy;
  }
  template <typename T>
  void Outputs(const T* x, const T* u, const T* p, const T* xdot, T* y) const {
    using std::cos, std::sin;
    T c[4];
    Coefficients(x, u, p, c);
    const T &qbar = c[0], &CD = c[1], &CL = c[2], &alpha = x[1], &FE = u[1];
    for (int i = 0; i < 4; ++i) y[i] = x[i];
    y[4] = xdot[3];
    y[5] = (qbar * S * (CL * sin(alpha) - CD * cos(alpha)) +
            FE * std::cos(sigmaT)) /
           m;
    y[6] = (-qbar * S * (CL * cos(alpha) + CD * sin(alpha)) -
            FE * std::sin(sigmaT)) /
           m;
  }
};

}  // namespace flightid::examples
