#pragma once
/// \file
/// What `bodytwin` and its MRI helper (`bodytwin-mri`, apps/mri/) both say of
/// the mri-inertia command: `bodytwin` lists it and hands its arguments to the
/// helper, which parses them (so `bodytwin mri-inertia --help` is the helper's).

namespace bodytwin::app {

inline constexpr const char* kMriInertiaName = "mri-inertia";
inline constexpr const char* kMriInertiaSummary =
    "Segment mass, centre of mass and inertia from a segmented MRI/CT label volume";

/// The pipeline's MRI step in the helper (hidden from the listing; apps/mri/cmd_mri_step.cpp).
inline constexpr const char* kMriStepName = "pipeline-mri-step";

}  // namespace bodytwin::app
