#pragma once
/// \file
/// Internal: a text table with a header row of column names, as the
/// dynamometer CSV and the inverse-dynamics CSV use. The separator (',', ';'
/// or tab) is taken from the header row; blank lines are skipped.

#include <string>
#include <string_view>
#include <vector>

namespace bodytwin::identify::detail {

struct CsvTable {
  std::string path;
  char sep = ',';
  std::vector<std::string> names;  ///< header cells, trimmed, as UTF-8 (textio::to_utf8)
  std::vector<std::string> rows;   ///< the non-blank lines after the header
  std::vector<long> line_numbers;  ///< 1-based file line of each row

  /// Index of column `name` (case-insensitive), or -1 when absent and `option`
  /// is null; else throws InputError naming the file, the column, the
  /// columns present and `option` (what to give instead).
  int column(const std::string& name, const char* option) const;
  /// The value of `column` (named `name`) in row `r`; throws InputError naming
  /// the file, line and column when it is not a number (blank or text), and
  /// when `finite` also for NaN and infinity.
  double number(std::size_t r, int column, const std::string& name, bool finite) const;
};

/// ASCII lower case (column names and units compare case-insensitively).
std::string lower_case(std::string s);

/// Reads `path`; throws InputError for an empty file.
CsvTable read_csv_table(const std::string& path);
/// The table in `text`; `path` names it in messages.
CsvTable parse_csv_table(std::string_view text, const std::string& path);

}  // namespace bodytwin::identify::detail
