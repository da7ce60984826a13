#pragma once
/// \file
/// A model with fewer DoFs made from a full one (e.g. the 39-DoF subject URDF
/// reduced to a sagittal-plane lifting model) by
/// - locking DoFs at given values: the body of a locked joint is welded to its
///   parent at that angle/position, its inertia merged into the nearest kept
///   ancestor (inertia welded to the world is dropped: it cannot move);
/// - removing bodies together with their subtrees (e.g. legs that are held
///   still and carry no load the task asks about).
///
/// Kept DoFs keep their names, axes and limits; kept body i gets the joint
/// frame X_T(i)·X_{λ(i)←anchor} so every pose of the reduced model equals the
/// full model's pose with the locked values. Markers move to their anchor body
/// (or are dropped with removed/world-welded bodies); segments name the body
/// that now carries them; joint groups and fixed frames are folded away.
///
/// Frames and units as in the full model (model/model.hpp): SI, body frames.

#include <map>
#include <string>
#include <vector>

#include "model/model.hpp"

namespace bodytwin::ocp {

struct ReduceOptions {
  std::vector<std::string> keep;                ///< DoFs that stay movable (names of the full model)
  std::map<std::string, double> locked_values;  ///< [rad | m] value of a locked DoF; absent = 0
  std::vector<std::string> remove_bodies;       ///< bodies removed with their subtrees
};

struct ReducedModel {
  Model model;
  /// For each body of the full model: the reduced body carrying it (-1: welded
  /// to the world or removed), and the transform anchor frame -> full body frame.
  std::vector<int> anchor;
  std::vector<Transform<double>> X_from_anchor;
  std::vector<bool> removed;  ///< per full body

  /// A point given in the frame of full-model body `full_body` [m], in the
  /// frame of its reduced anchor body. Throws ModelError if that body was
  /// removed or welded to the world.
  Eigen::Vector3d point_in_anchor(int full_body, const Eigen::Vector3d& p) const;
};

/// Throws ModelError naming an unknown DoF/body or a kept DoF inside a removed subtree.
ReducedModel reduce_model(const Model& full, const ReduceOptions& options);

}  // namespace bodytwin::ocp
