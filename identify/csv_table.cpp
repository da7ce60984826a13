#include "identify/csv_table.hpp"

#include <cctype>
#include <cmath>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/text.hpp"

namespace bodytwin::identify::detail {
std::string lower_case(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

CsvTable read_csv_table(const std::string& path) { return parse_csv_table(read_file(path), path); }

CsvTable parse_csv_table(std::string_view text, const std::string& path) {
  const auto lines = textio::split_lines(text);
  std::size_t first = 0;
  while (first < lines.size() && textio::trim(lines[first]).empty()) ++first;
  if (first == lines.size()) throw InputError(path + ": empty file; expected a header row of column names");
  CsvTable t;
  t.path = path;
  const std::string_view header = lines[first];
  t.sep = header.find(',') != std::string_view::npos ? ',' : header.find(';') != std::string_view::npos ? ';' : '\t';
  for (auto c : textio::split_cells(header, t.sep)) t.names.push_back(textio::to_utf8(textio::trim(c)));
  for (std::size_t l = first + 1; l < lines.size(); ++l) {
    if (textio::trim(lines[l]).empty()) continue;
    t.rows.emplace_back(lines[l]);
    t.line_numbers.push_back(static_cast<long>(l + 1));
  }
  return t;
}

int CsvTable::column(const std::string& name, const char* option) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (lower_case(names[i]) == lower_case(name)) return static_cast<int>(i);
  if (option == nullptr) return -1;
  std::string all;
  for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
  throw InputError(path + ": no column '" + name + "' (columns: " + all + "); " + option);
}

double CsvTable::number(std::size_t r, int column, const std::string& name, bool finite) const {
  const auto cells = textio::split_cells(rows[r], sep);
  double x = NAN;
  const bool ok = column >= 0 && column < static_cast<int>(cells.size()) &&
                  textio::parse_cell(textio::trim(cells[column]), x) == textio::CellKind::Number;
  if (!ok)
    throw InputError(path + ": line " + std::to_string(line_numbers[r]) + ": column '" + name +
                     "' is not a number; every row needs a value in each used column");
  if (finite && !std::isfinite(x))
    throw InputError(path + ": line " + std::to_string(line_numbers[r]) + ": column '" + name + "' is " +
                     std::string(textio::trim(cells[column])) + "; every sample must be a finite number");
  return x;
}

}  // namespace bodytwin::identify::detail
