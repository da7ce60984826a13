#include "identify/identification_job.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "core/error.hpp"
#include "identify/dynamometer_plots.hpp"
#include "identify/inverse_dynamics_plots.hpp"
#include "identify/muscle_identification.hpp"
#include "model/muscle_set.hpp"
#include "model/torque_muscle_data.hpp"

namespace bodytwin::identify {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

std::array<TorqueMuscleParams, 2> population_pair(const IdentificationJob& job, const calib::SubjectDescription& s) {
  std::array<TorqueMuscleParams, 2> p = {
      muscle_from_data_set(job.population_set(), job.joint + "_extension", s.mass_kg, s.stature_m),
      muscle_from_data_set(job.population_set(), job.joint + "_flexion", s.mass_kg, s.stature_m)};
  p[0].name = job.dof() + ".extensor";
  p[1].name = job.dof() + ".flexor";
  for (auto& m : p) m.dof = job.dof();
  return p;
}

DynamometerFitOptions fit_options(const IdentificationJob& job, const calib::SubjectDescription& s) {
  DynamometerFitOptions f;
  f.prior_weight = job.prior_weight;
  f.torque_sd = job.torque_sd;
  f.max_iterations = job.max_iterations;
  for (const std::string& name : job.fix) {
    const auto& names = muscle_param_names();
    int found = -1;
    for (int i = 0; i < TorqueMuscle::kNumParams; ++i)
      if (name == names[i] || (name == "theta_peak" && i == TorqueMuscle::kAngleOffset)) found = i;
    if (found < 0) {
      std::string all;
      for (const char* n : names)
        all += std::string(all.empty() ? "" : ", ") + (std::string(n) == "angle_offset" ? "theta_peak" : n);
      throw InputError("--fix: unknown parameter '" + name + "'; choose from " + all);
    }
    f.fit[found] = false;
  }
  if (job.gravity == "limb") {
    const auto g = leg_gravity(s, job.joint, job.limb_horizontal_deg * kDegToRad, job.gravity_sign);
    f.gravity_cos = g[0];
    f.gravity_sin = g[1];
  } else if (job.gravity == "fit") {
    f.gravity = GravitySource::Fit;
  }
  return f;
}

MuscleSet subject_muscle_set(const IdentificationJob& job, const calib::SubjectDescription& subject) {
  FullBodyMuscleOptions fb;
  fb.mass_kg = subject.mass_kg;
  fb.height_m = subject.stature_m;
  fb.leg_set = job.set;
  return fullbody_muscle_set(fb);
}

std::string ceres_line(const FitSummary& s) {
  std::ostringstream l;
  l << "Ceres: " << s.status << " after " << s.iterations << " iterations, cost " << std::setprecision(6)
    << s.initial_cost << " -> " << s.final_cost << " in " << std::setprecision(3) << s.solve_seconds << " s ("
    << s.message << ")";
  return l.str();
}

void dynamometer(const calib::SubjectDescription& subject, const IdentificationJob& job, const Progress& progress,
                 IdentificationOutput& out) {
  std::vector<SessionInput> sessions;
  std::string data_source = "dynamometer:";
  for (const SessionFile& f : job.sessions) {
    progress("reading " + f.path);
    sessions.push_back({read_dynamometer_session(f.path, f.channels), f.kind});
    for (const auto& w : sessions.back().session.warnings) out.warnings.push_back(f.path + ": " + w);
    data_source += " " + sessions.back().session.source;
  }
  const auto start = population_pair(job, subject);
  progress("fitting " + start[0].name + " and " + start[1].name + " (Ceres)");
  const DynamometerFitSummary fit = fit_dynamometer(start, sessions, fit_options(job, subject));
  out.warnings.insert(out.warnings.end(), fit.warnings.begin(), fit.warnings.end());
  MuscleSet set = subject_muscle_set(job, subject);
  apply_identified_muscles(set, fit.muscles, data_source);
  out.summary = dynamometer_fit_json(fit, data_source);
  out.values = fit.values;
  out.files["muscles.json"] = identified_set_json(set, fit.values, out.summary).dump(2) + "\n";
  out.files["torque_angle.svg"] = torque_angle_svg(fit, sessions);
  out.files["torque_velocity.svg"] = torque_velocity_svg(fit, sessions);
  out.files["fit_trace.svg"] = fit_trace_svg(fit, sessions);
  out.lines.push_back(ceres_line(fit.summary));
  std::ostringstream l;
  l << fit.repetitions.size() << " repetitions, " << fit.samples << " samples; RMS error " << std::fixed
    << std::setprecision(2) << fit.rms_Nm << " N*m = " << 100 * fit.rms_relative() << " % of peak "
    << fit.peak_torque_Nm << " N*m";
  out.lines.push_back(l.str());
}

void motion(const calib::SubjectDescription& subject, const IdentificationJob& job, const Progress& progress,
            IdentificationOutput& out) {
  std::vector<MotionTrial> trials;
  std::string data_source = "inverse dynamics:";
  for (const auto& f : job.inverse_dynamics) {
    progress("reading " + f);
    trials.push_back(read_inverse_dynamics_csv(f, job.dof(), job.motion));
    data_source += " " + f;
  }
  const auto start = population_pair(job, subject);
  InverseDynamicsFitOptions fo;
  fo.prior_weight = job.prior_weight;
  fo.torque_sd = job.torque_sd;
  progress("fitting " + start[0].name + " and " + start[1].name + " to " + std::to_string(trials.size()) +
           " motion trial(s) (Ceres)");
  const InverseDynamicsFitSummary fit = fit_inverse_dynamics(start, trials, 0, fo);
  out.warnings.insert(out.warnings.end(), fit.warnings.begin(), fit.warnings.end());
  MuscleSet set = subject_muscle_set(job, subject);
  apply_identified_muscles(set, fit.muscles, data_source);
  out.summary = inverse_dynamics_fit_json(fit, data_source);
  out.values = fit.values;
  out.files["muscles.json"] = identified_set_json(set, fit.values, out.summary).dump(2) + "\n";
  out.files["inverse_dynamics.svg"] = inverse_dynamics_svg(fit, trials, 0, fo.max_activation);
  out.lines.push_back(ceres_line(fit.summary) + " in " + std::to_string(fit.rounds) + " penalty round(s)");
  std::ostringstream l;
  l << fit.samples << " samples, " << fit.binding_samples << " near capacity; required activation " << std::fixed
    << std::setprecision(3) << fit.min_activation << " .. " << fit.max_activation
    << (fit.tau_iso_raised ? " (tau_iso raised by the final step)" : "");
  out.lines.push_back(l.str());
}

}  // namespace

