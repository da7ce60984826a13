#pragma once
/// \file
/// One in-memory motion recording, whatever file it came from (C3D, TRC, CSV):
/// marker trajectories, analog channels, events, force plates and every
/// parameter the file carried.
///
/// Units and frames (SI inside, converted at the file boundary):
/// - marker positions in metres, in the lab frame of the file, NaN = missing;
/// - times in seconds; rates in Hz;
/// - analog channels in the unit the file states for them (`AnalogChannel::unit`,
///   e.g. "V", "N", "Nmm"), because channels carry arbitrary signals (EMG, angles);
/// - force-plate outputs in N, N·m and m, lab frame (see ForcePlate).
///
/// Readers never print: recoverable quirks of a file ("POINT:FRAMES says 450 but
/// the file holds 400 frames; reading 400") are collected in `warnings`, and
/// what cannot be read is thrown as ParseError naming the file and byte offset.
///
/// Text: every name, unit and description a reader returns is UTF-8 (the
/// files' 8-bit text is read as Latin-1 where it is not UTF-8, see
/// textio::to_utf8); C3D Char parameter values keep the file's bytes, since
/// their layout is fixed-width. Marker names are unique and never blank.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace bodytwin::calib {

/// One parameter of a C3D parameter section (TRC header keys are kept the same way).
/// Data is stored column-major, the first dimension varying fastest, as in C3D.
struct Parameter {
  enum class Type : std::int8_t { Char = -1, Byte = 1, Int16 = 2, Float = 4 };
  std::string name;
  std::string description;
  Type type = Type::Float;
  bool locked = false;
  std::vector<int> dims;        ///< C3D dimensions; empty = one scalar value
  std::vector<double> numbers;  ///< Byte/Int16/Float values (exact for all three)
  std::string chars;            ///< Char values, all characters in file order

  /// Number of values (product of dims, 1 for a scalar).
  std::size_t count() const;
  /// Char: the strings along the first dimension, trailing blanks trimmed
  /// (a 1-D char parameter is one string). Empty for numeric types.
  std::vector<std::string> strings() const;
  /// Numeric value i, or `fallback` if there is no such value (or Char type).
  double number(std::size_t i = 0, double fallback = 0.0) const;

  static Parameter make_numbers(const std::string& name, Type type, const std::vector<double>& values,
                                std::vector<int> dims = {});
  static Parameter make_strings(const std::string& name, const std::vector<std::string>& values);
};

/// A C3D parameter group (POINT, ANALOG, FORCE_PLATFORM, ...). Names upper case.
struct ParameterGroup {
  std::string name;
  std::string description;
  int id = 0;  ///< C3D group number (1..127)
  bool locked = false;
  std::vector<Parameter> parameters;

  /// The parameter `name` (case-insensitive), or nullptr. Never creates one.
  const Parameter* find(const std::string& name) const;
};

/// Every group and parameter of a file, in file order.
struct ParameterSet {
  std::vector<ParameterGroup> groups;

  /// The group `name` (case-insensitive), or nullptr. Never creates one.
  const ParameterGroup* group(const std::string& name) const;
  /// GROUP:NAME (case-insensitive), or nullptr.
  const Parameter* find(const std::string& group, const std::string& name) const;
  /// Adds or replaces GROUP:NAME (group created if missing); for writers.
  void set(const std::string& group, const Parameter& p);
  /// Removes GROUP:NAME if present.
  void erase(const std::string& group, const std::string& name);
};

/// One marker (C3D "point") trajectory.
///
/// Samples are single precision: that is what the files hold (C3D float32, or
/// int16 counts times POINT:SCALE; TRC/CSV text with ~0.01 mm resolution), float
/// keeps 0.1 um at 1 m from the origin, and it halves the memory of a long
/// recording (a C3D read takes about its file size). Computations cast a
/// sample to double (`at`) and store results back.
struct Marker {
  std::string name;
  std::string description;
  Eigen::Matrix3Xf position;  ///< m, lab frame, column f = frame f; NaN where missing
  Eigen::VectorXf residual;   ///< m per frame (C3D residual word); NaN where missing; empty if the file has none
  std::vector<std::uint8_t> cameras;  ///< C3D camera-contribution mask per frame; empty if none

  bool visible(Eigen::Index frame) const { return !std::isnan(position(0, frame)); }
  /// Position at `frame` in double precision, m (NaN where missing).
  Eigen::Vector3d at(Eigen::Index frame) const { return position.col(frame).cast<double>(); }
};

/// One analog channel, sampled at Recording::analog_rate. Single precision, as
/// the files store it (C3D int16 or float32 counts; 24 significant bits are more
/// than any lab amplifier resolves).
struct AnalogChannel {
  std::string label;
  std::string description;
  std::string unit;        ///< as in the file (ANALOG:UNITS), e.g. "V", "N", "Nmm"
  Eigen::VectorXf values;  ///< in `unit`: (raw - offset) * scale
  double scale = 1.0;      ///< unit per raw count: C3D ANALOG:SCALE x ANALOG:GEN_SCALE
  double offset = 0.0;     ///< raw counts subtracted first: C3D ANALOG:OFFSET
};

