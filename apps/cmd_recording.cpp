// `bodytwin inspect` and `bodytwin convert`: motion recordings (C3D, TRC, CSV)
// and OpenSim tables (.mot, .sto).
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/command_registry.hpp"
#include "calib/c3d.hpp"
#include "calib/filter.hpp"
#include "calib/gaps.hpp"
#include "calib/lab_frame.hpp"
#include "calib/opensim_loads.hpp"
#include "calib/opensim_table.hpp"
#include "calib/recording.hpp"
#include "calib/trc.hpp"
#include "core/error.hpp"

namespace bodytwin::app {
namespace {

using namespace bodytwin::calib;

struct InspectOptions {
  std::string file;
  bool json = false;
};

bool ends_with(const std::string& path, const std::string& ext) {
  std::string lower = path;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower.size() >= ext.size() && lower.compare(lower.size() - ext.size(), ext.size(), ext) == 0;
}

void inspect_table(const InspectOptions& o) {
  const OpenSimTable t = read_opensim_table(o.file);
  const std::string degrees = !t.in_degrees ? "not stated" : *t.in_degrees ? "yes" : "no";
  if (o.json) {
    nlohmann::json j;
    j["file"] = o.file;
    j["format"] = "opensim";
    j["name"] = t.name;
    j["rows"] = t.time.size();
    j["columns"] = t.labels;
    j["time_s"] = {t.time.front(), t.time.back()};
    j["in_degrees"] = degrees;
    j["header"] = t.header;
    j["warnings"] = t.warnings;
    std::cout << j.dump(2) << "\n";
    return;
  }
  for (const auto& w : t.warnings) std::cerr << "bodytwin: warning: " << w << "\n";
  std::cout << o.file << " (OpenSim table '" << t.name << "')\n"
            << "  rows: " << t.time.size() << " from " << std::fixed << std::setprecision(4) << t.time.front() << " to "
            << t.time.back() << " s, inDegrees: " << degrees << "\n"
            << "  columns: " << t.labels.size() << "\n";
  for (const auto& l : t.labels) std::cout << "    " << l << "\n";
}

nlohmann::json plate_json(const Recording& rec, const ForcePlate& fp) {
  nlohmann::json ch = nlohmann::json::array();
  for (int c : fp.channels) ch.push_back(rec.analogs[static_cast<std::size_t>(c)].label);
  nlohmann::json corners = nlohmann::json::array();
  for (int c = 0; c < 4; ++c) corners.push_back({fp.corners(0, c), fp.corners(1, c), fp.corners(2, c)});
  return {{"type", fp.type},
          {"channels", ch},
          {"corners_m", corners},
          {"origin_m", {fp.origin.x(), fp.origin.y(), fp.origin.z()}},
          {"normal", {fp.normal.x(), fp.normal.y(), fp.normal.z()}},
          {"peak_vertical_force_N", fp.peak_normal_force()}};
}

void run_inspect(const InspectOptions& o) {
  if (is_opensim_table_path(o.file)) return inspect_table(o);
  const Recording rec = read_recording(o.file);
  const GapReport gaps = gap_report(rec);
  if (o.json) {
    nlohmann::json j;
    j["file"] = o.file;
    j["format"] = rec.format;
    j["points"] = rec.markers.size();
    j["frames"] = rec.frames();
    j["first_frame"] = rec.first_frame;
    j["point_rate"] = rec.point_rate;
    j["analog_channels"] = rec.analogs.size();
    j["analog_rate"] = rec.analog_rate;
    j["units"] = rec.source_units;
    j["marker_names"] = nlohmann::json::array();
    for (const auto& m : rec.markers) j["marker_names"].push_back(m.name);
    j["analog"] = nlohmann::json::array();
    for (const auto& a : rec.analogs)
      j["analog"].push_back({{"label", a.label}, {"unit", a.unit}, {"description", a.description}});
    j["events"] = nlohmann::json::array();
    for (const auto& e : rec.events)
      j["events"].push_back({{"label", e.label}, {"context", e.context}, {"time", e.time}});
    j["force_plates"] = nlohmann::json::array();
    for (const auto& fp : rec.force_plates) j["force_plates"].push_back(plate_json(rec, fp));
    j["missing_point_frames"] = gaps.missing_samples;
    j["gaps"] = nlohmann::json::object();
    for (const auto& g : gaps.markers)
      if (g.missing > 0)
        j["gaps"][g.marker] = {{"missing", g.missing}, {"gaps", g.gaps.size()}, {"longest", g.longest}};
    j["warnings"] = rec.warnings;
    std::cout << j.dump(2) << "\n";
    return;
  }
  for (const auto& w : rec.warnings) std::cerr << "bodytwin: warning: " << w << "\n";
  std::cout << o.file << " (" << rec.format << ")\n"
            << "  markers: " << rec.markers.size() << ", frames: " << rec.frames() << " from frame " << rec.first_frame
            << " at " << rec.point_rate << " Hz (" << std::fixed << std::setprecision(3)
            << (rec.frames() ? rec.time[rec.frames() - 1] - rec.time[0] : 0.0) << " s), file units " << rec.source_units
            << " (shown in m)\n";
  std::cout << "  missing samples: " << gaps.missing_samples << " of "
            << rec.markers.size() * static_cast<std::size_t>(rec.frames()) << "\n";
  for (const auto& g : gaps.markers) {
    std::cout << "    " << std::left << std::setw(16) << g.marker << std::right;
    if (g.missing == 0)
      std::cout << " complete\n";
    else
      std::cout << " " << g.missing << " missing in " << g.gaps.size() << " gaps (longest " << g.longest << ")\n";
  }
  std::cout << "  analog channels: " << rec.analogs.size();
  if (!rec.analogs.empty()) std::cout << " at " << std::setprecision(1) << rec.analog_rate << " Hz";
  std::cout << "\n";
  for (const auto& a : rec.analogs) std::cout << "    " << a.label << " [" << a.unit << "]\n";
  std::cout << "  force plates: " << rec.force_plates.size() << "\n";
  for (std::size_t p = 0; p < rec.force_plates.size(); ++p)
    std::cout << "    " << p + 1 << ": type " << rec.force_plates[p].type << ", peak vertical force "
              << std::setprecision(1) << plate_json(rec, rec.force_plates[p])["peak_vertical_force_N"].get<double>()
              << " N\n";
  std::cout << "  events: " << rec.events.size() << "\n";
  for (const auto& e : rec.events)
    std::cout << "    " << std::setprecision(3) << e.time << " s  " << e.label
              << (e.context.empty() ? "" : " (" + e.context + ")") << "\n";
}

struct ConvertOptions {
  std::string input, output;
  double filter_hz = 0;
  int filter_order = 4;
  Eigen::Index fill_gaps = 0;
  std::vector<std::string> clusters;
  double resample_hz = 0;
  std::string units;
  std::string c3d_storage = "source";
  std::string rotate;  ///< lab rotation, e.g. "x:90" (calib/lab_frame.hpp)
};

/// An OpenSim table in, the same table out in OpenSim 4's layout (an old
/// SIMM header upgraded); nothing else applies to a table.
void convert_table(const ConvertOptions& o) {
  if (!is_opensim_table_path(o.output))
    throw InputError(o.output + ": an OpenSim table converts to .mot or .sto; give such an output");
  if (o.fill_gaps > 0 || !o.clusters.empty() || o.filter_hz > 0 || o.resample_hz > 0 || !o.rotate.empty())
    throw InputError(o.input +
                     ": --fill-gaps, --cluster, --filter, --resample and --rotate apply to recordings, "
                     "not to OpenSim tables");
  std::error_code ec;
  if (std::filesystem::equivalent(o.input, o.output, ec))
    throw InputError(o.output + ": is the input; write the converted table to another file");
  const OpenSimTable t = read_opensim_table(o.input);
  for (const auto& w : t.warnings) std::cerr << "bodytwin: warning: " << w << "\n";
  write_opensim_table(t, o.output);
  std::cerr << "bodytwin: wrote " << o.output << " (" << t.labels.size() << " columns, " << t.time.size() << " rows)\n";
}

void run_convert(const ConvertOptions& o) {
  if (is_opensim_table_path(o.input)) return convert_table(o);
  const Eigen::Matrix3d lab =
      o.rotate.empty() ? Eigen::Matrix3d::Identity() : parse_lab_rotation(o.rotate, "--rotate");  // before any work
  Recording rec = read_recording(o.input);
  for (const auto& w : rec.warnings) std::cerr << "bodytwin: warning: " << w << "\n";
  if (o.fill_gaps > 0 || !o.clusters.empty()) {
    GapFillOptions g;
    g.max_gap = o.fill_gaps;
    for (const auto& c : o.clusters) {
      std::vector<std::string> names;
      std::stringstream s(c);
      for (std::string n; std::getline(s, n, ',');)
        if (!n.empty()) names.push_back(n);
      if (names.size() < 4)
        throw InputError("--cluster '" + c + "': list at least 4 markers of one segment, comma separated");
      for (const auto& n : names)
        if (rec.find_marker(n) < 0) throw InputError("--cluster: " + o.input + " has no marker '" + n + "'");
      g.clusters.push_back(names);
    }
    std::cerr << "bodytwin: " << fill_gaps(rec, g).brief() << "\n";
  }
  if (o.filter_hz > 0) {
    ButterworthOptions b;
    b.cutoff_hz = o.filter_hz;
    b.order = o.filter_order;
    filter_recording(rec, b);
    std::cerr << "bodytwin: low-pass filtered markers at " << o.filter_hz << " Hz (zero-lag Butterworth, order "
              << o.filter_order << ")\n";
  }
  if (o.resample_hz > 0) rec = resample(rec, o.resample_hz);
  if (!o.rotate.empty()) rotate_lab(rec, lab);
  auto ends = [&](const std::string& e) { return ends_with(o.output, e); };
  if (is_opensim_table_path(o.output)) {
    const OpenSimTable grf = ground_reaction_table(rec);
    write_opensim_table(grf, o.output);
    std::cerr << "bodytwin: wrote " << o.output << " (ground reactions of " << rec.force_plates.size() << " plates at "
              << rec.analog_rate << " Hz, OpenSim external-loads layout)\n";
    return;
  }
  if (ends(".trc")) {
    TrcWriteOptions t;
    t.units = o.units;
    write_trc(rec, o.output, t);
  } else if (ends(".c3d")) {
    C3DWriteOptions c;
    if (o.c3d_storage == "float")
      c.storage = C3DWriteOptions::Storage::Float;
    else if (o.c3d_storage == "integer")
      c.storage = C3DWriteOptions::Storage::Integer;
    else if (o.c3d_storage != "source")
      throw InputError("--c3d-storage: '" + o.c3d_storage + "' is not source, float or integer");
    write_c3d(rec, o.output, c);
  } else {
    write_recording(rec, o.output);
  }
  std::cerr << "bodytwin: wrote " << o.output << " (" << rec.markers.size() << " markers, " << rec.frames()
            << " frames at " << rec.point_rate << " Hz)\n";
}

void setup(CLI::App& app) {
  auto in = std::make_shared<InspectOptions>();
  CLI::App* ci = app.add_subcommand(
      "inspect",
      "Summarise a motion recording (C3D, TRC or CSV: markers, gaps, analog, plates, events) or an OpenSim table");
  ci->add_option("file", in->file, "recording (.c3d, .trc, .csv) or OpenSim table (.mot, .sto)")
      ->required()
      ->check(CLI::ExistingFile);
  ci->add_flag(
      "--json", in->json,
      "print JSON: points, frames, first_frame, point_rate (Hz), analog_channels, analog_rate (Hz), units (file "
      "length unit), marker_names, analog, events [{label, context, time (s)}], force_plates (corners/origin in m, "
      "normal: the plate's upward unit normal in the lab, peak vertical force in N along that normal), "
      "missing_point_frames (missing marker samples), gaps, warnings");
  ci->footer("Example:\n  bodytwin inspect data/c3d/walking5.c3d\n  bodytwin inspect data/trc/Knee.trc --json");
  ci->callback([in] { run_inspect(*in); });

  auto cv = std::make_shared<ConvertOptions>();
  CLI::App* cc = app.add_subcommand(
      "convert",
      "Convert a recording between C3D, TRC and CSV (filling gaps, filtering, resampling, rotating the lab), or "
      "write its ground reactions as an OpenSim .mot");
  cc->add_option("input", cv->input, "input recording (.c3d, .trc, .csv) or OpenSim table (.mot, .sto)")
      ->required()
      ->check(CLI::ExistingFile);
  cc->add_option("output", cv->output,
                 "output: a recording (.c3d, .trc, .csv), or .mot/.sto: the ground reactions of a C3D's force plates "
                 "as OpenSim external loads (N, m, N·m; an OpenSim table in: the same table); never the input")
      ->required();
  cc->add_option("--rotate", cv->rotate,
                 "rotate the lab frame: rotations about the lab axes in degrees, in order, e.g. x:90 (y-up to z-up), "
                 "x:-90 (z-up to OpenSim's y-up), z:180 (a walk along -x goes along +x)");
  cc->add_option("--fill-gaps", cv->fill_gaps, "bridge interior gaps up to N frames with cubic splines")
      ->check(CLI::NonNegativeNumber);
  cc->add_option(
      "--cluster", cv->clusters,
      "markers of one rigid segment, comma separated (>= 4); fills any gap of one of them from >= 3 visible others "
      "(repeatable)");
  cc->add_option("--filter", cv->filter_hz, "zero-lag Butterworth low-pass cut-off [Hz] for markers (e.g. 6)")
      ->check(CLI::PositiveNumber);
  cc->add_option("--filter-order", cv->filter_order, "order of the zero-lag filter (even)")->capture_default_str();
  cc->add_option("--resample", cv->resample_hz, "new point rate [Hz] (markers by cubic spline, analog linearly)")
      ->check(CLI::PositiveNumber);
  cc->add_option("--units", cv->units, "TRC output length unit: mm or m (default: the input's if mm or m, else mm)");
  cc->add_option("--c3d-storage", cv->c3d_storage, "C3D output storage: source, float or integer")
      ->capture_default_str();
  cc->footer(
      "Processing order: gap filling, filtering, resampling. CSV layout: see calib/csv_markers.hpp (metres).\n"
      "Example:\n  bodytwin convert data/c3d/walking5.c3d out/walking5.trc --fill-gaps 10 --filter 6\n"
      "  bodytwin convert data/c3d/walking5.c3d out/walking5_grf.mot --rotate x:-90   (OpenSim external loads)\n"
      "  bodytwin convert data/c3d/walking5.c3d out/walking5.csv --cluster LASI,RASI,LPSI,RPSI --resample 100");
  cc->callback([cv] { run_convert(*cv); });
}

const bool registered = register_command("inspect", &setup);  // adds inspect and convert

}  // namespace
}  // namespace bodytwin::app
