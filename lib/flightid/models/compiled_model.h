// A model definition (flightid/core/model_definition.h) compiled onto one
// expression tape, in two sections: the dynamics (the definitions the state
// equations need, then x' = f(x, u, p)) and the outputs (the remaining
// definitions, then y = h(x, u, p, x')). The simulation runs the dynamics
// section at every Runge-Kutta stage and the whole tape once per sample.
//
// Slot layout of the workspace: [states | inputs | parameters | constants |
// temporaries]. Outputs may use "<state>_dot" (the state derivative);
// definitions are evaluated in dependency order, whatever their order in the
// file.
//
// Compilation checks (each an InputError naming file, line and column): unknown
// symbol (with the closest known name), duplicate name, a state without
// equation, an equation for a name that is not a state, circular definitions
// (the cycle is printed), a name that is a function.
#pragma once

#include <string>
#include <vector>

#include "flightid/core/expression.h"
#include "flightid/core/model_definition.h"
#include "flightid/models/internal/jet_tape.h"
#include "flightid/models/native_model.h"

namespace flightid {

class CompiledModel {
 public:
  explicit CompiledModel(ModelDefinition definition);
  // A hand-written model (flightid/models/native_model.h) with the names,
  // units and parameters of `definition`; its equations are not used.
  CompiledModel(ModelDefinition definition,
                std::shared_ptr<const NativeDynamics> native);

  const ModelDefinition& definition() const { return definition_; }
  int num_states() const { return static_cast<int>(definition_.states.size()); }
  int num_inputs() const { return static_cast<int>(definition_.inputs.size()); }
  int num_parameters() const {
    return static_cast<int>(definition_.parameters.size());
  }
  int num_outputs() const {
    return static_cast<int>(definition_.outputs.size());
  }
  int workspace_size() const { return tape_.num_slots + affine_block_size(); }
  size_t num_instructions() const { return tape_.code.size(); }
  const Tape& tape() const { return tape_; }

  int FindState(const std::string& name) const;
  int FindInput(const std::string& name) const;
  int FindParameter(const std::string& name) const;
  int FindOutput(const std::string& name) const;

  // Loads the constants; call once per workspace before evaluating.
  template <typename T>
  void InitializeWorkspace(T* workspace) const {
    for (int i = 0; i < static_cast<int>(definition_.constants.size()); ++i) {
      workspace[constant_base_ + i] = T(definition_.constants[i].value);
    }
    LoadConstants(tape_, workspace);
  }

  // Evaluation for one parameter set, as the simulation does it: bind the
  // parameters once (this also runs the loop-invariant instructions, those
  // depending on parameters and constants only), then evaluate at each
  // (x, u). The input scalar U may be double while T is a Jet.
  // For an affine model, binding also forms x' = c + A x + B u and
  // y = e + C x + D u from the tape (1 + n + m evaluations), and
  // BoundDerivatives is then that small matrix product.
  template <typename T>
  void BindParameters(const T* p, T* workspace) const {
    BindParameterSlots(p, workspace);
    if (affine_ && !native_) FormAffineBlock(workspace);
  }
  template <typename T, typename U>
  void BoundDerivatives(const T* x, const U* u, T* workspace, T* xdot) const {
    if (affine_shape_ >= 0) {
      // The states take slots [0, n) and the inputs [n, n + m).
      AffineProduct(affine_shape_, input_base_, parameter_base_ - input_base_,
                    workspace + tape_.num_slots, x, u, xdot);
      return;
    }
    TapeDerivatives(x, u, workspace, xdot);
  }
  // The outputs; the state derivatives are then available (ReadDerivatives).
  template <typename T, typename U>
  void BoundOutputs(const T* x, const U* u, T* workspace, T* y) const {
    BindStatesAndInputs(x, u, workspace);
    if (native_) {
      T* w = workspace;
      T* xdot = w + derivative_slots_.front();
      native_->Derivatives(w, w + input_base_, w + parameter_base_, xdot);
      native_->Outputs(w, w + input_base_, w + parameter_base_, xdot,
                       w + output_slots_.front());
    } else {
      EvaluateRange(tape_, prologue_end_, tape_.code.size(), workspace);
    }
    for (int i = 0; i < num_outputs(); ++i) y[i] = workspace[output_slots_[i]];
  }

