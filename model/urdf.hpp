#pragma once
/// \file
/// URDF import (through urdfdom) and export (tinyxml), including markers and
/// joint limits.
///
/// Mapping:
/// - revolute / continuous / prismatic joints -> movable bodies (continuous:
///   no position limits); fixed joints -> `Frame`s whose inertia is merged
///   into the movable body they hang from; a `floating` joint -> the 6-DoF
///   root group (root_tx..root_rotation, see model.hpp); planar -> rejected.
/// - Markers are exported as massless fixed child links named
///   `marker_<NAME>` (joint `marker_<NAME>_joint`, origin = marker position);
///   on import, massless fixed links with that prefix become markers again.
/// - bodytwin's anatomical joint groups and segments are kept in a
///   `<bodytwin version="1">` element under `<robot>` that other URDF tools
///   ignore: `<group name= dofs="a b c" order=/>`, `<segment name= link=/>`.
/// - Body order: movable joints in the order they appear in the file, with
///   every parent before its children, so export -> import keeps DoF order.
/// Units: URDF's own (m, kg, kg·m², rad, N·m, rad/s).

#include <string>
#include <vector>

#include "model/model.hpp"

namespace bodytwin {

struct UrdfOptions {
  /// How to treat the root link. Auto (default): a root link with mass gets a
  /// 6-DoF floating root (a free-flying robot or human), a massless root link
  /// (e.g. "world") is fixed. Fixed / Floating force either choice.
  enum class Base { Auto, Fixed, Floating } base = Base::Auto;
};

/// "auto", "fixed" or "floating" as a Base; `option` names the setting in the
/// InputError for any other text ("--base: 'x' is not one of auto, fixed, floating").
UrdfOptions::Base parse_urdf_base(const std::string& text, const std::string& option);

/// Parses a URDF document. `source` names it in error messages (file path).
/// Throws ParseError("<source>: ...") for malformed XML (with line number) or
/// XML nested more than 1000 deep, URDF that urdfdom rejects or could only
/// partly read (with urdfdom's reason), unsupported joint types, and
/// non-physical inertias; ModelError("<source>: link '<name>': ...") for a
/// mass or inertia that is not a finite number, is negative, or is implausible
/// for one link (above 10 000 kg or 10^6 kg·m²).
Model parse_urdf(const std::string& xml, const std::string& source, const UrdfOptions& options = {},
                 std::vector<std::string>* warnings = nullptr);

/// Reads and parses a URDF file.
Model load_urdf(const std::string& path, const UrdfOptions& options = {}, std::vector<std::string>* warnings = nullptr);

/// The URDF text of a model (numbers with 17 significant digits, exact round trip).
std::string to_urdf(const Model& model);

/// Writes `to_urdf(model)` to `path` atomically; refuses to overwrite any of `inputs`.
void save_urdf(const Model& model, const std::string& path, const std::vector<std::string>& inputs = {});

/// URDF roll-pitch-yaw (fixed axes x, y, z: R = Rz(yaw)·Ry(pitch)·Rx(roll)) of a rotation matrix.
Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& R);
Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy);

}  // namespace bodytwin
