// The `bodytwin` command-line program: subcommands register themselves
// (command_registry.hpp); this file parses and reports errors.
#include <iostream>

#include "apps/command_registry.hpp"
#include "model/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "bodytwin: personalised neuromuscular multibody models from one person's measurements.\n"
      "Units: SI everywhere (m, kg, s, rad, N*m) unless a flag says otherwise.",
      // Named, not argv[0]: the MRI helper (apps/mri/) runs with its own path
      // as argv[0] but prints the help of `bodytwin mri-inertia`.
      "bodytwin"};
  app.set_version_flag("--version", std::string("bodytwin ") + BODYTWIN_VERSION);
  app.require_subcommand(1);
  app.footer("Run 'bodytwin COMMAND --help' for a command's options and an example.");
  bodytwin::app::setup_all_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const bodytwin::Error& e) {
    std::cerr << "bodytwin: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "bodytwin: internal error: " << e.what() << " (please report this with the command line)\n";
    return 3;
  }
  return 0;
}
