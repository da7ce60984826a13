#pragma once
/// \file
/// The subject file as the pipeline sees it: the parsed description
/// (calib/subject.hpp: format, checks and messages), the YAML document for
/// the steps' cache keys, and where it lives (relative paths in it are
/// relative to its folder). Steps read their sections through `node` /
/// `input_path`, so a step's cache key holds exactly the fields it uses.

#include <yaml-cpp/yaml.h>
#include <string>

#include "calib/subject.hpp"
#include "model/deleva1996.hpp"

namespace bodytwin::pipeline {

struct SubjectFile {
  std::string path;  ///< the YAML file as given
  std::string dir;   ///< its folder (base of relative paths)
  YAML::Node root;
  calib::SubjectDescription description;
  std::string id;
  double mass_kg = 0, stature_m = 0;
  Sex sex = Sex::Male;

  /// The node at a dotted key ("mri.labels"; a number indexes a list:
  /// "functional_trials.0.file"); an undefined node if absent.
  YAML::Node node(const std::string& dotted_key) const;
  bool has(const std::string& dotted_key) const { return node(dotted_key).IsDefined() && !node(dotted_key).IsNull(); }
  /// The file named at `dotted_key`, resolved against `dir`. Throws InputError
  /// "<subject>: <key>: ..." if the key is missing or the file does not exist.
  std::string input_path(const std::string& dotted_key) const;
  /// The YAML text of a key's value in canonical (flow) form, for cache keys.
  std::string canonical(const std::string& dotted_key) const;
  /// `resolved` (a path from `description`) if that file exists, else
  /// InputError "<subject>: <key>: file '...' does not exist".
  std::string existing_input(const std::string& resolved, const std::string& key) const;

  /// `text` with every input path of `description` (resolved against `dir`)
  /// replaced by its spelling in the subject file, and the subject file's own
  /// path by its file name: step outputs then do not depend on where the
  /// subject folder is (a copied folder gives byte-identical results).
  std::string as_written(std::string text) const;
  /// `description` with its paths as the subject file spells them (see as_written).
  calib::SubjectDescription as_written_description() const;
};

/// Reads and checks a subject file with calib::load_subject (which throws
/// InputError/ParseError naming the file and the field).
SubjectFile load_subject_file(const std::string& path);

}  // namespace bodytwin::pipeline
