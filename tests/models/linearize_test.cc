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

}  // namespace
}  // namespace flightid