  // One-shot evaluation (binds everything each call, evaluates the tape).
  template <typename T>
  void Derivatives(
      const T* x, const T* u, const T* p, T* workspace, T* xdot) const {
    BindParameterSlots(p, workspace);
    TapeDerivatives(x, u, workspace, xdot);
  }

  // The state derivatives of the last Outputs() call on this workspace.
  template <typename T>
  void ReadDerivatives(const T* workspace, T* xdot) const {
    for (int i = 0; i < num_states(); ++i)
      xdot[i] = workspace[derivative_slots_[i]];
  }

  // Evaluates the whole tape: the outputs, and the state derivatives
  // (ReadDerivatives).
  template <typename T>
  void Outputs(const T* x, const T* u, const T* p, T* workspace, T* y) const {
    BindParameterSlots(p, workspace);
    BoundOutputs(x, u, workspace, y);
  }

  // The outputs and state derivatives from the tape alone, binding
  // everything: for any scalar type, nested Jets included (second
  // derivatives: the filter-error method differentiates the linearization
  // A = df/dx with respect to the parameters). Model files only: a C++ model
  // (is_native()) has no tape and instantiates a closed set of scalars.
  template <typename T, typename U>
  void TapeOutputs(
      const T* x, const U* u, const T* p, T* workspace, T* y, T* xdot) const {
    for (int i = 0; i < num_parameters(); ++i)
      workspace[parameter_base_ + i] = p[i];
    BindStatesAndInputs(x, u, workspace);
    EvaluateRange(tape_, 0, tape_.code.size(), workspace);
    for (int i = 0; i < num_outputs(); ++i) y[i] = workspace[output_slots_[i]];
    ReadDerivatives(workspace, xdot);
  }

  // True when x' = f(x, u) and y = h(x, u) are affine in the states and inputs
  // for every parameter value (no product, quotient or function of states and
  // inputs): the linear models. The simulation then propagates the exact
  // Runge-Kutta transition matrices instead of evaluating the tape per stage.
  bool is_affine() const { return affine_; }
  bool is_native() const { return native_ != nullptr; }
  // For an affine model after BindParameters: rows [c | A | B] of x'
  // (0 .. n-1), then [e | C | D] of y (n .. n + num_outputs() - 1), row-major
  // with stride 1 + n + m.
  template <typename T>
  const T* AffineCoefficients(const T* workspace) const {
    return workspace + tape_.num_slots;
  }
  // Instructions run once per parameter set, and per evaluation.
  size_t num_invariant_instructions() const { return prologue_end_; }

