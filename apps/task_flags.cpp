#include "apps/task_flags.hpp"

#include "apps/command_registry.hpp"
#include "core/error.hpp"

namespace bodytwin::app {

void add_subject_flags(CLI::App& command, std::string& model, std::string& muscles) {
  command.add_option("--model", model, "subject URDF (39-DoF template, e.g. OUTDIR/model.urdf)")
      ->required()
      ->check(CLI::ExistingFile);
  command.add_option("--muscles", muscles, "muscle set JSON (bodytwin-muscles, e.g. OUTDIR/model.muscles.json)")
      ->required()
      ->check(CLI::ExistingFile);
}

void add_solver_flags(CLI::App& command, SolverFlags& flags, const std::string& scope) {
  command.add_option("--tolerance", flags.tolerance, "IPOPT tolerance and constraint tolerance")->capture_default_str();
  command.add_option("--max-time", flags.max_time, "wall-time limit" + scope + " [s]")->capture_default_str();
  command.add_option("--max-iterations", flags.max_iterations, "IPOPT iteration limit" + scope)->capture_default_str();
}

void apply_solver_flags(const SolverFlags& flags, const std::string& command, ocp::SolverOptions& so) {
  so.tolerance = flags.tolerance;
  so.constraint_tolerance = flags.tolerance;
  so.max_wall_time = flags.max_time;
  so.max_iterations = flags.max_iterations;
  so.progress = stderr_progress();  // one line per IPOPT iteration
  if (const std::string bad = so.validate(); !bad.empty())
    throw InputError(command + ": " + bad + " (--tolerance, --max-time, --max-iterations)");
}

}  // namespace bodytwin::app
