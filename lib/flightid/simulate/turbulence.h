// Atmospheric turbulence: the Dryden model of MIL-F-8785C (1980), sec. 3.7.2,
// frozen in space and flown through at the mean airspeed V (Taylor's
// hypothesis), so the spatial spectra become temporal ones with w = V Omega.
// The one-sided spectra per rad/s, and the forming filters H(s) with
// |H(jw)|^2 = Phi(w):
//   u: Phi = su^2 (2 Lu / pi V) / (1 + (Lu w / V)^2)
//      H = su sqrt(2 Lu / pi V) / (1 + (Lu/V) s)
//   v: Phi = sv^2 (Lv / pi V) (1 + 3 (Lv w / V)^2) / (1 + (Lv w / V)^2)^2
//      H = sv sqrt(Lv / pi V) (1 + sqrt(3) (Lv/V) s) / (1 + (Lv/V) s)^2
//   w: as v with sw, Lw
//   p: Phi = sw^2 / (V Lw) 0.8 (pi Lw / 4b)^(1/3) / (1 + (4 b w / pi V)^2)
//   q: H = (s/V) / (1 + (4b/pi V) s) x H_w   (q_g = dw_g/dx)
//   r: H = -(s/V) / (1 + (3b/pi V) s) x H_v  (r_g = -dv_g/dx)
// Each integrates to its variance: int_0^inf Phi dw = s^2 for u, v and w.
// The filters are driven by independent white noises of intensity pi (so that
// the one-sided spectrum of the output is |H|^2) and discretized exactly at
// the sample step (Van Loan, "Computing integrals involving the matrix
// exponential", IEEE TAC 23, 1978); the first sample is drawn from the
// stationary distribution, so the history is stationary from t = 0.
//
// Low-altitude intensities and scale lengths (MIL-F-8785C 3.7.2.3, h < 1000
// ft, h and L in ft): Lw = h, Lu = Lv = h / (0.177 + 0.000823 h)^1.2,
// sw = 0.1 W20, su = sv = sw / (0.177 + 0.000823 h)^0.4, with the wind speed
// at 20 ft W20 = 15, 30, 45 kt for light, moderate and severe turbulence.
#pragma once

#include <Eigen/Core>
#include <string>

namespace flightid {

struct DrydenTurbulence {
  double airspeed = 0.0;                            // V, m/s
  double sigma_u = 0, sigma_v = 0, sigma_w = 0;     // m/s
  double length_u = 0, length_v = 0, length_w = 0;  // m
  double span = 0.0;  // b, m; the rotary gusts p, q, r only when > 0
  // Empty, or why the values cannot define a turbulence field.
  std::string Problem() const;
};

// The low-altitude model (h in m above ground, 10 ft = 3.048 m <= h < 1000 ft
// = 304.8 m)
// for intensity "light", "moderate" or "severe". Throws InputError otherwise.
DrydenTurbulence DrydenLowAltitude(const std::string& intensity,
                                   double altitude,
                                   double airspeed,
                                   double span);

// The forming filters as one linear system x' = A x + B eta, y = C x, with
// eta white of intensity pi per component; y = (u, v, w) in m/s and
// (p, q, r) in rad/s (zero rows when span = 0).
struct DrydenFilter {
  Eigen::MatrixXd A, B, C;
};
DrydenFilter MakeDrydenFilter(const DrydenTurbulence& turbulence);

// The stationary covariance of the filter state: A P + P A' + pi B B' = 0.
Eigen::MatrixXd StationaryCovariance(const DrydenFilter& filter);

// A gust history: samples x 6 (u_g, v_g, w_g m/s; p_g, q_g, r_g rad/s) at
// t = 0, dt, ...; the same seed gives the same history.
Eigen::MatrixXd SimulateDryden(const DrydenTurbulence& turbulence,
                               double dt,
                               int samples,
                               unsigned long long seed);

}  // namespace flightid
