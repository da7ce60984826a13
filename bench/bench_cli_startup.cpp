// Start-up of the `bodytwin` program, as scripts that call it once per file see
// it: wall time from spawning the process to its exit, for --version, --help
// and `inspect` of a 2 MB C3D (data/functional/FunctionalStatic.c3d: 116
// markers, 36 analog channels, 3 force plates, DEC floats), and the MRI
// helper's --version for comparison (it alone loads OpenCV, PCL and VTK).
// Goal: <= 30 ms for each bodytwin row. Run from a Release build.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <string>
#include <vector>

extern char** environ;

namespace {

const std::string kExe = BODYTWIN_EXE;

void spawn_and_wait(const std::string& program, std::vector<std::string> args, benchmark::State& state) {
  args.insert(args.begin(), program);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  int status = 0;
  if (posix_spawn(&pid, program.c_str(), &fa, nullptr, argv.data(), environ) != 0 || waitpid(pid, &status, 0) < 0 ||
      !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    state.SkipWithError(("cannot run " + program).c_str());
  posix_spawn_file_actions_destroy(&fa);
}

void run_command(benchmark::State& state, const std::string& program, const std::vector<std::string>& args) {
  for (auto _ : state) spawn_and_wait(program, args, state);
}

void BM_Version(benchmark::State& s) { run_command(s, kExe, {"--version"}); }
void BM_Help(benchmark::State& s) { run_command(s, kExe, {"--help"}); }
void BM_Inspect2MB(benchmark::State& s) {
  run_command(s, kExe, {"inspect", std::string(BODYTWIN_DATA_DIR) + "/functional/FunctionalStatic.c3d"});
}
void BM_MriHelperVersion(benchmark::State& s) {
  run_command(s, kExe.substr(0, kExe.rfind('/')) + "/bodytwin-mri", {"--version"});
}

}  // namespace

BENCHMARK(BM_Version)->Unit(benchmark::kMillisecond)->UseRealTime()->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_Help)->Unit(benchmark::kMillisecond)->UseRealTime()->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_Inspect2MB)->Unit(benchmark::kMillisecond)->UseRealTime()->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_MriHelperVersion)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
