#include "core/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "core/error.hpp"

namespace bodytwin {
namespace fs = std::filesystem;

namespace {
bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (!fs::exists(a, ec) || !fs::exists(b, ec)) return false;
  return fs::equivalent(a, b, ec);
}

void refuse_inputs(const std::string& path, const std::vector<std::string>& inputs) {
  for (const auto& in : inputs)
    if (same_file(path, in))
      throw InputError(path + ": refusing to overwrite an input file; choose another output path");
}

/// The file a write to `path` must replace: `path` itself, or through a
/// symbolic link (chains too) its target, so the link stays a link. Throws
/// InputError if that file exists and is not a regular file (a directory,
/// FIFO, device or socket would be swapped out by the rename), or if the
/// links form a loop.
fs::path write_target(const std::string& path) {
  fs::path target(path);
  std::error_code ec;
  for (int hops = 0; fs::is_symlink(fs::symlink_status(target, ec)); ++hops) {
    if (hops == 40) throw InputError(path + ": symbolic links loop; give a file path");
    const fs::path link = fs::read_symlink(target, ec);
    if (ec) throw InputError(path + ": cannot read the symbolic link (" + ec.message() + ")");
    target = link.is_absolute() ? link : target.parent_path() / link;
  }
  const fs::file_status st = fs::status(target, ec);
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    const char* what = fs::is_directory(st)                                 ? "a directory"
                       : fs::is_fifo(st)                                    ? "a FIFO"
                       : fs::is_character_file(st) || fs::is_block_file(st) ? "a device"
                                                                            : "not a regular file";
    throw InputError(path + ": the output is " + what +
                     ", which bodytwin does not replace; give a regular file path (outputs are written whole, "
                     "then renamed into place)");
  }
  return target;
}
}  // namespace

void check_output_folder(const std::string& dir) {
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw InputError(dir + ": exists and is not a folder; give an output folder (created if missing)");
}

void check_outputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs) {
  for (const auto& path : outputs) {
    refuse_inputs(path, inputs);
    write_target(path);
  }
}

void ensure_directory(const std::string& dir) {
  if (dir.empty()) return;
  check_output_folder(dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create directory (" + ec.message() + ")");
}

void write_file_atomic(const std::string& path, const std::string& content, const std::vector<std::string>& inputs) {
  refuse_inputs(path, inputs);
  const fs::path target = write_target(path);
  if (target.has_parent_path()) ensure_directory(target.parent_path().string());
  const std::string tmp = target.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot write (" + std::strerror(errno) + ")");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw InputError(path + ": write failed (disk full?)");
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot rename temporary file into place (" + ec.message() + ")");
  }
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file (does it exist and is it readable?)");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace bodytwin
