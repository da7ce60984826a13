#include "apps/pipeline/helper_program.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "core/error.hpp"

extern char** environ;

namespace bodytwin::pipeline {
namespace {

std::vector<char*> argv_of(std::vector<std::string>& words) {
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  return argv;
}

[[noreturn]] void cannot_start(const std::string& path, int err) {
  throw InputError(path + ": cannot start the helper program (" + std::strerror(err) +
                   "); it is built and installed beside bodytwin (CMake target " +
                   std::filesystem::path(path).filename().string() + "), or set BODYTWIN_HELPER_DIR to its folder");
}

}  // namespace

std::string helper_path(const std::string& name) {
  if (const char* dir = std::getenv("BODYTWIN_HELPER_DIR"); dir && *dir)
    return (std::filesystem::path(dir) / name).string();
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec)
    throw InputError("cannot locate the running program (/proc/self/exe: " + ec.message() +
                     "); set BODYTWIN_HELPER_DIR to the folder holding " + name);
  return (self.parent_path() / name).string();
}

void exec_helper(const std::string& name, const std::vector<std::string>& args) {
  const std::string path = helper_path(name);
  std::vector<std::string> words{path};
  words.insert(words.end(), args.begin(), args.end());
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  ::execv(path.c_str(), argv_of(words).data());
  cannot_start(path, errno);
}

int run_helper(const std::string& name, const std::vector<std::string>& args,
               const std::function<void(const std::string&)>& on_stderr_line) {
  const std::string path = helper_path(name);
  std::vector<std::string> words{path};
  words.insert(words.end(), args.begin(), args.end());
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) cannot_start(path, errno);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 2);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, path.c_str(), &fa, nullptr, argv_of(words).data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(fds[1]);
  if (rc != 0) {
    ::close(fds[0]);
    cannot_start(path, rc);
  }
  std::string pending;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    pending.append(buf, static_cast<std::size_t>(n));
    for (std::size_t nl; (nl = pending.find('\n')) != std::string::npos; pending.erase(0, nl + 1))
      on_stderr_line(pending.substr(0, nl));
  }
  ::close(fds[0]);
  if (!pending.empty()) on_stderr_line(pending);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace bodytwin::pipeline
