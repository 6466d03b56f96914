#include "flightid/models/unit_check.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "flightid/core/error.h"
#include "flightid/io/model_file.h"
#include "flightid/models/compiled_model.h"
#include "test_util.h"

namespace flightid {
namespace {

std::vector<UnitProblem> Check(const std::string& yaml) {
  return CheckModelUnits(io::ParseModelFile(yaml, "m.yaml"));
}

// The problems as "file:line:column: message" lines.
std::vector<std::string> Messages(const std::vector<UnitProblem>& problems) {
  std::vector<std::string> out;
  for (const auto& p : problems) out.push_back(p.ToString());
  return out;
}

// A roll-rate model around `equation` and `extra` declarations.
std::string Roll(const std::string& equation, const std::string& extra = "") {
  return "states: {p: rad/s}\ninputs: {da: rad}\nparameters:\n"
         "  Lp: {value: -1.5, unit: 1/s}\n  Lda: {value: 4.5, unit: 1/s^2}\n" +
         extra + "equations:\n  - p_dot = " + equation +
         "\noutputs:\n  p: rad/s\n";
}

TEST(UnitCheck, EveryBundledModelIsConsistent) {
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(
           testing::SourcePath("datasets/models"))) {
    if (entry.path().extension() != ".yaml") continue;
    const ModelDefinition model = io::ReadModelFile(entry.path().string());
    // six_dof_body.yaml is the shared half of the 6-DOF models (no name), not
    // a model by itself: it is checked through the files that include it.
    if (model.name.empty()) continue;
    EXPECT_EQ(Messages(CheckModelUnits(model)), std::vector<std::string>{})
        << entry.path();
    EXPECT_NO_THROW(RequireConsistentUnits(model)) << entry.path();
    ++checked;
  }
  EXPECT_GE(checked, 9);
}

// One planted fault per file of tests/data/units, with its place and message.
TEST(UnitCheck, PlantedFaultsAreReportedAtTheirTerm) {
  struct Case {
    const char* file;
    const char* where;  // line:column
    const char* term;
    const char* message;
  };
  const Case cases[] = {
      {"parameter_in_kg", "9:22", "Lp*p",
       "Lp*p has unit kg*rad/s, the equation needs rad/s^2"},
      {"sine_of_length", "8:19", "h",
       "h has unit m, the argument of sin needs rad"},
      {"velocity_plus_angle", "6:19", "alpha",
       "alpha has unit rad, the other terms of the sum have m/s"},
      {"output_unit", "17:29", "Za*alpha",
       "Za*alpha has unit m*rad/s^2, output az needs m/s"},
      {"table_argument", "10:19", "V",
       "V has unit m/s, the argument of table CL_table (breakpoints in deg) "
       "needs rad"},
      {"table_second_argument", "12:31", "q",
       "q has unit rad/s, the 2nd argument of table Cm_table (breakpoints in "
       "deg) needs rad"},
      {"table_values", "9:21", "k*CZ_table(alpha)",
       "k*CZ_table(alpha) has unit m/s^2, the equation needs rad/s"},
      {"sqrt_of_length", "7:19", "h",
       "h has unit m, sqrt needs a unit with even exponents"},
      {"derivative_in_unit_of_state", "7:13", "h_ref - h",
       "h_ref - h has unit m, the equation needs m/s"},
      {"divide_by_zero_literal", "7:18", "0", "division by zero"},
      {"divide_by_zero_folded", "11:18", "G", "division by zero: G is 0"},
      {"power_with_parameter_exponent", "12:20", "V",
       "V has unit m/s, a base raised to the non-constant exponent lamT needs "
       "-"},
      {"fractional_power", "7:15", "V",
       "V has unit m/s, the power 1.5 needs a unit whose exponents times 1.5 "
       "are whole numbers"},
      {"exponent_with_unit", "8:17", "n", "n has unit m, an exponent needs -"},
      {"atan2_unlike", "10:42", "q",
       "q has unit rad/s, atan2 needs the unit of its first argument, m/s"},
      {"max_unlike", "8:20", "h",
       "h has unit m, max needs the unit of its first argument, m/s"},
      {"sum_inside_divided_factor", "13:27", "Yp*p",
       "Yp*p has unit kg*rad/s, the equation needs m*rad/s^2 there"},
      {"one_plus_dimensional", "9:33", "Zq",
       "Zq has unit m/s, the equation needs - there"},
      {"exp_of_time", "8:19", "-t",
       "-t has unit s, the argument of exp needs -"},
  };
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(
           testing::SourcePath("tests/data/units")))
    files += entry.path().extension() == ".yaml";
  EXPECT_EQ(files, std::size(cases)) << "a planted model without its case";
  for (const Case& c : cases) {
    const std::string path = testing::SourcePath(
        std::string("tests/data/units/") + c.file + ".yaml");
    const ModelDefinition model = io::ReadModelFile(path);
    // Each file has one fault, and only in its units: it compiles.
    EXPECT_NO_THROW(CompiledModel{model}) << c.file;
    const std::vector<UnitProblem> problems = CheckModelUnits(model);
    ASSERT_EQ(problems.size(), 1u)
        << c.file << ": " << ::testing::PrintToString(Messages(problems));
    EXPECT_EQ(problems[0].ToString(), path + ":" + c.where + ": " + c.message);
    EXPECT_EQ(problems[0].term, c.term);
    EXPECT_EQ(
        testing::MessageOf<InputError>([&] { RequireConsistentUnits(model); }),
        path + ":" + c.where + ": " + c.message);
  }
}

