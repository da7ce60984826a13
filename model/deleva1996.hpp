#pragma once
/// \file
/// De Leva (1996) segment inertia parameters (J Biomech 29(9):1223-1230,
/// Table 4), both sexes, every row including the alternative endpoint
/// definitions. Values are data in deleva1996.cpp, transcribed from the paper
/// (cross-checked against two independent public copies).
///
/// Convention for the radii of gyration (the paper leaves it implicit): r_sag
/// is about the sagittal = antero-posterior axis (segment x), r_trans about the
/// transverse = medio-lateral axis (segment y), r_long about the longitudinal
/// axis (segment z). The ratios in the table support this reading: the trunk
/// is wider than deep, and its r_sag (37.2 %) exceeds its r_trans (34.7 %).

#include <string>
#include <vector>

namespace bodytwin {

enum class Sex { Male, Female };

/// One row of Table 4 for one sex. Percentages as in the paper.
struct DeLevaRow {
  std::string segment;                        ///< "head", "trunk", "upper_trunk", "middle_trunk", "lower_trunk",
                                              ///< "upper_arm", "forearm", "hand", "thigh", "shank", "foot"
  std::string endpoints;                      ///< e.g. "VERT-MIDG"; alternative definitions have their own rows
  double mass_pct;                            ///< % of body mass
  double com_pct;                             ///< CM from the FIRST endpoint, % of segment length
  double r_sag_pct, r_trans_pct, r_long_pct;  ///< radii of gyration, % of segment length
  double length_mm;                           ///< mean length of the reference subjects
};

/// All rows for one sex (main rows first, then the alternative endpoints).
const std::vector<DeLevaRow>& deleva1996_table(Sex sex);

/// The row of `segment` with the given endpoints ("" = the main definition).
/// Throws InputError naming the segment and the available endpoint sets.
const DeLevaRow& deleva1996_row(Sex sex, const std::string& segment, const std::string& endpoints = "");

/// De Leva's reference subjects: stature [m] and mass [kg].
struct DeLevaReference {
  double stature_m;
  double mass_kg;
};
DeLevaReference deleva1996_reference(Sex sex);

Sex parse_sex(const std::string& s);  ///< "male"/"m"/"female"/"f" (case-insensitive)
const char* to_string(Sex s);

}  // namespace bodytwin
