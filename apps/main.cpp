// The `bodytwin` command-line program: subcommands register themselves
// (command_registry.hpp); this file parses and reports errors.
#include <glog/logging.h>

#include <iostream>

#include "apps/command_registry.hpp"
#include "core/error.hpp"

namespace {

/// The command the command line selected, e.g. "bodytwin model info".
std::string selected_command(const CLI::App& app) {
  std::string name = app.get_name();
  for (const CLI::App* a = &app; !a->get_subcommands().empty();) {
    a = a->get_subcommands().front();
    name += " " + a->get_name();
  }
  return name;
}

/// `text` on one line: line breaks become spaces, trailing ones are dropped.
std::string one_line(std::string text) {
  for (char& ch : text)
    if (ch == '\n' || ch == '\r') ch = ' ';
  text.erase(text.find_last_not_of(' ') + 1);
  return text;
}

/// --help and --version: CLI11 prints them and the exit code is 0. Every other
/// parse error (unknown or missing option, bad value, missing file) is one
/// line "bodytwin: error: ..." naming the command's help, exit code 1.
int report_parse_error(const CLI::App& app, const CLI::ParseError& e) {
  if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
  std::cerr << "bodytwin: error: " << one_line(e.what()) << " (see '" << selected_command(app) << " --help')\n";
  return 1;
}

}  // namespace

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
  // Ceres logs through glog: its warnings (evaluation failures listing raw
  // parameter-block addresses, "Logging before InitGoogleLogging()") would
  // reach the terminal beside bodytwin's own one-line messages. Every solve's
  // outcome is reported from its Summary instead, so glog keeps only fatal
  // errors, on stderr, and writes no log files.
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = google::GLOG_FATAL;
  google::InitGoogleLogging("bodytwin");
  bodytwin::app::setup_all_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return report_parse_error(app, e);
  } catch (const bodytwin::Error& e) {
    std::cerr << "bodytwin: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "bodytwin: internal error: " << e.what() << " (please report this with the command line)\n";
    return 3;
  }
  return 0;
}
