#pragma once
/// \file
/// The files `bodytwin scale` writes for a scaled subject (units SI; frames as
/// in calib/scaling.hpp and model/fullbody_template.hpp):
/// - model.urdf: the person's 39-DoF model with markers (model/urdf.hpp);
/// - segments.csv / segments.json: per segment its length [m], mass [kg],
///   centre of mass [m] and inertia about the centre of mass [kg·m²] in the
///   segment frame, and the source of each value;
/// - scaling.json: the subject, every length with its De Leva reference,
///   scale factor (value / reference) and source, the stature and mass
///   factors, the joint centres (static-trial lab frame) and how each was
///   found, the segments that used stature defaults, and the warnings;
/// - markers.csv: each placed marker, its segment, its position in the
///   segment frame [m] and its static-trial mean position [m, lab];
/// - model.svg: front view (y left, z up) of the model at q = 0: joint
///   centres joined by segment lines, and the markers.

#include <string>
#include <vector>

#include "calib/scaling.hpp"
#include "calib/subject.hpp"

namespace bodytwin::calib {

std::string segments_csv(const ScaledSubject& scaled);
std::string segments_json(const ScaledSubject& scaled);
std::string scaling_json(const SubjectDescription& subject, const ScaledSubject& scaled);
std::string markers_csv(const ScaledSubject& scaled);

/// The front view model_svg draws, at q = 0 in the model frame [m]: segment
/// lines as (y, z) polylines separated by NaN, and the markers.
struct FrontView {
  std::vector<double> line_y, line_z, marker_y, marker_z;
};
FrontView model_front_view(const ScaledSubject& scaled);
/// model.svg: the front view with the scaled person's stature as its height.
std::string model_svg(const ScaledSubject& scaled);

/// The six files write_scaling_outputs writes into `outdir`.
std::vector<std::string> scaling_output_files(const std::string& outdir);

/// Throws InputError, before any work, if `outdir` is a file or one of the six
/// outputs would overwrite one of the subject's input files (or is not a
/// regular file).
void check_scaling_outputs(const SubjectDescription& subject, const std::string& outdir);

/// Writes the six files into `outdir` (created if missing) atomically; checks
/// all six first (check_scaling_outputs), so a refusal writes none of them.
void write_scaling_outputs(const SubjectDescription& subject, const ScaledSubject& scaled, const std::string& outdir);

}  // namespace bodytwin::calib
