// Models written in C++, for users who want the last factor of speed or a
// structure a model file cannot express.
//
// A model class provides, for any scalar T (double or ceres::Jet):
//
//   struct ShortPeriod {
//     template <typename T>
//     void Derivatives(const T* x, const T* u, const T* p, T* xdot) const {
//       xdot[0] = p[0] + p[1] * x[0] + (1.0 + p[2]) * x[1] + p[3] * u[0];
//       xdot[1] = p[4] + p[5] * x[0] + p[6] * x[1] + p[7] * u[0];
//     }
//     template <typename T>
//     void Outputs(const T* x, const T* u, const T* p, const T* xdot,
//                  T* y) const {
//       y[0] = x[0], y[1] = x[1];
//     }
//   };
//
// with x, u, p and y in the order of a ModelDefinition's states, inputs,
// parameters and outputs. CompiledModel(definition,
// MakeNativeDynamics(ShortPeriod{})) is then a model that simulation,
// linearization and identification use exactly like one compiled from a model
// file; the definition carries the names,
// units, start values, bounds and priors (its equations are not used). Read it
// from a model file (io::ReadModelFile) to keep one declaration of the names.
//
// The class is recorded once, when the CompiledModel is made, onto the tape
// model files compile to (internal/tape_recorder.h: Derivatives and Outputs
// run with a recording scalar), and is from then on evaluated as a model file
// is: the parameter-only instructions hoisted, Jets in SIMD packets, an
// affine model through transition matrices, and nested Jets for the filter
// error method. So the class must be a pure function of its arguments (it is
// not called again). The recording is refused, and the class evaluated
// directly with the closed set of scalars below, when it compares a value
// that depends on x, u or p (a branch, std::min, a loop until convergence)
// or calls a function the tape lacks (sinh, tanh, hypot, floor, ...);
// CompiledModel::has_tape() tells which, why_no_tape() why not. A class that
// does not compile with the recording scalar opts out with
//   static constexpr bool kRecordOnTape = false;
//
// The scalar types of direct evaluation are a closed set, the ones the library
// evaluates with: double and ceres::Jet<double, N> for N in
// FLIGHTID_NATIVE_JET_SIZES. (C++ has no virtual templates; Ceres' own cost
// functors are instantiated the same way, at their call sites.)
#pragma once

#include <ceres/jet.h>

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "flightid/models/internal/tape_recorder.h"

namespace flightid {

#define FLIGHTID_NATIVE_JET_SIZES(X) \
  X(4) X(6) X(8) X(10) X(12) X(16) X(24) X(32)
template <int N>
using NativeJet = ceres::Jet<double, N>;

// The type-erased interface: one virtual pair per scalar type.
class NativeDynamics {
 public:
  virtual ~NativeDynamics() = default;
#define FLIGHTID_NATIVE_DECLARE(T)                                        \
  virtual void Derivatives(const T* x, const T* u, const T* p, T* xdot)   \
      const = 0;                                                          \
  virtual void Outputs(const T* x, const T* u, const T* p, const T* xdot, \
                       T* y) const = 0;
#define FLIGHTID_NATIVE_DECLARE_JET(N) FLIGHTID_NATIVE_DECLARE(NativeJet<N>)
  FLIGHTID_NATIVE_DECLARE(double)
  FLIGHTID_NATIVE_JET_SIZES(FLIGHTID_NATIVE_DECLARE_JET)
#undef FLIGHTID_NATIVE_DECLARE_JET
#undef FLIGHTID_NATIVE_DECLARE
  // The class recorded onto a tape (internal::RecordModel), or nullopt with
  // the reason in *why; a NativeDynamics of its own is evaluated directly.
  virtual std::optional<internal::RecordedModel> Record(
      int /*num_states*/,
      int /*num_inputs*/,
      const std::vector<double>& /*parameters*/,
      int /*num_outputs*/,
      int /*num_bound*/,
      std::string* why) const {
    *why = "it is not a NativeAdapter";
    return std::nullopt;
  }
};

// NativeDynamics for a model class with templated Derivatives and Outputs.
template <typename Model>
class NativeAdapter final : public NativeDynamics {
 public:
  explicit NativeAdapter(Model model) : model_(std::move(model)) {}
#define FLIGHTID_NATIVE_DEFINE(T)                                       \
  void Derivatives(const T* x, const T* u, const T* p, T* xdot)         \
      const override {                                                  \
    model_.Derivatives(x, u, p, xdot);                                  \
  }                                                                     \
  void Outputs(const T* x, const T* u, const T* p, const T* xdot, T* y) \
      const override {                                                  \
    model_.Outputs(x, u, p, xdot, y);                                   \
  }
#define FLIGHTID_NATIVE_DEFINE_JET(N) FLIGHTID_NATIVE_DEFINE(NativeJet<N>)
  FLIGHTID_NATIVE_DEFINE(double)
  FLIGHTID_NATIVE_JET_SIZES(FLIGHTID_NATIVE_DEFINE_JET)
#undef FLIGHTID_NATIVE_DEFINE_JET
#undef FLIGHTID_NATIVE_DEFINE
  std::optional<internal::RecordedModel> Record(
      int num_states,
      int num_inputs,
      const std::vector<double>& parameters,
      int num_outputs,
      int num_bound,
      std::string* why) const override {
    if constexpr (internal::RecordsOnTape<Model>::value) {
      return internal::RecordModel(model_, num_states, num_inputs, parameters,
                                   num_outputs, num_bound, why);
    } else {
      *why = "the class opts out (kRecordOnTape = false)";
      return std::nullopt;
    }
  }

 private:
  Model model_;
};

// The CompiledModel of a hand-written model; `definition` gives its names,
// units and parameters (see the top of this file).
template <typename Model>
std::shared_ptr<const NativeDynamics> MakeNativeDynamics(Model model) {
  return std::make_shared<NativeAdapter<Model>>(std::move(model));
}

}  // namespace flightid
