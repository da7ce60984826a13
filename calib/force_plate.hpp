#pragma once
/// \file
/// Force plates of a C3D recording (FORCE_PLATFORM group, plate types 1-4;
/// C3D User Guide, "Force platform parameters") turned into the ground
/// reaction wrench in the lab frame.
///
/// Plate frame: x along (c1 + c4) - (c2 + c3), y along (c1 + c2) - (c3 + c4),
/// z = x × y, from the CORNERS c1..c4 (lab frame). FORCE_PLATFORM:ORIGIN is
/// the vector from the transducer origin to the centre of the working surface,
/// in the plate frame (so its z is negative for a transducer below the
/// surface in a z-down plate frame). With the load on the plate F and the
/// moment M about the transducer origin (plate frame), the centre of pressure
/// on the surface z = ORIGIN.z solves M = p × F + (0, 0, Tz):
///   px = (ORIGIN.z Fx - My) / Fz,  py = (ORIGIN.z Fy + Mx) / Fz,
///   Tz = Mz - px Fy + py Fx.
/// Type 1 gives (Fx, Fy, Fz, px, py, Tz) directly; type 2 (Fx..Mz); type 3
/// (Kistler: fx12 fx34 fy14 fy23 fz1..fz4 with sensor offsets a = ORIGIN.x,
/// b = ORIGIN.y); type 4 is type 2 after multiplying the six channels by
/// CAL_MATRIX.
///
/// The channels hold the plate's reaction on the subject in the plate frame
/// (every vendor file here: Fz ≈ -body weight in stance with a z-down plate
/// frame), so the lab-frame ground reaction is R·F with R = [x y z]. Negating
/// F and M together leaves the COP formula unchanged.
/// ORIGIN.z > 0 (Vicon's sign, see c3d.org sample02) is negated with a warning.

#include "calib/c3d.hpp"
#include "calib/recording.hpp"

namespace bodytwin::calib {

/// Fills rec.force_plates from rec.parameters (FORCE_PLATFORM) and
/// rec.analogs. `length_unit` converts CORNERS/ORIGIN (POINT:UNITS) to
/// metres. Plates that cannot be computed (unknown type, channel out of
/// range) are skipped with a warning in rec.warnings.
void compute_force_plates(Recording& rec, const ForcePlateOptions& options, double length_unit);

/// Factor to N·m for a moment unit ("Nmm", "N.mm", "Nm", "N*m", case-insensitive); 0 if unknown.
double moment_unit_to_newton_metres(const std::string& unit);

}  // namespace bodytwin::calib
