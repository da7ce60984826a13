// The 66-muscle full-body set, its JSON file, generalized forces and the
// excitation-activation dynamics.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "model/activation_dynamics.hpp"
#include "model/fullbody_template.hpp"
#include "model/muscle_set.hpp"
#include "model/torque_muscle_data.hpp"

namespace bodytwin {
namespace {

FullBodyMuscleOptions person(double mass_kg, double height_m) {
  FullBodyMuscleOptions o;
  o.mass_kg = mass_kg;
  o.height_m = height_m;
  return o;
}

TEST(MuscleSet, FullBodySetHasOneDocumentedPairPerRotationalDof) {
  const Model model = fullbody_template();
  const MuscleSet set = fullbody_muscle_set(person(80, 1.8));
  ASSERT_EQ(set.size(), 66);
  const std::vector<int> dofs = muscle_dofs(set, model.dof_name);
  std::map<int, std::vector<int>> signs;
  for (int m = 0; m < set.size(); ++m) {
    EXPECT_EQ(model.joint_type[dofs[m]], JointType::Revolute) << set.muscles[m].name();
    EXPECT_NE(model.dof_name[dofs[m]].rfind("root_", 0), 0u) << set.muscles[m].name();
    EXPECT_FALSE(set.muscles[m].params().source.empty()) << set.muscles[m].name();
    signs[dofs[m]].push_back(set.muscles[m].params().torque_sign);
  }
  int rotational = 0;
  for (int i = 0; i < model.nv(); ++i)  // the floating root's rotations are not actuated
    rotational += model.joint_type[i] == JointType::Revolute && model.dof_name[i].rfind("root_", 0) != 0;
  EXPECT_EQ(static_cast<int>(signs.size()), 33);
  EXPECT_EQ(rotational, 33);
  for (const auto& [dof, s] : signs) {
    ASSERT_EQ(s.size(), 2u) << model.dof_name[dof];
    EXPECT_EQ(s[0] + s[1], 0) << model.dof_name[dof];  // one each way
  }
  // Leg muscles are Anderson's, scaled to the subject.
  const TorqueMuscleParams& hip = set.muscles[set.index("hip_flexion_r.extensor")].params();
  EXPECT_DOUBLE_EQ(hip.tau_iso, anderson2007_tau_iso(anderson2007_young_males()[0], 80, 1.8));
  EXPECT_EQ(set.muscles[set.index("hip_flexion_l.flexor")].params().torque_sign, 1);
}

TEST(MuscleSet, TemplateSignConventionsMatchAnatomy) {
  const Model model = fullbody_template();
  const MuscleSet set = fullbody_muscle_set(person(75, 1.75));
  auto torque = [&](const std::string& name, double q, double qd, double a) {
    return set.muscles[set.index(name)].evaluate(q, qd, a).joint_torque;
  };
  for (const std::string x : {"_l", "_r"}) {
    // knee_flexion (+y) is flexion-positive: the quadriceps extend (negative).
    EXPECT_LT(torque("knee_flexion" + x + ".extensor", 1.1, 0, 1), 0);
    EXPECT_GT(torque("knee_flexion" + x + ".flexor", 0.5, 0, 1), 0);
    // ankle_flexion is dorsiflexion-positive: plantarflexors push negative.
    EXPECT_LT(torque("ankle_flexion" + x + ".extensor", 0.3, 0, 1), 0);
    // The hamstrings' passive torque flexes a hyper-extended knee.
    EXPECT_GT(torque("knee_flexion" + x + ".flexor", -0.2, 0, 0), 0);
    // Stretched plantarflexors (dorsiflexed ankle) resist passively.
    EXPECT_LT(torque("ankle_flexion" + x + ".extensor", 0.5, 0, 0), 0);
  }
  // A flexion-positive DoF's flexor raises the limb: with the template axis
  // (hip_flexion about -y) a positive hip torque moves the knee forward.
  const int hip = model.require_dof("hip_flexion_r");
  EXPECT_DOUBLE_EQ(model.axis[hip].y(), -1.0);
  EXPECT_GT(torque("hip_flexion_r.flexor", 0.0, 0, 1), 0);
  // Unit muscles on other DoFs resist being moved away from 0 passively.
  EXPECT_LT(torque("hip_adduction_r.abductor", 0.5, 0, 0), 0);
  EXPECT_GT(torque("hip_adduction_r.adductor", -0.5, 0, 0), 0);
}

TEST(MuscleSet, JsonRoundTripKeepsEveryParameter) {
  FullBodyMuscleOptions o = person(68, 1.69);
  o.leg_set = "gymnast";
  o.activation.tca = 0.015;
  MuscleSet set = fullbody_muscle_set(o);
  TorqueMuscle::Params p = set.muscles[5].param_array();
  p[TorqueMuscle::kPassiveAngleShift] = 0.125;
  set.muscles[5].set_param_array(p);
  const std::string path = std::string(BODYTWIN_TEST_TMP) + "/roundtrip.muscles.json";
  save_muscle_set(set, path);
  const MuscleSet back = load_muscle_set(path);
  ASSERT_EQ(back.size(), set.size());
  EXPECT_DOUBLE_EQ(back.activation.tca, 0.015);
  EXPECT_DOUBLE_EQ(back.subject_mass, 68);
  for (int m = 0; m < set.size(); ++m) {
    EXPECT_EQ(back.muscles[m].name(), set.muscles[m].name());
    EXPECT_EQ(back.muscles[m].param_array(), set.muscles[m].param_array());
    for (double q : {-0.7, 0.2, 1.1})
      EXPECT_DOUBLE_EQ(back.muscles[m].evaluate(q, 1.5, 0.4).joint_torque,
                       set.muscles[m].evaluate(q, 1.5, 0.4).joint_torque);
  }
  EXPECT_EQ(muscle_set_path_for_urdf("out/model.urdf"), "out/model.muscles.json");
}

TEST(MuscleSet, BadFilesAreRejectedWithTheirLocation) {
  const std::string dir = std::string(BODYTWIN_TEST_TMP);
  auto write = [&](const std::string& name, const std::string& text) {
    const std::string p = dir + "/" + name;
    write_file_atomic(p, text);
    return p;
  };
  EXPECT_THROW(load_muscle_set(write("bad1.json", "{not json")), ParseError);
  EXPECT_THROW(load_muscle_set(write("bad2.json", "{\"format\": \"other\"}")), ParseError);
  nlohmann::json j = muscle_set_to_json(fullbody_muscle_set());
  j["muscles"][3]["tau_iso_Nm"] = -5.0;
  try {
    load_muscle_set(write("bad3.json", j.dump()));
    FAIL() << "negative tau_iso accepted";
  } catch (const ParseError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad3.json: muscles[3]"), std::string::npos) << what;
    EXPECT_NE(what.find("tau_iso"), std::string::npos) << what;
  }
  j = muscle_set_to_json(fullbody_muscle_set());
  j["muscles"][4]["passive"]["theta_one_rad"] = j["muscles"][4]["passive"]["theta_zero_rad"];
  EXPECT_THROW(load_muscle_set(write("bad4.json", j.dump())), ParseError);
  j = muscle_set_to_json(fullbody_muscle_set());
  j["muscles"][1]["name"] = j["muscles"][0]["name"];
  EXPECT_THROW(load_muscle_set(write("bad5.json", j.dump())), ParseError);
  FullBodyMuscleOptions o;
  o.mass_kg = -1;
  EXPECT_THROW(fullbody_muscle_set(o), InputError);
}

TEST(MuscleSet, TorquesAreAddedToTheGeneralizedForcesByDofName) {
  const Model model = fullbody_template();
  const MuscleSet set = fullbody_muscle_set();
  const std::vector<int> dofs = muscle_dofs(set, model.dof_name);
  VecX<double> q = VecX<double>::Constant(model.nv(), 0.2), qd = VecX<double>::Constant(model.nv(), -0.5);
  VecX<double> a = VecX<double>::LinSpaced(set.size(), 0.0, 1.0);
  VecX<double> tau = VecX<double>::Constant(model.nv(), 1.0);
  add_muscle_torques(set, dofs, q, qd, a, tau);
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(tau[i], 1.0);  // the floating root has no muscles
  const int knee = model.require_dof("knee_flexion_r");
  const double expect = 1.0 +
                        set.muscles[set.index("knee_flexion_r.extensor")]
                            .evaluate(0.2, -0.5, a[set.index("knee_flexion_r.extensor")])
                            .joint_torque +
                        set.muscles[set.index("knee_flexion_r.flexor")]
                            .evaluate(0.2, -0.5, a[set.index("knee_flexion_r.flexor")])
                            .joint_torque;
  EXPECT_NEAR(tau[knee], expect, 1e-9);
  // The evaluation with derivatives agrees, and Jets carry the same ∂τ/∂a.
  MuscleSetEval ev;
  evaluate_muscle_set(set, dofs, q, qd, a, ev);
  EXPECT_NEAR(ev.tau[knee] + 1.0, tau[knee], 1e-9);
  using J = ceres::Jet<double, 1>;
  const int m = set.index("knee_flexion_r.flexor");
  VecX<J> qj = q.cast<J>(), qdj = qd.cast<J>(), aj = a.cast<J>(), tj = VecX<J>::Zero(model.nv());
  aj[m].v[0] = 1;
  add_muscle_torques(set, dofs, qj, qdj, aj, tj);
  EXPECT_NEAR(tj[knee].v[0], ev.dtau_da[m], 1e-9);
  VecX<double> short_a = VecX<double>::Zero(3);
  EXPECT_THROW(add_muscle_torques(set, dofs, q, qd, short_a, tau), InputError);
  EXPECT_THROW(muscle_dofs(set, {"hip_flexion_r"}), ModelError);
}

/// Integrates ȧ = f(e, a) with RK4 from a0 for `t` seconds.
template <typename F>
double integrate(F rate, double e, double a0, double t) {
  const int n = 20000;
  const double h = t / n;
  double a = a0;
  for (int i = 0; i < n; ++i) {
    const double k1 = rate(e, a), k2 = rate(e, a + 0.5 * h * k1), k3 = rate(e, a + 0.5 * h * k2),
                 k4 = rate(e, a + h * k3);
    a += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return a;
}

TEST(ActivationDynamics, StepResponsesRiseAndFallWithTheirTimeConstants) {
  const ActivationDynamicsOptions o;
  EXPECT_DOUBLE_EQ(o.tca, 0.011);
  EXPECT_DOUBLE_EQ(o.tcd, 0.068);
  auto exact = [&](double e, double a) { return activation_rate(e, a, o); };
  auto smooth = [&](double e, double a) { return activation_rate_smooth(e, a, o); };
  // Rise from 0 under e = 1: a(t) = 1 − exp(−t/tca).
  EXPECT_NEAR(integrate(exact, 1.0, 0.0, o.tca), 1 - std::exp(-1.0), 1e-9);
  EXPECT_NEAR(integrate(exact, 1.0, 0.0, 3 * o.tca), 1 - std::exp(-3.0), 1e-9);
  // Fall from 1 under e = 0: a(t) = exp(−t/tcd).
  EXPECT_NEAR(integrate(exact, 0.0, 1.0, o.tcd), std::exp(-1.0), 1e-9);
  // The smooth variant follows closely once |e − a| is well above ε.
  EXPECT_NEAR(integrate(smooth, 1.0, 0.0, o.tca), 1 - std::exp(-1.0), 1e-6);
  EXPECT_NEAR(integrate(smooth, 0.0, 1.0, o.tcd), std::exp(-1.0), 1e-6);
  // Other time constants are honoured.
  ActivationDynamicsOptions rbdl{0.015, 0.05};
  EXPECT_NEAR(integrate([&](double e, double a) { return activation_rate(e, a, rbdl); }, 1.0, 0.0, 0.015),
              1 - std::exp(-1.0), 1e-9);
}

TEST(ActivationDynamics, SmoothVariantHasContinuousDerivatives) {
  const ActivationDynamicsOptions o;
  using J = ceres::Jet<double, 2>;
  const double a = 0.4, d = 1e-7;
  auto grad = [&](bool smooth, double e) {
    const J r = smooth ? activation_rate_smooth(J(e, 0), J(a, 1), o) : activation_rate(J(e, 0), J(a, 1), o);
    return r.v;
  };
  // The switch's ∂ȧ/∂e jumps from 1/tcd to e/tca + (1−e)/tcd at e = a.
  const auto jl = grad(false, a - d), jr = grad(false, a + d);
  EXPECT_GT(std::abs(jr[0] - jl[0]), 10.0);
  const auto sl = grad(true, a - d), sr = grad(true, a + d);
  EXPECT_NEAR(sl[0], sr[0], 1e-3);
  EXPECT_NEAR(sl[1], sr[1], 1e-3);
  EXPECT_DOUBLE_EQ(activation_rate_smooth(a, a, o), 0.0);
  ActivationDynamicsOptions bad;
  bad.tca = 0;
  EXPECT_NE(bad.validate().find("tca"), std::string::npos);
}

}  // namespace
}  // namespace bodytwin
