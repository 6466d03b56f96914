// `flightid trim`, `linearize` and `simulate` in C++ (apps/commands.h): the
// files they write read back and checked against the model itself, and the
// identified model of a fit (--parameters=DIR) flown, trimmed and linearized.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <vector>

#include "command.h"
#include "command_runner.h"
#include "commands.h"
#include "flightid/io/fit_files.h"
#include "flightid/io/model_file.h"
#include "flightid/io/parameter_table.h"
#include "flightid/io/state_space_file.h"
#include "flightid/trim/operating_point.h"
#include "test_util.h"

namespace flightid::apps {
namespace {

namespace fs = std::filesystem;
using flightid::testing::SourcePath;
using testing::FreshFolder;
using testing::IsOneLine;
using testing::Ran;
using testing::RunCommand;

// x' = f(x, u) of a model file at its own parameter values.
struct ModelFunction {
  std::shared_ptr<const CompiledModel> model;
  std::vector<double> p, w;
  explicit ModelFunction(const std::string& file)
      : model(LoadModelFile(file)),
        w(static_cast<size_t>(model->workspace_size())) {
    for (const auto& q : model->definition().parameters) p.push_back(q.value);
    model->InitializeWorkspace(w.data());
  }
  Eigen::VectorXd operator()(const std::vector<double>& x,
                             const std::vector<double>& u) {
    Eigen::VectorXd xdot(model->num_states());
    model->Derivatives(x.data(), u.data(), p.data(), w.data(), xdot.data());
    return xdot;
  }
};

// The operating point table `flightid trim --operating_point` wrote.
void ReadPoint(const CompiledModel& model,
               const std::string& file,
               std::vector<double>* x,
               std::vector<double>* u) {
  std::map<std::string, double> values;
  const io::ParameterTable table = io::ReadParameterTable(file);
  for (const auto& e : table.entries()) values[e.name] = e.value;
  NamedOperatingPoint(model, values, file, x, u);
}

// The point-mass model's constants trim it at V 104.67 m/s, alpha 0.05 rad,
// de -0.02 rad, FE 8000 N (datasets/models/longitudinal_point_mass.yaml);
// they are printed to 6 significant digits, so the design point is met to
// about 1e-6 relative. The written point, read back, zeroes V', alpha' and
// q' to the trim's acceptance (TrimOptions::residual_tolerance, 1e-6 SI).
TEST(TrimCommand, WritesAPointWhereTheModelIsInEquilibrium) {
  const std::string dir = FreshFolder("trim_cmd");
  TrimCommand t;
  t.model = SourcePath("datasets/models/longitudinal_point_mass.yaml");
  t.given = "V=104.67,theta=0.05,FE=1000";
  t.free = "alpha,de,FE";
  t.zero = "V_dot,alpha_dot,q_dot";
  t.operating_point = dir + "/op.csv";
  const Ran r = RunCommand(RunTrim, t);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  ModelFunction f(t.model);
  std::vector<double> x, u;
  ReadPoint(*f.model, t.operating_point, &x, &u);
  EXPECT_NEAR(x[1], 0.05, 0.05 * 1e-6);
  EXPECT_NEAR(u[0], -0.02, 0.02 * 1e-6);
  EXPECT_NEAR(u[1], 8000.0, 8000.0 * 1e-6);
  const Eigen::VectorXd xdot = f(x, u);
  for (const char* s : {"V", "alpha", "q"})
    EXPECT_LE(std::abs(xdot[f.model->FindState(s)]), 1e-6) << s << "'";
}

TEST(TrimCommand, BadFlagsAreOneMessageAndWriteNothing) {
  const std::string dir = FreshFolder("trim_cmd_bad");
  TrimCommand t;
  t.model = SourcePath("datasets/models/longitudinal_point_mass.yaml");
  t.given = "V=104.67,thetta=0.05";
  t.free = "alpha";
  t.zero = "alpha_dot";
  t.operating_point = dir + "/op.csv";
  const Ran r = RunCommand(RunTrim, t);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_TRUE(IsOneLine(r.err)) << r.err;
  EXPECT_NE(r.err.find("did you mean 'theta'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(t.operating_point));
}

// The 6-DOF model trimmed wings level at 104.67 m/s and linearized there:
// A and B of the state-space file (exact Jacobians by automatic
// differentiation) against central differences of the model itself. With
// steps h = 1e-6 (1 + |x|) the truncation error is O(h^2 f''') and the
// rounding error O(eps |f| / h), both below 1e-6 of the largest entry of a
// column (plus 1e-7 absolute).
TEST(LinearizeCommand, JacobiansAgreeWithDifferencesOfTheModel) {
  const std::string dir = FreshFolder("linearize_cmd");
  const std::string model = SourcePath("datasets/models/six_dof.yaml");
  TrimCommand t;
  t.model = model;
  t.given = "u=100,theta=0.05,FE=1000";
  t.free = "u,w,de,FE";
  t.zero = "u_dot,w_dot,q_dot";
  t.hold = "V=104.67";
  t.operating_point = dir + "/op.csv";
  ASSERT_EQ(RunCommand(RunTrim, t).code, kExitOk);
  LinearizeCommand l;
  l.model = model;
  l.at = t.operating_point;
  l.state_space = dir + "/ss.csv";
  const Ran r = RunCommand(RunLinearize, l);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_NE(r.out.find("Dutch roll"), std::string::npos);
  const StateSpaceModel ss = io::ReadStateSpaceFile(l.state_space);

  ModelFunction f(model);
  std::vector<double> x, u;
  ReadPoint(*f.model, t.operating_point, &x, &u);
  ASSERT_EQ(ss.num_states(), static_cast<int>(x.size()));
  ASSERT_EQ(ss.num_inputs(), static_cast<int>(u.size()));
  auto check_column = [&](const Eigen::VectorXd& exact, std::vector<double>* z,
                          size_t k, const std::string& name) {
    const double h = 1e-6 * (1 + std::abs((*z)[k])), z0 = (*z)[k];
    (*z)[k] = z0 + h;
    const Eigen::VectorXd plus = f(x, u);
    (*z)[k] = z0 - h;
    const Eigen::VectorXd minus = f(x, u);
    (*z)[k] = z0;
    const Eigen::VectorXd difference = (plus - minus) / (2 * h);
    const double scale = exact.cwiseAbs().maxCoeff();
    for (Eigen::Index i = 0; i < exact.size(); ++i)
      EXPECT_NEAR(exact[i], difference[i], 1e-6 * scale + 1e-7)
          << "d " << f.model->definition().states[i].name << "' / d " << name;
  };
  for (size_t k = 0; k < x.size(); ++k)
    check_column(ss.A.col(static_cast<Eigen::Index>(k)), &x, k,
                 f.model->definition().states[k].name);
  for (size_t k = 0; k < u.size(); ++k)
    check_column(ss.B.col(static_cast<Eigen::Index>(k)), &u, k,
                 f.model->definition().inputs[k].name);
}

// A fit's identified model flown through the maneuver of its data: the truth
// table of the new log holds the fit's estimates (to the 9 significant digits
// it prints), and the fit of the new log recovers them within 4 sigma (for the
// 12 free derivatives, the chance that one lies beyond by noise alone is
// 0.08 %; seed fixed). linearize --parameters takes the same model.
TEST(SimulateCommand, FliesTheIdentifiedModelOfAFit) {
  const std::string dir = FreshFolder("simulate_cmd");
  FitCommand fit;
  fit.experiment =
      SourcePath("datasets/experiments/nt33a-lateral/experiment.yaml");
  fit.out = dir + "/fit";
  fit.quiet = true;
  ASSERT_EQ(RunCommand(RunFit, fit).code, kExitOk);
  const FitSummary first = io::ReadFitJson(fit.out);

  SimulateCommand s;
  s.maneuver =
      SourcePath("datasets/flights/nt33a-lateral-doublets/maneuver.yaml");
  s.parameters = fit.out;
  s.log = dir + "/again/log.csv";
  s.seed = 7;
  const Ran r = RunCommand(RunSimulate, s);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const io::ParameterTable truth =
      io::ReadParameterTable(dir + "/again/log.truth.csv");
  FitCommand refit;
  refit.experiment = dir + "/again/log.experiment.yaml";
  refit.out = dir + "/refit";
  refit.quiet = true;
  ASSERT_EQ(RunCommand(RunFit, refit).code, kExitOk);
  const FitSummary second = io::ReadFitJson(refit.out);
  int free = 0;
  for (const auto& e : first.estimates) {
    if (e.kind != ParameterKind::kModel || !e.free) continue;
    ++free;
    const io::TableEntry* t = truth.Find(e.name);
    ASSERT_NE(t, nullptr) << e.name;
    EXPECT_NEAR(t->value, e.value, 1e-8 * std::abs(e.value)) << e.name;
    const EstimatedParameter* again = second.Find(e.name);
    ASSERT_NE(again, nullptr) << e.name;
    EXPECT_LE(std::abs(again->value - e.value), 4 * again->standard_error)
        << e.name;
  }
  EXPECT_EQ(free, 12);

  // The primed lateral model is linear: its A holds the estimates
  // themselves (row p', column beta: Lb_prime).
  LinearizeCommand l;
  l.parameters = fit.out;
  l.state_space = dir + "/ss.csv";
  const Ran lin = RunCommand(RunLinearize, l);
  ASSERT_EQ(lin.code, kExitOk) << lin.err;
  EXPECT_NE(lin.out.find("with the estimates of " + fit.out),
            std::string::npos);
  const StateSpaceModel ss = io::ReadStateSpaceFile(l.state_space);
  EXPECT_EQ(ss.A(1, 0), first.Find("Lb_prime")->value);
  EXPECT_EQ(ss.B(2, 1), first.Find("Ndr_prime")->value);
}

TEST(SimulateCommand, BadInputIsOneMessageAndWritesNothing) {
  const std::string dir = FreshFolder("simulate_cmd_bad");
  SimulateCommand s;
  s.maneuver =
      SourcePath("datasets/flights/nt33a-lateral-doublets/maneuver.yaml");
  s.parameters = dir + "/no-fit";
  s.log = dir + "/log.csv";
  const Ran r = RunCommand(RunSimulate, s);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_TRUE(IsOneLine(r.err)) << r.err;
  EXPECT_NE(r.err.find(dir + "/no-fit/fit.json"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
}  // namespace flightid::apps