std::string IdentificationJob::validate() const {
  if (joint != "knee" && joint != "hip" && joint != "ankle" && joint != "lumbar")
    return "joint '" + joint + "': choose knee, hip, ankle or lumbar";
  if (side != "right" && side != "left") return "side '" + side + "': choose right or left";
  if (set != "anderson2007" && set != "gymnast") return "set '" + set + "': choose anderson2007 or gymnast";
  if (gravity != "limb" && gravity != "fit" && gravity != "none")
    return "gravity '" + gravity + "': choose limb, fit or none";
  if (gravity_sign != 1 && gravity_sign != -1) return "gravity sign must be +1 or -1";
  if (sessions.empty() == inverse_dynamics.empty())
    return sessions.empty() ? "give dynamometer sessions or inverse-dynamics files"
                            : "give either dynamometer sessions or inverse-dynamics files, not both";
  for (const auto& s : sessions)
    if (const std::string m = s.channels.validate(); !m.empty()) return s.path + ": " + m;
  return "";
}

IdentificationOutput run_identification(const calib::SubjectDescription& subject, const IdentificationJob& job,
                                        const Progress& progress) {
  if (const std::string m = job.validate(); !m.empty()) throw InputError("muscle identification: " + m);
  const auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  IdentificationOutput out;
  out.method = job.sessions.empty() ? "inverse_dynamics" : "dynamometer";
  if (job.sessions.empty())
    motion(subject, job, say, out);
  else
    dynamometer(subject, job, say, out);
  return out;
}

}  // namespace bodytwin::identify
