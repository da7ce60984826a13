// `bodytwin identify-muscles`: a person's torque-muscle parameters from
// dynamometer sessions (identify/dynamometer_fit.hpp) written as their
// muscle-set JSON with standard errors, plus SVG plots of data vs fit.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "apps/command_registry.hpp"
#include "calib/subject.hpp"
#include "identify/dynamometer_plots.hpp"
#include "identify/muscle_identification.hpp"
#include "model/atomic_file.hpp"
#include "model/error.hpp"
#include "model/torque_muscle_data.hpp"

namespace bodytwin::app {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

struct IdentifyOptions {
  std::string subject, outdir;
  std::vector<std::string> isokinetic, isometric, passive;
  std::string joint = "knee", side = "right", set = "anderson2007";
  identify::DynamometerChannels channels;
  double angle_offset_deg = 0;
  std::string gravity = "limb";
  double limb_horizontal_deg = 0;
  int gravity_sign = 1;
  double prior_weight = 1.0, torque_sd = 3.0;
  std::vector<std::string> fix;
  int max_iterations = 200;
};

std::array<TorqueMuscleParams, 2> population_pair(const IdentifyOptions& o, const calib::SubjectDescription& s,
                                                  const std::string& dof) {
  std::array<TorqueMuscleParams, 2> p = {muscle_from_data_set(o.set, o.joint + "_extension", s.mass_kg, s.stature_m),
                                         muscle_from_data_set(o.set, o.joint + "_flexion", s.mass_kg, s.stature_m)};
  p[0].name = dof + ".extensor";
  p[1].name = dof + ".flexor";
  for (auto& m : p) m.dof = dof;
  return p;
}

identify::DynamometerFitOptions fit_options(const IdentifyOptions& o, const calib::SubjectDescription& s) {
  identify::DynamometerFitOptions f;
  f.prior_weight = o.prior_weight;
  f.torque_sd = o.torque_sd;
  f.max_iterations = o.max_iterations;
  for (const std::string& name : o.fix) {
    const auto& names = identify::muscle_param_names();
    int found = -1;
    for (int i = 0; i < TorqueMuscle::kNumParams; ++i)
      if (name == names[i] || (name == "theta_peak" && i == TorqueMuscle::kAngleOffset)) found = i;
    if (found < 0) {
      std::string all;
      for (const char* n : names) all += std::string(all.empty() ? "" : ", ") + (std::string(n) == "angle_offset" ? "theta_peak" : n);
      throw InputError("--fix: unknown parameter '" + name + "'; choose from " + all);
    }
    f.fit[found] = false;
  }
  if (o.gravity == "limb") {
    if (o.joint != "knee")
      throw InputError("--gravity limb: the limb model covers the knee (shank + foot) only; use --gravity fit "
                       "(with a --passive session) or none for the " + o.joint);
    const auto g = identify::shank_foot_gravity(s, o.limb_horizontal_deg * kDegToRad, o.gravity_sign);
    f.gravity_cos = g[0];
    f.gravity_sin = g[1];
  } else if (o.gravity == "fit") {
    f.gravity = identify::GravitySource::Fit;
  }
  return f;
}

void run(IdentifyOptions o) {
  const calib::SubjectDescription subject = calib::load_subject(o.subject);
  const std::string joint_id = o.joint + (o.side == "right" ? "_r" : "_l");
  const std::string dof = o.joint + "_flexion" + (o.side == "right" ? "_r" : "_l");
  o.channels.angle_offset = o.angle_offset_deg * kDegToRad;
  std::vector<identify::SessionInput> sessions;
  std::vector<std::string> inputs = subject.input_files();
  auto add = [&](const std::string& file, identify::SessionKind kind, identify::DynamometerChannels ch) {
    std::cerr << "bodytwin: reading " << file << "\n";
    sessions.push_back({identify::read_dynamometer_session(file, ch), kind});
    for (const auto& w : sessions.back().session.warnings) std::cerr << "bodytwin: warning: " << file << ": " << w << "\n";
    inputs.push_back(file);
  };
  for (const auto& f : o.isokinetic) add(f, identify::SessionKind::Isokinetic, o.channels);
  for (const auto& f : o.isometric) add(f, identify::SessionKind::Isometric, o.channels);
  for (const auto& f : o.passive) add(f, identify::SessionKind::Passive, o.channels);
  if (sessions.empty())
    for (const auto& d : subject.dynamometer) {
      if (d.joint != joint_id) continue;
      identify::DynamometerChannels ch = o.channels;
      if (!d.angle_channel.empty()) ch.angle = d.angle_channel;
      if (!d.torque_channel.empty()) ch.torque = d.torque_channel;
      add(d.file, identify::SessionKind::Isokinetic, ch);
    }
  if (sessions.empty())
    throw InputError("--dynamometer: no sessions given and " + o.subject + " lists no dynamometer test for joint '" +
                     joint_id + "'");
  std::string data_source = "dynamometer:";
  for (const auto& s : sessions) data_source += " " + s.session.source;

  const auto start = population_pair(o, subject, dof);
  const auto fo = fit_options(o, subject);
  std::cerr << "bodytwin: fitting " << start[0].name << " and " << start[1].name << " (Ceres)\n";
  const identify::DynamometerFitResult fit = identify::fit_dynamometer(start, sessions, fo);
  for (const auto& w : fit.warnings) std::cerr << "bodytwin: warning: " << w << "\n";

  FullBodyMuscleOptions fb;
  fb.mass_kg = subject.mass_kg;
  fb.height_m = subject.stature_m;
  fb.leg_set = o.set;
  MuscleSet set = fullbody_muscle_set(fb);
  identify::apply_dynamometer_fit(set, fit, data_source);
  ensure_directory(o.outdir);
  write_file_atomic(o.outdir + "/muscles.json", identify::identified_set_json(set, fit, data_source).dump(2) + "\n",
                    inputs);
  write_file_atomic(o.outdir + "/torque_angle.svg", identify::torque_angle_svg(fit, sessions), inputs);
  write_file_atomic(o.outdir + "/torque_velocity.svg", identify::torque_velocity_svg(fit, sessions), inputs);
  write_file_atomic(o.outdir + "/fit_trace.svg", identify::fit_trace_svg(fit, sessions), inputs);

  std::cout << "Ceres: " << fit.summary.status << " after " << fit.summary.iterations << " iterations, cost "
            << std::setprecision(6) << fit.summary.initial_cost << " -> " << fit.summary.final_cost << " ("
            << fit.summary.message << ")\n";
  std::cout << fit.repetitions.size() << " repetitions, " << fit.samples << " samples; RMS error " << std::fixed
            << std::setprecision(2) << fit.rms_Nm << " N*m = " << 100 * fit.rms_relative() << " % of peak "
            << fit.peak_torque_Nm << " N*m\n";
  std::cout << "  muscle                       parameter              start       fitted    std.err  source\n";
  for (const auto& v : fit.values) {
    if (v.source == "fixed") continue;
    std::cout << "  " << std::left << std::setw(29) << v.muscle << std::setw(20) << v.name << std::right
              << std::setw(10) << std::setprecision(4) << v.start << std::setw(13) << v.value << std::setw(11) << v.se
              << "  " << v.source << "\n";
  }
  std::cout << "wrote " << o.outdir << "/{muscles.json, torque_angle.svg, torque_velocity.svg, fit_trace.svg}\n";
}

void setup(CLI::App& app) {
  auto o = std::make_shared<IdentifyOptions>();
  CLI::App* c = app.add_subcommand("identify-muscles",
                                   "Fit a person's torque-muscle pair to dynamometer sessions (Ceres)");
  c->add_option("--subject", o->subject, "subject YAML (mass, stature, sex; optional dynamometer list)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--dynamometer", o->isokinetic, "isokinetic sessions (C3D analog channels or CSV)")
      ->check(CLI::ExistingFile);
  c->add_option("--isometric", o->isometric, "isometric sessions (holds at several angles)")->check(CLI::ExistingFile);
  c->add_option("--passive", o->passive, "passive (relaxed) sessions")->check(CLI::ExistingFile);
  c->add_option("--joint", o->joint, "joint: knee, hip or ankle")
      ->capture_default_str()
      ->check(CLI::IsMember({"knee", "hip", "ankle"}));
  c->add_option("--side", o->side, "right or left")->capture_default_str()->check(CLI::IsMember({"right", "left"}));
  c->add_option("-o,--output", o->outdir, "output directory (created if missing)")->required();
  c->add_option("--set", o->set, "population start values and priors: anderson2007 or gymnast")
      ->capture_default_str()
      ->check(CLI::IsMember({"anderson2007", "gymnast"}));
  auto& ch = o->channels;
  c->add_option("--angle-channel", ch.angle, "angle channel/column")->capture_default_str();
  c->add_option("--torque-channel", ch.torque, "torque channel/column")->capture_default_str();
  c->add_option("--velocity-channel", ch.velocity, "velocity channel/column (default: differentiate the angle)");
  c->add_option("--time-column", ch.time, "CSV time column [s]")->capture_default_str();
  c->add_option("--rate", ch.rate_hz, "CSV sample rate [Hz] when there is no time column");
  c->add_option("--angle-unit", ch.angle_unit, "deg or rad (default: the file's, else deg)");
  c->add_option("--velocity-unit", ch.velocity_unit, "deg/s or rad/s (default: the file's, else deg/s)");
  c->add_option("--torque-unit", ch.torque_unit, "Nm, Nmm or kNm (default: the file's, else Nm)");
  c->add_option("--angle-sign", ch.angle_sign, "+1/-1: file angle direction vs flexion-positive q")
      ->capture_default_str()
      ->check(CLI::IsMember({1, -1}));
  c->add_option("--angle-offset-deg", o->angle_offset_deg, "subtracted from the signed file angle [deg]")
      ->capture_default_str();
  c->add_option("--torque-sign", ch.torque_sign, "+1/-1: file torque direction vs flexion-positive q")
      ->capture_default_str()
      ->check(CLI::IsMember({1, -1}));
  c->add_option("--filter-hz", ch.filter_hz, "zero-lag low-pass of angle and torque [Hz] (0 = none)")
      ->capture_default_str();
  c->add_option("--gravity", o->gravity,
                "limb (shank+foot from the subject, knee only), fit (needs --passive), none (already corrected)")
      ->capture_default_str()
      ->check(CLI::IsMember({"limb", "fit", "none"}));
  c->add_option("--limb-horizontal-deg", o->limb_horizontal_deg, "joint angle at which the limb is horizontal [deg]")
      ->capture_default_str();
  c->add_option("--gravity-sign", o->gravity_sign, "+1/-1: gravity turns the horizontal limb towards +q / -q")
      ->capture_default_str()
      ->check(CLI::IsMember({1, -1}));
  c->add_option("--prior-weight", o->prior_weight, "weight of the population priors (0 = none)")->capture_default_str();
  c->add_option("--torque-sd", o->torque_sd, "expected torque noise [N*m] (weighs data against priors)")
      ->capture_default_str();
  c->add_option("--fix", o->fix,
                "parameters to keep at the population value: tau_iso omega_max theta_peak active_angle_scale "
                "passive_angle_shift damping");
  c->add_option("--max-iterations", o->max_iterations, "Ceres iteration limit")->capture_default_str();
  c->footer(
      "Angles: flexion positive, 0 = straight knee (Anderson 2007); torque on the same axis. Writes OUTDIR/muscles.json\n"
      "(the subject's 66-muscle set with the fitted pair; every fitted value with its standard error and source),\n"
      "torque_angle.svg, torque_velocity.svg and fit_trace.svg (data vs fit). Prints the Ceres status as reported.\n"
      "Example:\n"
      "  bodytwin identify-muscles --subject data/sample_subject/subject.yaml \\\n"
      "      --dynamometer data/dynamometer/s35_MegaIsokinetic_EMG_Angle_Torque.c3d \\\n"
      "      --angle-sign -1 --angle-offset-deg -90 --torque-sign -1 --fix omega_max \\\n"
      "      --joint knee --side right -o out/identify");
  c->callback([o] { run(*o); });
}

const bool registered = register_command(&setup, 60);

}  // namespace
}  // namespace bodytwin::app
