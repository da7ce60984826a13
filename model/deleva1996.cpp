#include "model/deleva1996.hpp"

#include <algorithm>
#include <cctype>

#include "core/error.hpp"

namespace bodytwin {

namespace {
// Table 4 of de Leva 1996; alternative endpoint rows reuse the segment's mass.
const std::vector<DeLevaRow> kMale = {
    {"head", "VERT-MIDG", 6.94, 59.76, 36.2, 37.6, 31.2, 203.3},
    {"trunk", "SUPR-MIDH", 43.46, 44.86, 37.2, 34.7, 19.1, 531.9},
    {"upper_trunk", "SUPR-XYPH", 15.96, 29.99, 71.6, 45.4, 65.9, 170.7},
    {"middle_trunk", "XYPH-OMPH", 16.33, 45.02, 48.2, 38.3, 46.8, 215.5},
    {"lower_trunk", "OMPH-MIDH", 11.17, 61.15, 61.5, 55.1, 58.7, 145.7},
    {"upper_arm", "SJC-EJC", 2.71, 57.72, 28.5, 26.9, 15.8, 281.7},
    {"forearm", "EJC-WJC", 1.62, 45.74, 27.6, 26.5, 12.1, 268.9},
    {"hand", "WJC-MET3", 0.61, 79.00, 62.8, 51.3, 40.1, 86.2},
    {"thigh", "HJC-KJC", 14.16, 40.95, 32.9, 32.9, 14.9, 422.2},
    {"shank", "KJC-LMAL", 4.33, 44.59, 25.5, 24.9, 10.3, 434.0},
    {"foot", "HEEL-TTIP", 1.37, 44.15, 25.7, 24.5, 12.4, 258.1},
    {"head", "VERT-CERV", 6.94, 50.02, 30.3, 31.5, 26.1, 242.9},
    {"trunk", "CERV-MIDH", 43.46, 51.38, 32.8, 30.6, 16.9, 603.3},
    {"trunk", "MIDS-MIDH", 43.46, 43.10, 38.4, 35.8, 19.7, 515.5},
    {"upper_trunk", "CERV-XYPH", 15.96, 50.66, 50.5, 32.0, 46.5, 242.1},
    {"forearm", "EJC-STYL", 1.62, 46.08, 27.8, 26.7, 12.2, 266.9},
    {"hand", "WJC-DAC3", 0.61, 36.24, 28.8, 23.5, 18.4, 187.9},
    {"hand", "STYL-DAC3", 0.61, 36.91, 28.5, 23.3, 18.2, 189.9},
    {"hand", "STYL-MET3", 0.61, 79.48, 61.4, 50.2, 39.2, 88.2},
    {"shank", "KJC-AJC", 4.33, 43.95, 25.1, 24.6, 10.2, 440.3},
    {"shank", "KJC-SPHY", 4.33, 45.24, 25.8, 25.3, 10.5, 427.7},
};
const std::vector<DeLevaRow> kFemale = {
    {"head", "VERT-MIDG", 6.68, 58.94, 33.0, 35.9, 31.8, 200.2},
    {"trunk", "SUPR-MIDH", 42.57, 41.51, 35.7, 33.9, 17.1, 529.3},
    {"upper_trunk", "SUPR-XYPH", 15.45, 20.77, 74.6, 50.2, 71.8, 142.5},
    {"middle_trunk", "XYPH-OMPH", 14.65, 45.12, 43.3, 35.4, 41.5, 205.3},
    {"lower_trunk", "OMPH-MIDH", 12.47, 49.20, 43.3, 40.2, 44.4, 181.5},
    {"upper_arm", "SJC-EJC", 2.55, 57.54, 27.8, 26.0, 14.8, 275.1},
    {"forearm", "EJC-WJC", 1.38, 45.59, 26.1, 25.7, 9.4, 264.3},
    {"hand", "WJC-MET3", 0.56, 74.74, 53.1, 45.4, 33.5, 78.0},
    {"thigh", "HJC-KJC", 14.78, 36.12, 36.9, 36.4, 16.2, 368.5},
    {"shank", "KJC-LMAL", 4.81, 44.16, 27.1, 26.7, 9.3, 432.3},
    {"foot", "HEEL-TTIP", 1.29, 40.14, 29.9, 27.9, 13.9, 228.3},
    {"head", "VERT-CERV", 6.68, 48.41, 27.1, 29.5, 26.1, 243.7},
    {"trunk", "CERV-MIDH", 42.57, 49.64, 30.7, 29.2, 14.7, 614.8},
    {"trunk", "MIDS-MIDH", 42.57, 37.82, 37.9, 36.1, 18.2, 497.9},
    {"upper_trunk", "CERV-XYPH", 15.45, 50.50, 46.6, 31.4, 44.9, 228.0},
    {"forearm", "EJC-STYL", 1.38, 45.92, 26.3, 25.9, 9.5, 262.4},
    {"hand", "WJC-DAC3", 0.56, 34.27, 24.4, 20.8, 15.4, 170.1},
    {"hand", "STYL-DAC3", 0.56, 35.02, 24.1, 20.6, 15.2, 172.0},
    {"hand", "STYL-MET3", 0.56, 75.34, 51.9, 44.3, 32.7, 79.9},
    {"shank", "KJC-AJC", 4.81, 43.52, 26.7, 26.3, 9.2, 438.6},
    {"shank", "KJC-SPHY", 4.81, 44.81, 27.5, 27.1, 9.4, 426.0},
};
}  // namespace

const std::vector<DeLevaRow>& deleva1996_table(Sex sex) { return sex == Sex::Male ? kMale : kFemale; }

const DeLevaRow& deleva1996_row(Sex sex, const std::string& segment, const std::string& endpoints) {
  std::string have;
  for (const auto& r : deleva1996_table(sex)) {
    if (r.segment != segment) continue;
    if (endpoints.empty() || r.endpoints == endpoints) return r;
    have += (have.empty() ? "" : ", ") + r.endpoints;
  }
  if (have.empty())
    throw InputError("De Leva 1996 has no segment '" + segment +
                     "' (use head, trunk, upper_trunk, middle_trunk, lower_trunk, upper_arm, forearm, hand, "
                     "thigh, shank, foot)");
  throw InputError("De Leva 1996 segment '" + segment + "' has no endpoints '" + endpoints + "' (available: " + have +
                   ")");
}

DeLevaReference deleva1996_reference(Sex sex) {
  return sex == Sex::Male ? DeLevaReference{1.741, 73.0} : DeLevaReference{1.735, 61.9};
}

Sex parse_sex(const std::string& s) {
  std::string l = s;
  std::transform(l.begin(), l.end(), l.begin(), [](unsigned char c) { return std::tolower(c); });
  if (l == "male" || l == "m") return Sex::Male;
  if (l == "female" || l == "f") return Sex::Female;
  throw InputError("sex '" + s + "' is not understood: use male or female");
}

const char* to_string(Sex s) { return s == Sex::Male ? "male" : "female"; }

}  // namespace bodytwin
