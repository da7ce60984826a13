#pragma once
/// \file
/// Numbers as text, the one way every folder formats them (messages, JSON
/// side files, CSV, URDF, SVG). Independent of the C++ locale; the printf
/// forms assume the "C" numeric locale, which bodytwin never changes.

#include <string>

namespace bodytwin {

/// Shortest text that reads back to exactly `v` ("NaN" for NaN): data files.
std::string format_number(double v);

/// `v` with at most `digits` significant digits, as printf's %.*g ("0.1",
/// "1.5e+06", "inf"): messages and labels, where a reader wants few digits.
std::string format_significant(double v, int digits);

/// `v` with exactly `decimals` digits after the point, as printf's %.*f:
/// coordinates in SVG drawings.
std::string format_fixed(double v, int decimals);

/// "frame N (0-based; N + 1 in Nexus and the C3D's own count)": how messages
/// show a frame index, since bodytwin's frame keys count from 0 while C3D
/// files and Vicon Nexus count from 1.
std::string frame_text(long index);

}  // namespace bodytwin
