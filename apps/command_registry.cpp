#include "apps/command_registry.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"

namespace bodytwin::app {

namespace {

// The help listing, in this order: the model, the subject's measurements, the
// pipeline over them, then the MRI, optimal-control and exoskeleton commands.
// The MRI helper program registers only mri-inertia and its hidden
// pipeline-mri-step; names that a program does not register are skipped.
const char* const kCommandOrder[] = {"model",
                                     "model dynamics",
                                     "scale",
                                     "inspect",
                                     "joint-centre",
                                     "ik",
                                     "id",
                                     "muscle",
                                     "run",
                                     "batch",
                                     "identify-muscles",
                                     "mri-inertia",
                                     "ocp",
                                     "optimize-exo",
                                     "track-lifting",
                                     "pipeline-mri-step"};

std::vector<std::pair<std::string, CommandSetup>>& registry() {
  static std::vector<std::pair<std::string, CommandSetup>> r;
  return r;
}

}  // namespace

bool register_command(const std::string& name, CommandSetup setup) {
  registry().emplace_back(name, std::move(setup));
  return true;
}

void setup_all_commands(CLI::App& app) {
  const auto& r = registry();
  for (const auto& [name, setup] : r)
    if (std::find(std::begin(kCommandOrder), std::end(kCommandOrder), name) == std::end(kCommandOrder))
      throw std::logic_error("command '" + name + "' is registered but not listed in kCommandOrder");
  for (const char* name : kCommandOrder)
    for (const auto& [registered, setup] : r)
      if (registered == name) setup(app);
}

Progress stderr_progress(bool quiet) {
  if (quiet) return {};
  return [](const std::string& line) { std::cerr << line << "\n"; };
}

CLI::App& command_group(CLI::App& app, const std::string& name, const std::string& description) {
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    if (sub->get_name() == name) return *sub;
  CLI::App* sub = app.add_subcommand(name, description);
  sub->require_subcommand(1);
  return *sub;
}

std::vector<double> parse_number_list(const std::string& text, const std::string& what) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    if (b == std::string::npos) throw InputError(what + ": empty entry in '" + text + "'");
    const std::string s = item.substr(b, e - b + 1);
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end != '\0' || !std::isfinite(v))
      throw InputError(what + ": '" + s + "' is not a finite number");
    out.push_back(v);
  }
  return out;
}

}  // namespace bodytwin::app