/// A labelled instant (foot strike, toe off, ...).
struct Event {
  std::string label;    ///< e.g. "Foot Strike", "RHS"
  std::string context;  ///< e.g. "Left", "Right", "General"; empty if the file has none
  std::string description;
  std::string subject;
  double time = 0.0;  ///< s, on the same clock as Recording::time
};

/// A force plate (C3D FORCE_PLATFORM), with its wrench computed from the analog
/// channels at every analog sample. Outputs are the ground reaction on the
/// subject (equal and opposite to the load applied to the plate), in the lab frame:
/// for a person standing on the plate, normal·force ≈ +body weight (force.z in a
/// z-up lab, force.y in a y-up one).
struct ForcePlate {
  int type = 0;               ///< C3D plate type 1..4
  std::vector<int> channels;  ///< 0-based indices into Recording::analogs (6 for types 1, 2, 4; 8 for 3)
  Eigen::Matrix<double, 3, 4> corners = Eigen::Matrix<double, 3, 4>::Zero();  ///< m, lab frame, C3D order
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();                           ///< m, plate frame: FORCE_PLATFORM:ORIGIN
  Eigen::MatrixXd cal_matrix;  ///< type 4 only: [F; M] = cal_matrix * channels
  /// Lab frame, unit: the plate's surface normal pointing up out of the surface, the
  /// direction of a standing person's ground reaction; its "vertical". From the
  /// corners (C3D: minus the plate's z axis, which points down into the plate);
  /// +z for plates without corners (plate tables, plates built in memory).
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();

  Eigen::Matrix3Xd force;   ///< N, lab frame, on the subject, per analog sample
  Eigen::Matrix3Xd moment;  ///< N·m, lab frame, free moment on the subject about the COP (NaN where COP is)
  Eigen::Matrix3Xd
      cop;  ///< m, lab frame, centre of pressure; NaN while the normal force is below the threshold (C3D: in magnitude)

  /// N, the force along `normal` at analog sample `s` (the vertical ground reaction).
  double normal_force(Eigen::Index s) const { return normal.dot(force.col(s)); }
  /// N, the largest normal_force over the samples (0 without samples).
  double peak_normal_force() const { return force.cols() ? (normal.transpose() * force).maxCoeff() : 0.0; }
};

/// How a C3D file stored its data, so that writing it back reproduces it.
struct C3DStorage {
  enum class Processor : std::uint8_t { Intel = 84, Dec = 85, Mips = 86 };
  Processor processor = Processor::Intel;
  bool is_float = true;      ///< float storage (POINT:SCALE < 0 in the file)
  double point_scale = 0.1;  ///< |POINT:SCALE| in file units per count (integer storage)
};

/// A motion recording: markers, analog channels, events and force plates.
struct Recording {
  std::string source;  ///< path it was read from ("" if built in memory)
  std::string format;  ///< "c3d", "trc" or "csv"

  std::vector<Marker> markers;
  double point_rate = 0.0;          ///< Hz
  long first_frame = 1;             ///< number of the first frame in the file (C3D and TRC count from 1)
  Eigen::VectorXd time;             ///< s, per frame; C3D: (first_frame - 1 + i) / point_rate
  std::string source_units = "mm";  ///< the file's length unit (positions are in m regardless)

  std::vector<AnalogChannel> analogs;
  double analog_rate = 0.0;  ///< Hz; an integer multiple of point_rate in C3D
  std::vector<Event> events;
  std::vector<ForcePlate> force_plates;

  ParameterSet parameters;            ///< everything the file declared (C3D groups; TRC header as group TRC)
  C3DStorage c3d;                     ///< storage of the source C3D (defaults for other formats)
  std::vector<std::string> warnings;  ///< recoverable problems met while reading, one line each

  Eigen::Index frames() const { return time.size(); }
  /// Analog samples per point frame (0 without analog data).
  Eigen::Index analog_samples() const { return analogs.empty() ? 0 : analogs.front().values.size(); }
  /// Index of marker `name` (exact match), or -1.
  int find_marker(const std::string& name) const;
  /// Marker `name`; throws InputError naming the recording and the marker.
  const Marker& marker(const std::string& name) const;
  /// Index of analog channel `label`, or -1.
  int find_analog(const std::string& label) const;
  /// Number of (marker, frame) samples that are missing.
  Eigen::Index missing_samples() const;
  /// Resizes every marker to `frames` frames filled with NaN and fills `time`
  /// uniformly from first_frame and point_rate (for readers and generators).
  /// `fill_nan` = false leaves positions/residuals uninitialised for a reader that writes them all.
  void allocate_markers(const std::vector<std::string>& names, Eigen::Index frames, bool with_residuals,
                        bool fill_nan = true);
};

/// Length-unit factor to metres for "mm", "cm", "dm", "m" (case-insensitive); 0 if unknown.
double unit_to_metres(const std::string& unit);

/// Reads a recording, choosing the reader from the extension (.c3d, .trc, .csv;
/// case-insensitive). Throws InputError for an unknown extension, ParseError
/// for a file that cannot be read.
Recording read_recording(const std::string& path);

/// Writes `rec` choosing the writer from the extension of `path` (.c3d, .trc,
/// .csv), atomically; refuses to overwrite `rec.source`.
void write_recording(const Recording& rec, const std::string& path);

}  // namespace bodytwin::calib
