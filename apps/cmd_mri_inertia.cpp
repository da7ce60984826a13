// `bodytwin mri-inertia`: listed here, run by the MRI helper program
// (apps/mri/cmd_mri_inertia.cpp), the only program that loads OpenCV and PCL.
// Every argument after the command name, --help included, goes to the helper.
#include "apps/command_registry.hpp"
#include "apps/mri/mri_command.hpp"
#include "apps/pipeline/helper_program.hpp"

namespace bodytwin::app {
namespace {

void setup(CLI::App& app) {
  CLI::App* c = app.add_subcommand(kMriInertiaName, kMriInertiaSummary);
  c->prefix_command();
  c->set_help_flag();
  c->callback([c] {
    std::vector<std::string> args{kMriInertiaName};
    for (const std::string& a : c->remaining()) args.push_back(a);
    pipeline::exec_helper(pipeline::kMriHelper, args);
  });
}

const bool registered = register_command(kMriInertiaName, &setup);

}  // namespace
}  // namespace bodytwin::app