TEST(UnitCheck, ProblemsCarryTheUnitFoundAndNeeded) {
  const auto wrong = Check(
      "states: {p: rad/s}\nparameters:\n  Lp: {value: -1.5, unit: kg}\n"
      "equations:\n  - p_dot = Lp*p\noutputs:\n  p: rad/s\n");
  ASSERT_EQ(wrong.size(), 1u);
  EXPECT_EQ(wrong[0].where.file, "m.yaml");
  EXPECT_EQ(wrong[0].where.line, 5);
  EXPECT_EQ(wrong[0].where.column, 13);
  EXPECT_EQ(wrong[0].term, "Lp*p");
  EXPECT_EQ(wrong[0].found, "kg*rad/s");
  EXPECT_EQ(wrong[0].needed, "rad/s^2");
}

// Angles are dimensionless (SI): rad, deg and "-" conform; rad only shows in
// messages.
TEST(UnitCheck, RadiansAndDashAreDimensionless) {
  // Lp in 1/s times p in rad/s: 1/s^2, which is rad/s^2.
  EXPECT_TRUE(Check(Roll("Lp*p + Lda*da")).empty());
  // 1/rad times rad, and "-", in one sum; deg conforms to rad.
  EXPECT_TRUE(Check("states: {alpha: deg, q: rad/s}\nparameters:\n"
                    "  CL0: {value: 0.2, unit: \"-\"}\n"
                    "  CLa: {value: 4.5, unit: 1/rad}\n"
                    "  CLq: {value: 6, unit: s}\n"
                    "constants:\n  k: {value: 1, unit: 1/s}\n"
                    "definitions:\n  - CL = CL0 + CLa*alpha + CLq*q\n"
                    "equations:\n  - alpha_dot = q - k*CL\n  - q_dot = -k*q\n"
                    "outputs:\n  alpha: rad\n  CL: {unit: \"-\", equation: "
                    "CL}\n  a: {unit: deg, equation: alpha}\n")
                  .empty());
  // A rate in rad/s where a frequency in 1/s is declared, and the reverse.
  EXPECT_TRUE(Check("states: {x: \"-\", q: rad/s}\nequations:\n"
                    "  - x_dot = q\n  - q_dot = -q^2\noutputs:\n  x: rad\n")
                  .empty());
  // The angle a message prints follows the declared units.
  const auto p = Check(Roll("Lp*da"));
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].message, "Lp*da has unit rad/s, the equation needs rad/s^2");
}

TEST(UnitCheck, NumberLiterals) {
  // A literal only scales a term...
  EXPECT_TRUE(Check(Roll("2*Lp*p + 0.5*Lda*da/2")).empty());
  // ... but in a sum it is dimensionless.
  const auto p = Check(Roll("Lp*p + 1"));
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].ToString(),
            "m.yaml:7:20: 1 has unit -, the equation needs "
            "rad/s^2");
  // The literal 0 conforms to every unit.
  EXPECT_TRUE(Check(Roll("0")).empty());
  EXPECT_TRUE(Check(Roll("max(0, Lp*p) + 0*Lda")).empty());
}

TEST(UnitCheck, DefinitionsTakeTheInferredUnit) {
  const std::string model =
      "states: {V: m/s}\nparameters:\n  CD: {value: 0.03}\n"
      "constants:\n  rho: {value: 1.2, unit: kg/m^3}\n"
      "  S: {value: 16, unit: m^2}\n  m: {value: 1000, unit: kg}\n"
      "definitions:\n  - D = qbar*S*CD\n  - qbar = 0.5*rho*V^2\n"
      "equations:\n  - V_dot = -D/m\noutputs:\n  V: m/s\n"
      "  drag: {unit: N, equation: D}\n";
  EXPECT_TRUE(Check(model).empty());
  // With qbar = 0.5*rho*V, D is in kg/s: the definitions are not wrong by
  // themselves, the equation and the output that use D are.
  EXPECT_EQ(Messages(Check(std::string(model).replace(model.find("0.5*rho*V^2"),
                                                      11, "0.5*rho*V"))),
            (std::vector<std::string>{
                "m.yaml:12:13: -D/m has unit 1/s, the equation needs m/s^2",
                "m.yaml:15:29: D has unit kg/s, output drag needs kg*m/s^2"}));
}

