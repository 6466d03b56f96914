#include "flightid/frequency/transfer_function.h"

#include "flightid/core/error.h"

namespace flightid {

std::string ToString(StateSpaceMatrix matrix) {
  switch (matrix) {
    case StateSpaceMatrix::kA:
      return "A";
    case StateSpaceMatrix::kB:
      return "B";
    case StateSpaceMatrix::kC:
      return "C";
    case StateSpaceMatrix::kD:
      return "D";
  }
  return "A";
}

bool ParameterizedStateSpace::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "parameterized model: " + m;
    return false;
  };
  std::string inner;
  if (!nominal.IsConsistent(&inner)) return fail(inner);
  std::vector<bool> used(parameter_names.size(), false);
  for (const ParameterEntry& e : entries) {
    const Eigen::MatrixXd& M = e.matrix == StateSpaceMatrix::kA   ? nominal.A
                               : e.matrix == StateSpaceMatrix::kB ? nominal.B
                               : e.matrix == StateSpaceMatrix::kC ? nominal.C
                                                                  : nominal.D;
    if (e.row < 0 || e.row >= M.rows() || e.column < 0 || e.column >= M.cols())
      return fail("entry " + ToString(e.matrix) + "(" + std::to_string(e.row) +
                  ", " + std::to_string(e.column) + ") is outside the " +
                  std::to_string(M.rows()) + " x " + std::to_string(M.cols()) +
                  " matrix");
    if (e.parameter < 0 || e.parameter >= num_parameters())
      return fail("entry " + ToString(e.matrix) + "(" + std::to_string(e.row) +
                  ", " + std::to_string(e.column) + ") names parameter " +
                  std::to_string(e.parameter) + " of " +
                  std::to_string(num_parameters()));
    used[static_cast<size_t>(e.parameter)] = true;
  }
  for (size_t p = 0; p < used.size(); ++p)
    if (!used[p])
      return fail("parameter " + parameter_names[p] + " enters no entry");
  return true;
}

StateSpaceModel ParameterizedStateSpace::At(
    const Eigen::VectorXd& theta) const {
  StateSpaceModel m = nominal;
  Matrices<double>(theta.data(), &m.A, &m.B, &m.C, &m.D);
  return m;
}

Eigen::MatrixXcd FrequencyResponse(const StateSpaceModel& model, double w) {
  Eigen::MatrixXd re, im;
  if (!TransferFunctionAt<double>(model.A, model.B, model.C, model.D, w, &re,
                                  &im))
    throw NumericalError("frequency response: j w I - A is singular at w = " +
                         FormatNumber("%.6g", w) + " rad/s");
  Eigen::MatrixXcd G(re.rows(), re.cols());
  G.real() = re;
  G.imag() = im;
  return G;
}

std::pair<Eigen::VectorXd, Eigen::VectorXd> BodeMagnitudeDbAndPhaseDeg(
    const Eigen::VectorXcd& H) {
  Eigen::VectorXd mag(H.size()), phase(H.size());
  for (Eigen::Index k = 0; k < H.size(); ++k) {
    mag[k] = 20.0 * std::log10(std::abs(H[k]));
    phase[k] = std::arg(H[k]) * 180.0 / M_PI;
    if (k > 0) {
      while (phase[k] - phase[k - 1] > 180.0) phase[k] -= 360.0;
      while (phase[k] - phase[k - 1] < -180.0) phase[k] += 360.0;
    }
  }
  return {mag, phase};
}

Eigen::VectorXd AlignPhaseDeg(const Eigen::VectorXd& reference,
                              Eigen::VectorXd curve) {
  for (Eigen::Index m = 0; m < curve.size() && m < reference.size(); ++m) {
    if (std::isfinite(reference[m]) && std::isfinite(curve[m])) {
      curve.array() -= 360.0 * std::round((curve[m] - reference[m]) / 360.0);
      break;
    }
  }
  return curve;
}

}  // namespace flightid
