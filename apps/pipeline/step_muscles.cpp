// The torque-muscle step: the subject's 66-muscle set for the 39-DoF body
// (model/muscle_set.hpp fullbody_muscle_set, Anderson 2007 young-male leg
// data scaled to the subject's mass and stature) and plots of its curves
// (model/muscle_plot.hpp).
//
// Outputs (OUTDIR/muscles/):
//   muscles.json                the set ("bodytwin-muscles" JSON, SI units;
//                               the export step puts it next to the URDF)
//   torque_<dof>.svg            joint torque [N·m] against the joint angle
//                               [deg] of the pair on each of kPlotted, at
//                               zero velocity, full activation and relaxed
//   curves_<muscle>.svg         the normalized tA, tV, tP curves of each
//                               muscle of those pairs, with their knots
#include <cmath>

#include "apps/pipeline/steps.hpp"
#include "model/muscle_plot.hpp"
#include "model/muscle_set.hpp"

namespace bodytwin::pipeline {

namespace {

constexpr double kDeg = M_PI / 180.0;

/// The pairs the report plots and the joint-angle range shown [rad]: the
/// right-leg DoFs whose parameters come from measured data (Anderson 2007),
/// over roughly their range of motion.
struct Plotted {
  const char* dof;
  double lo, hi;
};
constexpr Plotted kPlotted[] = {
    {"hip_flexion_r", -30 * kDeg, 120 * kDeg},
    {"knee_flexion_r", 0 * kDeg, 140 * kDeg},
    {"ankle_flexion_r", -50 * kDeg, 30 * kDeg},
};

}  // namespace

Step muscles_step() {
  Step s;
  s.name = "muscles";
  s.title = "torque muscles for the subject (66 muscles, Anderson 2007 legs scaled to mass and stature)";
  s.declare = [](const SubjectFile& subj) {
    StepInputs in;
    in.settings = {{"mass_kg", subj.mass_kg}, {"stature_m", subj.stature_m}, {"leg_set", "anderson2007"}};
    return in;
  };
  s.run = [](StepContext& ctx) {
    FullBodyMuscleOptions opt;
    opt.mass_kg = ctx.inputs.settings["mass_kg"];
    opt.height_m = ctx.inputs.settings["stature_m"];
    opt.leg_set = ctx.inputs.settings["leg_set"];
    const MuscleSet set = fullbody_muscle_set(opt);
    ctx.write("muscles.json", muscle_set_to_json(set).dump(2) + "\n");
    for (const Plotted& p : kPlotted) {
      std::vector<const TorqueMuscle*> pair;
      for (const auto& m : set.muscles)
        if (m.params().dof == p.dof) pair.push_back(&m);
      if (pair.empty()) throw std::logic_error(std::string("muscle set has no muscle on ") + p.dof);
      ctx.write(std::string("torque_") + p.dof + ".svg",
                joint_torque_plot(std::string(p.dof) + ": joint torque of the pair", pair, p.lo, p.hi).to_svg());
      for (const TorqueMuscle* m : pair) ctx.write("curves_" + m->name() + ".svg", muscle_curves_svg(*m));
    }
    ctx.progress(std::to_string(set.size()) + " muscles");
  };
  return s;
}

}  // namespace bodytwin::pipeline
