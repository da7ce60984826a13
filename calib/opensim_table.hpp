#pragma once
/// \file
/// OpenSim's tables: motion (.mot) and storage (.sto) files, the format in
/// which labs exchange joint angles (IK), joint moments (ID) and ground
/// reactions (external loads) with OpenSim.
///
/// Layout (OpenSim's Storage and STOFileAdapter):
///   header lines up to a line `endheader`: the table's name first, then
///   `key=value` lines (`version=1`, `nRows=`, `nColumns=` counting the time
///   column, `inDegrees=yes|no`, `DataType=`, `DataRate=`, …) and, in the
///   old SIMM variant, `key value` lines (`datarows 73`, `datacolumns 165`,
///   `range 0.4 1.6`) and `#` comments;
///   a label row whose first label is `time`;
///   data rows of numbers, separated by tabs or blanks (OpenSim writes NaN
///   for a missing value).
/// Values are kept as the file holds them: `in_degrees` says whether the
/// rotational columns are in degrees; translations are in metres, forces in
/// N and moments in N·m unless the file says otherwise (OpenSim's own
/// force-plate extraction keeps the C3D's mm and N·mm).

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace bodytwin::calib {

struct OpenSimTable {
  std::string name;                           ///< the header's first line (e.g. "Inverse Dynamics")
  std::vector<std::string> labels;            ///< column labels after `time`
  std::vector<double> time;                   ///< [s], increasing
  Eigen::MatrixXd values;                     ///< rows = time samples, columns = labels; NaN = missing
  std::optional<bool> in_degrees;             ///< the header's inDegrees; absent in old files
  std::map<std::string, std::string> header;  ///< every `key=value` / `key value` header line
  std::vector<std::string> warnings;          ///< recoverable problems found while reading

  /// Column index of `label` (its first, if repeated), -1 if the table has none.
  int column(const std::string& label) const;
};

/// Parses the text of a .mot/.sto file; `where` names it in messages. Throws
/// ParseError naming the line for a missing `endheader` or label row, a
/// label row not starting with `time`, a row whose cell
/// count differs from the labels', a cell that is not a number (or is ±inf),
/// a time that does not increase, and a row count that differs from the
/// header's nRows/datarows (a truncated file). Repeated labels (old
/// OpenSim files name both feet's ground reactions alike) give a warning.
OpenSimTable parse_opensim_table(const std::string& text, const std::string& where);
OpenSimTable read_opensim_table(const std::string& path);

/// The table as OpenSim 4 writes it: name, `version=1`, `nRows`,
/// `nColumns`, `inDegrees` (when known), the other header entries, then
/// `endheader`, the tab-separated label row and rows of numbers that read
/// back exactly (NaN for missing). Throws InputError for labels and values
/// of different sizes or labels with blanks.
std::string opensim_table_text(const OpenSimTable& table);
/// True for a path ending in .mot or .sto (any case): an OpenSim table.
bool is_opensim_table_path(const std::string& path);

/// Writes opensim_table_text atomically (a temporary file renamed over `path`).
void write_opensim_table(const OpenSimTable& table, const std::string& path);

}  // namespace bodytwin::calib
