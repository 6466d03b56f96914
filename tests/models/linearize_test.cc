#include "flightid/models/linearize.h"

#include <gtest/gtest.h>

#include "flightid/io/model_file.h"
#include "flightid/io/parameter_table.h"
#include "flightid/models/derivative_table.h"
#include "test_util.h"

namespace flightid {
namespace {

// The NT-33A model files, with the CR-2144 values, linearized by autodiff, must
// give the same A and B as the C++ derivative models built from the same table:
// two independent writings of the CR-2144 equations.
std::vector<double> WithTable(ModelDefinition* def,
                              const io::ParameterTable& table) {
  std::vector<double> v;
  for (auto& p : def->parameters) {
    if (const auto* e = table.Find(p.name)) p.value = e->value;
    v.push_back(p.value);
  }
  return v;
}

TEST(Linearize, ModelFilesAgreeWithTheDerivativeModels) {
  const io::ParameterTable table = io::ReadParameterTable(
      testing::SourcePath("datasets/aircraft/nt33a/derivatives.csv"));
  const AircraftData aircraft = InterpretDerivativeTable(table);
  const auto reference = BuildLinearModels(aircraft, "native");
  const char* files[] = {"datasets/models/nt33a_longitudinal_body.yaml",
                         "datasets/models/nt33a_lateral_body_primed.yaml"};
  for (int k = 0; k < 2; ++k) {
    ModelDefinition def = io::ReadModelFile(testing::SourcePath(files[k]));
    const std::vector<double> values = WithTable(&def, table);
    const StateSpaceModel lin = LinearizeModel(CompiledModel(def), values);
    const StateSpaceModel& ref = reference[static_cast<size_t>(k)];
    ASSERT_EQ(lin.A.rows(), ref.A.rows());
    EXPECT_TRUE((lin.A - ref.A).norm() < 1e-12 * ref.A.norm())
        << files[k] << "\n"
        << lin.A << "\n\n"
        << ref.A;
    // Inputs: the model files have [de] and [da, dr]; the table gives the same
    // controls.
    ASSERT_EQ(lin.B.cols(), ref.B.cols());
    EXPECT_TRUE((lin.B - ref.B).norm() < 1e-12 * ref.B.norm()) << files[k];
    // The accelerometer output (az / ay) is the same row of C and D.
    const std::string acc = k == 0 ? "az" : "ay";
    const int a = FindSignal(lin.outputs, acc),
              b = FindSignal(ref.outputs, acc);
    ASSERT_GE(a, 0);
    ASSERT_GE(b, 0);
    EXPECT_TRUE((lin.C.row(a) - ref.C.row(b)).norm() <
                1e-10 * ref.C.row(b).norm())
        << acc;
    EXPECT_TRUE((lin.D.row(a) - ref.D.row(b)).norm() <
                1e-10 * (1 + ref.D.row(b).norm()))
        << acc;
  }
}

// The stability-axis model files against the C++ descriptor models with the
// same values: the alpha-dot and Ixz couplings are written once as YAML, once
// in C++ (linear_models.cc).
TEST(Linearize, StabilityAxisModelFilesAgreeWithTheDescriptorModels) {
  for (const char* file : {"datasets/models/longitudinal_stability.yaml",
                           "datasets/models/lateral_stability.yaml"}) {
    ModelDefinition def = io::ReadModelFile(testing::SourcePath(file));
    std::vector<double> v;
    // Nonzero values everywhere, so every term is checked.
    for (size_t i = 0; i < def.parameters.size(); ++i) {
      def.parameters[i].value += 0.01 * static_cast<double>(i + 1);
      v.push_back(def.parameters[i].value);
    }
    const CompiledModel model(def);
    auto value = [&](const char* name) {
      return v[static_cast<size_t>(model.FindParameter(name))];
    };
    const StateSpaceModel lin = LinearizeModel(model, v);
    StateSpaceModel ref;
    FlightCondition fc;
    if (std::string(file).find("longitudinal") != std::string::npos) {
      fc.airspeed = 634 * 0.3048;
      LongitudinalStabilityDerivatives d;
      d.Xu = value("Xu"), d.Xa = value("Xa"), d.Zu = value("Zu"),
      d.Za = value("Za"), d.Zadot = value("Zadot");
      d.Zq = value("Zq"), d.Mu = value("Mu"), d.Ma = value("Ma"),
      d.Madot = value("Madot"), d.Mq = value("Mq");
      d.controls = {{"de", value("Xde"), value("Zde"), value("Mde")}};
      ref = LongitudinalStabilityModel(fc, d);
    } else {
      fc.airspeed = 130;
      LateralStabilityDerivatives d;
      d.Yb = value("Yb"), d.Yp = value("Yp"), d.Yr = value("Yr"),
      d.Lb = value("Lb"), d.Lp = value("Lp");
      d.Lr = value("Lr"), d.Nb = value("Nb"), d.Np = value("Np"),
      d.Nr = value("Nr");
      d.Ix = 5.55e6, d.Iz = 14.51e6, d.Ixz = 3.3e4;
      d.controls = {{"da", value("Yda"), value("Lda"), value("Nda")},
                    {"dr", value("Ydr"), value("Ldr"), value("Ndr")}};
      ref = LateralStabilityModel(fc, d);
    }
    EXPECT_TRUE((lin.A - ref.A).norm() < 1e-12 * ref.A.norm())
        << file << "\n"
        << lin.A << "\n\n"
        << ref.A;
    EXPECT_TRUE((lin.B - ref.B).norm() < 1e-12 * ref.B.norm()) << file;
  }
  // The p-r model with beta as an input compiles and has the states and inputs
  // it declares.
  const CompiledModel pr(io::ReadModelFile(
      testing::SourcePath("datasets/models/lateral_pr_beta_input.yaml")));
  EXPECT_EQ(pr.num_states(), 2);
  EXPECT_EQ(pr.FindInput("beta"), 0);
}

}  // namespace
}  // namespace flightid
