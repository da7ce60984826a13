#pragma once
/// \file
/// The steps of `bodytwin run`, in order, and the JSON summaries they share.
///
/// Folders under OUTDIR (one per active step):
///   joint_centres/ joint_centres.json, residuals_<i>_<joint>.svg (when the
///              subject file lists functional trials; step_joint_centres.cpp)
///   scaling/   the files of `bodytwin scale` (calib/scaling_export.hpp):
///              model.urdf, segments.csv/.json (mass [kg], COM [m] and inertia
///              about the COM [kg·m²] in the segment frame, source of each
///              value), scaling.json, markers.csv, model.svg (step_scaling.cpp)
///   mri_inertia/ segments.json/.csv (scanned segments), merge.json/.csv (per
///              model segment: source, mass before/after, COM shift), model.urdf
///   muscles/   muscles.json (the 66 torque muscles), torque_<dof>.svg and
///              curves_<muscle>.svg (step_muscles.cpp)
///   muscle_identification/ muscles.json (the muscle set with the pair fitted
///              to the subject's dynamometer or motion data, SEs and sources),
///              the fit's SVGs (step_identify.cpp; with muscle_identification)
///   export/    model.urdf (the final personalised model), model.muscles.json
///              (its muscle set: the identified one when that step ran), model.json
///              (summary: DoFs, total mass, segments with source, markers and
///              joint centres in the world frame at q = 0 [m])
///   exoskeleton/ trajectories_{no_exo,exo}.csv, solver_*.json, design.json and
///              SVG plots of the lifting study (predict/lifting_study.hpp), when
///              the subject file has an `exoskeleton:` section
///   report/    report.html (self-contained; see report.hpp)
/// The subject file decides which steps are active (see each step's `wanted`).

#include <nlohmann/json.hpp>
#include <vector>

#include "apps/pipeline/step_graph.hpp"
#include "model/model.hpp"

namespace bodytwin::pipeline {

/// Every step of `bodytwin run`, in dependency order.
std::vector<Step> standard_steps();

Step joint_centres_step();  ///< step_joint_centres.cpp
Step scaling_step();        ///< step_scaling.cpp
Step mri_step();            ///< step_mri.cpp
Step motion_step();         ///< step_motion.cpp
Step muscles_step();        ///< step_muscles.cpp
Step identify_step();       ///< step_identify.cpp
Step export_step();
Step exoskeleton_step();  ///< step_exoskeleton.cpp
Step report_step();       ///< report.cpp

/// Segment table of a model: [{"name", "link", "mass_kg", "com_m", "inertia_com_kgm2", "source"}];
/// `source` is looked up by segment name in `sources` (default `default_source`).
nlohmann::json segment_table(const Model& model, const std::map<std::string, std::string>& sources,
                             const std::string& default_source);

/// Name of trial `trial`'s residual plot in joint_centres/.
std::string residual_plot_name(std::size_t trial, const std::string& joint);

/// The model.json summary written by the export step (see file comment).
nlohmann::json model_summary(const Model& model, const nlohmann::json& segments);

}  // namespace bodytwin::pipeline
