#pragma once
/// \file
/// Helper programs installed beside `bodytwin` (the git way): commands whose
/// libraries are heavy to load live in a program of their own, so every other
/// command starts without them. Today that is `bodytwin-mri` (apps/mri/), the
/// only program linking OpenCV and PCL (and, through PCL, VTK); `bodytwin
/// mri-inertia` and the pipeline's MRI step run it.

#include <functional>
#include <string>
#include <vector>

namespace bodytwin::pipeline {

/// The MRI helper program (apps/mri/).
inline constexpr const char* kMriHelper = "bodytwin-mri";

/// Path of helper program `name`: in $BODYTWIN_HELPER_DIR when that is set,
/// else beside the running executable (/proc/self/exe).
std::string helper_path(const std::string& name);

/// Replaces this process by `helper args...` (stdout/stderr flushed first).
/// Returns only by throwing InputError naming the helper when it cannot start.
[[noreturn]] void exec_helper(const std::string& name, const std::vector<std::string>& args);

/// Runs `helper args...` to its end with stdin from /dev/null and stdout
/// discarded, passing each line it writes on stderr to `on_stderr_line` as it
/// arrives. Returns its exit status (128 + signal number if a signal ended it);
/// throws InputError when it cannot start.
int run_helper(const std::string& name, const std::vector<std::string>& args,
               const std::function<void(const std::string&)>& on_stderr_line);

}  // namespace bodytwin::pipeline