TEST(UnitCheck, FunctionsAndPowers) {
  const std::string head =
      "states: {u: m/s, w: m/s}\nconstants:\n  k: {value: 1, unit: 1/s}\n"
      "  n: {value: 2, unit: \"-\"}\n  VT: {value: 1, unit: m/s}\n"
      "parameters:\n  lam: {value: 0, unit: \"-\"}\n"
      "equations:\n  - u_dot = -k*u\n  - w_dot = -k*w\noutputs:\n";
  // sqrt halves even exponents; atan2 of like units is an angle; x^0.5 and a
  // folded constant exponent multiply the exponents; a parameter exponent on
  // a dimensionless base.
  EXPECT_TRUE(Check(head +
                    "  V: {unit: m/s, equation: \"sqrt(u^2 + w^2)\"}\n"
                    "  V2: {unit: m/s, equation: \"(u^2 + w^2)^0.5\"}\n"
                    "  V3: {unit: m/s, equation: \"(u^n)^(1/n)\"}\n"
                    "  alpha: {unit: rad, equation: \"atan2(w, u)\"}\n"
                    "  s: {unit: \"-\", equation: \"sin(atan2(w, u)) + "
                    "cos(asin(w/u))\"}\n"
                    "  r: {unit: \"-\", equation: \"(u/VT)^lam + "
                    "exp(-w/u*n) + log(abs(u/w))\"}\n"
                    "  m: {unit: m/s, equation: \"min(u, w) + max(-u, 0)\"}\n"
                    "  i: {unit: s/m, equation: u^-1}\n")
                  .empty());
  // Odd exponents under sqrt, fractional powers.
  EXPECT_EQ(Messages(Check(head + "  x: {unit: m, equation: \"sqrt(u/k)\"}\n")),
            std::vector<std::string>{
                "m.yaml:12:32: u/k has unit m, sqrt needs a unit with even "
                "exponents"});
  EXPECT_EQ(Messages(Check(head + "  x: {unit: m, equation: \"u^(1/n)\"}\n")),
            std::vector<std::string>{
                "m.yaml:12:27: u has unit m/s, the power 0.5 needs a unit "
                "whose exponents times 0.5 are whole numbers"});
}

TEST(UnitCheck, DivisionByAConstantZero) {
  // 0 to a negative power, a named constant 0, a folded sin(0).
  const auto p = Messages(
      Check(Roll("Lp*p/(k - 1) + Lda*da/z + Lda*da*(z*0)^-1 + Lda*da/sin(0)",
                 "constants:\n  k: {value: 1}\n  z: {value: 0, unit: m}\n")));
  EXPECT_EQ(p, (std::vector<std::string>{
                   "m.yaml:10:18: division by zero: (k - 1) is 0",
                   "m.yaml:10:35: division by zero: z is 0",
                   "m.yaml:10:46: division by zero: (z*0) is 0 and the "
                   "exponent is negative",
                   "m.yaml:10:64: division by zero: sin(0) is 0"}));
  // The tape compiler keeps compiling 1/0 (it evaluates to inf).
  EXPECT_NO_THROW(CompiledModel(io::ParseModelFile(Roll("Lp*p/0"), "m.yaml")));
}

TEST(UnitCheck, EveryProblemInOrderAndTheFirstThrown) {
  const std::string model =
      "states: {p: rad/s}\ninputs: {da: rad}\nparameters:\n"
      "  Lp: {value: -1.5, unit: kg}\n  Lda: {value: 4.5, unit: m}\n"
      "definitions:\n  - s = sin(Lda)\n"
      "equations:\n  - p_dot = Lda*da + Lp*p + s/s\n"
      "outputs:\n  p: rad/s\n";
  const auto problems = Check(model);
  EXPECT_EQ(Messages(problems),
            (std::vector<std::string>{
                "m.yaml:7:13: Lda has unit m, the argument of sin needs rad",
                "m.yaml:9:13: Lda*da has unit m*rad, the equation needs "
                "rad/s^2",
                "m.yaml:9:22: Lp*p has unit kg*rad/s, the equation needs "
                "rad/s^2",
                "m.yaml:9:29: s/s has unit -, the equation needs rad/s^2"}));
  EXPECT_EQ(testing::MessageOf<InputError>([&] {
              RequireConsistentUnits(io::ParseModelFile(model, "m.yaml"));
            }),
            "m.yaml:7:13: Lda has unit m, the argument of sin needs rad (and 3 "
            "more unit problems)");
}

TEST(UnitCheck, WhatTheCompilerRefusesThrows) {
  EXPECT_EQ(testing::MessageOf<InputError>([] { Check(Roll("Lp*pp")); }),
            "m.yaml:7:16: unknown symbol 'pp' (did you mean 'p'?)");
  EXPECT_EQ(testing::MessageOf<InputError>([] { Check(Roll("Lp*(p")); }),
            "m.yaml:7:16: unbalanced '(': no matching ')'");
  EXPECT_EQ(testing::MessageOf<InputError>([] {
              Check(Roll("a", "definitions:\n  - a = b\n  - b = a\n"));
            }),
            "m.yaml:7:9: circular definitions: a -> b -> a");
}

}  // namespace
}  // namespace flightid
