#pragma once
/// \file
/// Writing outputs so that a reader never sees a half-written file: content goes
/// to `<path>.tmp.<pid>` in the same directory and is renamed over `path` only
/// when complete. Inputs are never overwritten: callers pass the input paths
/// they read so the write can refuse.

#include <string>
#include <vector>

namespace bodytwin {

/// Writes `content` to `path` atomically (temporary file + rename). Creates the
/// parent directory if missing. A symbolic link is followed: its target is
/// replaced and the link kept. Throws InputError if `path` is one of `inputs`
/// (same file after resolving), if it is (or links to) something other than
/// a regular file — a directory, FIFO or device such as /dev/null or
/// /dev/stdout, which a rename would swap out — or on any I/O failure; on
/// failure the old `path` (if any) is left untouched and no temporary file
/// remains.
void write_file_atomic(const std::string& path, const std::string& content,
                       const std::vector<std::string>& inputs = {});

/// Reads a whole file; throws InputError("<path>: cannot open ...") if it is missing.
std::string read_file(const std::string& path);

/// Creates `dir` and its parents; throws InputError naming `dir` on failure
/// (as check_output_folder when `dir` is a file).
void ensure_directory(const std::string& dir);

/// Throws InputError if `dir` exists and is not a folder (or a link to one).
/// Commands call it before their work, so that `-o FILE` is refused before a
/// long solve rather than after it.
void check_output_folder(const std::string& dir);

/// The checks write_file_atomic makes on each of `outputs` (it is not one of
/// `inputs`, and it is a regular file or absent), made before anything is
/// written: a command that writes several files calls it first, so that a
/// refusal leaves none of them behind.
void check_outputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs);

}  // namespace bodytwin
