#pragma once
/// \file
/// The sections of the HTML report (report.hpp), each built from the JSON
/// outputs of one step. A section function returns "" when its step did not
/// run for this subject.

#include <string>

#include "apps/pipeline/report.hpp"

namespace bodytwin::pipeline {

/// Heading of the section with this anchor.
std::string section_title(const std::string& anchor);

std::string subject_section(const ReportData& d);
std::string joint_centre_section(const ReportData& d);
std::string muscle_section(const ReportData& d);
std::string identification_section(const ReportData& d);  ///< fitted pair: values ± SE, fit plots
std::string segment_section(const ReportData& d);
std::string mri_section(const ReportData& d);
std::string view_section(const ReportData& d);
std::string exoskeleton_section(const ReportData& d);  ///< report_exoskeleton.cpp
std::string motion_section(const ReportData& d);       ///< report_motion.cpp

/// The subject file's `provenance` note of a step's data (mri.provenance,
/// muscle_identification.provenance) as a highlighted line, "" without one.
std::string provenance_note(const ReportData& d, const std::string& step);

/// The step SVGs "STEP/PREFIX*.svg" (name order) inlined in a <div class="plots">
/// (XML declarations removed); "" if there are none.
std::string inline_plots(const ReportData& d, const std::string& step, const std::string& prefix);

/// A table cell with a number from an output: <td class="num" data-src=
/// "FILE#POINTER" data-value="%.17g">%.<decimals>f</td>; "–" if absent. With
/// `scale` (e.g. 1000 for m -> mm) the cell shows value × scale and says so
/// in data-scale; data-value stays the file's number.
std::string num_cell(const ReportData& d, const std::string& file, const std::string& pointer, int decimals,
                     double scale = 1);

}  // namespace bodytwin::pipeline
