#pragma once
/// \file
/// Reading and writing text tables (TRC, CSV, dynamometer and motion CSV):
/// line splitting that accepts LF, CRLF and lone CR, cell splitting,
/// locale-independent number parsing that accepts every NaN spelling (NaN,
/// nan, NAN, -nan) and exponent notation, and the UTF-8 form of 8-bit text.

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

namespace bodytwin::textio {

/// The lines of `text` without their terminators (views into `text`).
std::vector<std::string_view> split_lines(std::string_view text);

/// Cells separated by `sep`; with sep == ' ' any run of blanks/tabs separates.
std::vector<std::string_view> split_cells(std::string_view line, char sep);

/// `s` without leading and trailing blanks (space, tab, CR).
std::string_view trim(std::string_view s);

/// `text` from an 8-bit file (C3D, TRC, CSV) as UTF-8, which every JSON, HTML
/// and SVG writer downstream needs. Valid UTF-8 is kept as it is; any other
/// string is Latin-1 (ISO 8859-1), the single-byte encoding lab software
/// writes (c3d.org sample 35 stores the degree sign as the byte 0xB0), and
/// each of its bytes becomes the code point of the same value. The whole
/// string is converted, not only its invalid bytes: a file is written in one
/// encoding, so a string with one byte that is not UTF-8 is Latin-1 throughout
/// (its "Ã·", bytes C3 B7, must not become the "÷" those bytes are in UTF-8).
/// Readers apply it to every name, unit and description they return.
std::string to_utf8(std::string_view text);

enum class CellKind { Number, Blank, Invalid };

/// Parses a numeric cell: blank -> Blank (value NaN), NaN spellings -> Number
/// with value NaN, "+1.5e-3" etc. -> Number; anything else -> Invalid.
CellKind parse_cell(std::string_view cell, double& value);

/// False for +-inf and for coordinates beyond 100 km, which no motion lab
/// records (a damaged cell such as 1e308 would otherwise smear through filters);
/// NaN (a missing sample) is plausible.
inline bool plausible_coordinate(double metres) { return std::isnan(metres) || std::abs(metres) <= 1e5; }

/// A single-precision sample `value` (in metres, as stored) as text in the
/// file's unit, `metres_per_unit` per unit: the shortest text from which a
/// reader (parse as double, times metres_per_unit, round to float) gets back
/// exactly `value`. Usually the float's own shortest text ("123.4567" mm, not
/// "123.45670318603516"); the double's when that one would not read back.
std::string format_sample(float value, double metres_per_unit);

}  // namespace bodytwin::textio
