#pragma once
/// \file
/// A motion (generalized coordinates over time) as bodytwin's tools exchange
/// it: an OpenSim motion (.mot/.sto; rotations in degrees when inDegrees=yes)
/// or the SI CSV `bodytwin ik` writes (`time,<dof>,...`, rad and m), both
/// held as an OpenSimTable (calib/opensim_table.hpp).

#include <string>
#include <string_view>

#include "calib/opensim_table.hpp"
#include "model/model.hpp"

namespace bodytwin::calib {

/// Reads a .mot/.sto (OpenSim) or .csv (SI) motion. Throws ParseError naming
/// the line for a missing `time` column, a short row or a cell that is not a
/// number (NaN is allowed: a frame IK did not solve).
OpenSimTable read_motion_table(const std::string& path);

/// Parses the text of a motion CSV (`time,<dof>,...`); `source` names it in
/// messages. Throws ParseError as read_motion_table does.
OpenSimTable parse_motion_csv(std::string_view text, const std::string& source);

/// The CSV text: `time,<label>,...`, one row per sample, numbers that read back exactly.
std::string motion_csv_text(const OpenSimTable& motion);

/// The table's values for the model's revolute DoFs in radians (divides by
/// 180/π when the table is in degrees); other columns as they are.
void to_radians(OpenSimTable& motion, const Model& model);

}  // namespace bodytwin::calib