 private:
  // xdot = c + A x + B u from the rows [c | A | B] (stride 1 + n + m). The
  // pointers do not alias (restrict), so the compiler keeps the rows'
  // products in registers and overlaps successive calls, as it does for a
  // hand-written function.
  template <typename T, typename U>
  static void AffineProduct(int shape,
                            int n,
                            int m,
                            const T* __restrict M,
                            const T* __restrict x,
                            const U* __restrict u,
                            T* __restrict xdot) {
    if constexpr (std::is_same_v<T, double> && std::is_same_v<U, double>) {
      // Small models (the short-period and 4-state linear ones) with the
      // sizes known: unrolled, as a hand-written function is.
      switch (shape) {  // n * 8 + m
        case 2 * 8 + 1:
          return AffineFixed<2, 1>(M, x, u, xdot);
        case 2 * 8 + 2:
          return AffineFixed<2, 2>(M, x, u, xdot);
        case 3 * 8 + 1:
          return AffineFixed<3, 1>(M, x, u, xdot);
        case 4 * 8 + 1:
          return AffineFixed<4, 1>(M, x, u, xdot);
        case 4 * 8 + 2:
          return AffineFixed<4, 2>(M, x, u, xdot);
        case 4 * 8 + 3:
          return AffineFixed<4, 3>(M, x, u, xdot);
        default:
          break;
      }
    }
    const int stride = 1 + n + m;
    for (int r = 0; r < n; ++r, M += stride) {
      T acc = M[0];
      for (int j = 0; j < n; ++j) acc += M[1 + j] * x[j];
      for (int j = 0; j < m; ++j) acc += M[1 + n + j] * u[j];
      xdot[r] = acc;
    }
  }
  template <int N, int M>
  static void AffineFixed(const double* __restrict K,
                          const double* __restrict x,
                          const double* __restrict u,
                          double* __restrict xdot) {
    constexpr int stride = 1 + N + M;
    for (int r = 0; r < N; ++r) {
      const double* row = K + r * stride;
      double acc = row[0];
      for (int j = 0; j < N; ++j) acc += row[1 + j] * x[j];
      for (int j = 0; j < M; ++j) acc += row[1 + N + j] * u[j];
      xdot[r] = acc;
    }
  }
  template <typename T>
  void BindParameterSlots(const T* p, T* workspace) const {
    for (int i = 0; i < num_parameters(); ++i)
      workspace[parameter_base_ + i] = p[i];
    EvaluateRange(tape_, 0, prologue_end_, workspace);
  }
  template <typename T, typename U>
  void TapeDerivatives(const T* x, const U* u, T* workspace, T* xdot) const {
    BindStatesAndInputs(x, u, workspace);
    if (native_) {
      T* w = workspace;
      native_->Derivatives(w, w + input_base_, w + parameter_base_,
                           w + derivative_slots_.front());
    } else {
      EvaluateRange(tape_, prologue_end_, dynamics_end_, workspace);
    }
    ReadDerivatives(workspace, xdot);
  }
  // The affine block after the tape's slots (AffineCoefficients): the whole
  // tape at x = 0, u = 0 and the differences at the unit vectors (exact for an
  // affine tape, to rounding).
  template <typename T>
  void FormAffineBlock(T* w) const {
    const int n = num_states(), m = num_inputs(), stride = 1 + n + m;
    const int rows = n + num_outputs();
    T* M = w + tape_.num_slots;
    auto slot = [&](int r) {
      return r < n ? derivative_slots_[static_cast<size_t>(r)]
                   : output_slots_[static_cast<size_t>(r - n)];
    };
    for (int i = 0; i < n; ++i) w[i] = T(0.0);
    for (int i = 0; i < m; ++i) w[input_base_ + i] = T(0.0);
    EvaluateRange(tape_, prologue_end_, tape_.code.size(), w);
    for (int r = 0; r < rows; ++r) M[r * stride] = w[slot(r)];
    for (int c = 0; c < n + m; ++c) {
      T& unit = c < n ? w[c] : w[input_base_ + c - n];
      unit = T(1.0);
      EvaluateRange(tape_, prologue_end_, tape_.code.size(), w);
      for (int r = 0; r < rows; ++r)
        M[r * stride + 1 + c] = w[slot(r)] - M[r * stride];
      unit = T(0.0);
    }
  }
  int affine_block_size() const {
    return affine_ && !native_ ? (num_states() + num_outputs()) *
                                     (1 + num_states() + num_inputs())
                               : 0;
  }
  template <typename T, typename U>
  void BindStatesAndInputs(const T* x, const U* u, T* w) const {
    for (int i = 0; i < num_states(); ++i) w[i] = x[i];
    for (int i = 0; i < num_inputs(); ++i) w[input_base_ + i] = T(u[i]);
  }
  // Sorts the tape into [invariant | dynamics | outputs] and decides
  // is_affine().
  void HoistInvariants();

  ModelDefinition definition_;
  std::shared_ptr<const NativeDynamics> native_;
  Tape tape_;
  size_t prologue_end_ = 0, dynamics_end_ = 0;
  bool affine_ = false;
  // n * 8 + m of an affine tape model with m < 8, 0 for a larger affine one,
  // -1 otherwise.
  int affine_shape_ = -1;
  int input_base_ = 0, parameter_base_ = 0, constant_base_ = 0;
  std::vector<int> derivative_slots_, output_slots_;
};

// A model file read (flightid/io/model_file.h), its units checked
// (flightid/models/unit_check.h: the first inconsistency is an InputError
// naming the term) and compiled: how every command loads a model.
std::shared_ptr<const CompiledModel> LoadModelFile(const std::string& path);
// The same for a definition already read (its units checked).
std::shared_ptr<const CompiledModel> CompileCheckedModel(
    ModelDefinition definition);

}  // namespace flightid
