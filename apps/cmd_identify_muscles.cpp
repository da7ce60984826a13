// `bodytwin identify-muscles`: a person's torque-muscle parameters from
// dynamometer sessions (identify/dynamometer_fit.hpp) or inverse-dynamics
// trials (identify/inverse_dynamics_fit.hpp), run by
// identify/identification_job.hpp, written as their muscle-set JSON with
// standard errors, plus SVG plots of data vs fit.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "apps/command_registry.hpp"
#include "calib/subject.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "identify/identification_job.hpp"

namespace bodytwin::app {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

struct IdentifyOptions {
  std::string subject, outdir;
  std::vector<std::string> isokinetic, isometric, passive;
  identify::IdentificationJob job;
  identify::DynamometerChannels channels;
  double angle_offset_deg = 0;
};

void print_values(const std::vector<identify::FittedValue>& values) {
  std::cout << "  muscle                       parameter              start       fitted    std.err  source\n";
  for (const auto& v : values) {
    if (v.source == "fixed") continue;
    std::cout << "  " << std::left << std::setw(29) << v.muscle << std::setw(20) << v.name << std::right
              << std::setw(10) << std::setprecision(4) << v.start << std::setw(13) << v.value << std::setw(11);
    if (std::isfinite(v.se))
      std::cout << v.se;
    else
      std::cout << "n/a";
    std::cout << "  " << v.source << " (" << v.test << ")\n";
  }
}

void run(IdentifyOptions o) {
  const calib::SubjectDescription subject = calib::load_subject(o.subject);
  identify::IdentificationJob& job = o.job;
  const std::string joint_id = job.joint == "lumbar" ? job.joint : job.joint + (job.side == "right" ? "_r" : "_l");
  o.channels.angle_offset = o.angle_offset_deg * kDegToRad;
  job.motion.angle_sign = o.channels.angle_sign;
  job.motion.torque_sign = o.channels.torque_sign;
  job.motion.angle_offset = o.channels.angle_offset;
  for (const auto& f : o.isokinetic) job.sessions.push_back({f, identify::SessionKind::Isokinetic, o.channels});
  for (const auto& f : o.isometric) job.sessions.push_back({f, identify::SessionKind::Isometric, o.channels});
  for (const auto& f : o.passive) job.sessions.push_back({f, identify::SessionKind::Passive, o.channels});
  if (job.sessions.empty() && job.inverse_dynamics.empty())
    for (const auto& d : subject.dynamometer) {
      if (d.joint != joint_id) continue;
      identify::DynamometerChannels ch = o.channels;
      if (!d.angle_channel.empty()) ch.angle = d.angle_channel;
      if (!d.torque_channel.empty()) ch.torque = d.torque_channel;
      job.sessions.push_back({d.file, identify::SessionKind::Isokinetic, ch});
    }
  if (job.sessions.empty() && job.inverse_dynamics.empty())
    throw InputError("--dynamometer: no sessions given and " + o.subject + " lists no dynamometer test for joint '" +
                     joint_id + "'");
  if (!job.sessions.empty() && !job.inverse_dynamics.empty())
    throw InputError("--inverse-dynamics: give either motion files or dynamometer sessions, not both");
  std::vector<std::string> inputs = subject.input_files();
  for (const auto& s : job.sessions) inputs.push_back(s.path);
  inputs.insert(inputs.end(), job.inverse_dynamics.begin(), job.inverse_dynamics.end());

  const identify::IdentificationOutput out = identify::run_identification(
      subject, job, [](const std::string& line) { std::cerr << "bodytwin: " << line << "\n"; });
  for (const auto& w : out.warnings) std::cerr << "bodytwin: warning: " << w << "\n";
  ensure_directory(o.outdir);
  std::string names;
  for (const auto& [name, content] : out.files) {
    write_file_atomic(o.outdir + "/" + name, content, inputs);
    names += (names.empty() ? "" : ", ") + name;
  }
  for (const auto& l : out.lines) std::cout << l << "\n";
  print_values(out.values);
  std::cout << "wrote " << o.outdir << "/{" << names << "}\n";
}

void setup(CLI::App& app) {
  auto o = std::make_shared<IdentifyOptions>();
  CLI::App* c = app.add_subcommand(
      "identify-muscles",
      "Fit a person's torque-muscle pair to dynamometer sessions or inverse-dynamics motion trials (Ceres)");
  c->add_option("--subject", o->subject, "subject YAML (mass, stature, sex; optional dynamometer list)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--dynamometer", o->isokinetic, "isokinetic sessions (C3D analog channels or CSV)")
      ->check(CLI::ExistingFile);
  c->add_option("--isometric", o->isometric, "isometric sessions (holds at several angles)")->check(CLI::ExistingFile);
  c->add_option("--passive", o->passive, "passive (relaxed) sessions")->check(CLI::ExistingFile);
  c->add_option(
       "--inverse-dynamics", o->job.inverse_dynamics,
       "motion trials instead of dynamometer sessions: CSV with header time,q_DOF,qdot_DOF,tau_DOF (see below)")
      ->check(CLI::ExistingFile);
  c->add_option("--joint", o->job.joint,
                "joint: knee, hip, ankle or lumbar (the trunk's lumbar_flexion; --side does not apply)")
      ->capture_default_str()
      ->check(CLI::IsMember({"knee", "hip", "ankle", "lumbar"}));
  c->add_option("--side", o->job.side, "right or left")->capture_default_str()->check(CLI::IsMember({"right", "left"}));
  c->add_option("-o,--output", o->outdir, "output directory (created if missing)")->required();
  c->add_option("--set", o->job.set, "population start values and priors: anderson2007 or gymnast")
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
  c->add_option("--angle-sign", ch.angle_sign,
                "+1/-1: file angle (and motion velocity) direction vs flexion-positive q")
      ->capture_default_str()
      ->check(CLI::IsMember({1, -1}));
  c->add_option("--angle-offset-deg", o->angle_offset_deg, "subtracted from the signed file angle [deg]")
      ->capture_default_str();
  c->add_option("--torque-sign", ch.torque_sign, "+1/-1: file torque direction vs flexion-positive q")
      ->capture_default_str()
      ->check(CLI::IsMember({1, -1}));
  c->add_option("--filter-hz", ch.filter_hz, "zero-lag low-pass of angle and torque [Hz] (0 = none)")
      ->capture_default_str();
  c->add_option(
       "--gravity", o->job.gravity,
       "limb (the leg below the knee or hip, from the subject), fit (needs --passive), none (already corrected)")
      ->capture_default_str()
      ->check(CLI::IsMember({"limb", "fit", "none"}));
  c->add_option("--limb-horizontal-deg", o->job.limb_horizontal_deg,
                "joint angle at which the limb is horizontal [deg]")
      ->capture_default_str();
  c->add_option("--gravity-sign", o->job.gravity_sign, "+1/-1: gravity turns the horizontal limb towards +q / -q")
      ->capture_default_str()
      ->check(CLI::IsMember({1, -1}));
  c->add_option("--prior-weight", o->job.prior_weight, "weight of the population priors (0 = none)")
      ->capture_default_str();
  c->add_option("--torque-sd", o->job.torque_sd, "expected torque noise [N*m] (weighs data against priors)")
      ->capture_default_str();
  c->add_option("--fix", o->job.fix,
                "parameters to keep at the population value: tau_iso omega_max theta_peak active_angle_scale "
                "passive_angle_shift damping");
  c->add_option("--max-iterations", o->job.max_iterations, "Ceres iteration limit")->capture_default_str();
  c->footer(
      "Angles: flexion positive, 0 = straight knee (Anderson 2007); torque on the same axis. Writes "
      "OUTDIR/muscles.json\n"
      "(the subject's 66-muscle set with the fitted pair; every fitted value with its standard error and source),\n"
      "torque_angle.svg, torque_velocity.svg and fit_trace.svg (data vs fit). Prints the Ceres status as reported.\n"
      "Example:\n"
      "  bodytwin identify-muscles --subject data/sample_subject/subject.yaml \\\n"
      "      --dynamometer data/dynamometer/s35_MegaIsokinetic_EMG_Angle_Torque.c3d \\\n"
      "      --angle-sign -1 --angle-offset-deg -90 --torque-sign -1 --fix omega_max \\\n"
      "      --joint knee --side right -o out/identify\n"
      "Motion (--inverse-dynamics FILE...): DoF = JOINT_flexion_r or _l (--joint, --side), or lumbar_flexion (--joint\n"
      "lumbar: start values and priors from the Gymnast set, whatever --set); the CSV needs columns\n"
      "time [s], q_DOF [rad], qdot_DOF [rad/s], tau_DOF [N*m] (header row; other columns ignored; --angle-sign,\n"
      "--angle-offset-deg and --torque-sign map the file's angles onto flexion-positive q). The pair DOF.extensor /\n"
      "DOF.flexor (start and "
      "prior: --set's JOINT_extension / JOINT_flexion) gets the smallest strength that produces every torque with\n"
      "activation <= 1 and passive <= required torque; writes muscles.json (each value's posterior SE and\n"
      "the identifiability test that decided its source) and inverse_dynamics.svg (required vs producible torque, "
      "activation over time). Example:\n"
      "  bodytwin identify-muscles --subject data/subjects/walking5.yaml --joint knee \\\n"
      "      --inverse-dynamics out/walking5/id/id.csv -o out/walking5/identify");
  c->callback([o] { run(*o); });
}

const bool registered = register_command("identify-muscles", &setup);

}  // namespace
}  // namespace bodytwin::app
