#pragma once
/// \file
/// How long computations say what they are doing. Libraries never print: a
/// solver, a fit or a reader reports lines to the Progress its caller passes
/// in, and the command line renders them (on stderr, or as one line per solve
/// in `bodytwin run`); tests and scripts collect or drop them.
///
///   ocp::SolverOptions so;
///   so.progress = [](const std::string& line) { std::cerr << line << "\n"; };

#include <algorithm>
#include <functional>
#include <string>

namespace bodytwin {

/// Receives one line (no trailing newline). Empty: report nothing.
using Progress = std::function<void(const std::string& line)>;

/// Sends `line` to `progress` if there is one.
inline void report(const Progress& progress, const std::string& line) {
  if (progress) progress(line);
}

/// Sends each non-empty line of a multi-line `text` (a solver's report).
inline void report_lines(const Progress& progress, const std::string& text) {
  if (!progress) return;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    if (end > at) progress(text.substr(at, end - at));
    at = end + 1;
  }
}

}  // namespace bodytwin
