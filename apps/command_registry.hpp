#pragma once
/// \file
/// How subcommands join the `bodytwin` program: each apps/cmd_*.cpp defines a
/// setup function and registers it under its command's name with a file-scope
///   static const bool registered = bodytwin::app::register_command("scale", &setup);
/// The help lists the commands in the one order of kCommandOrder
/// (command_registry.cpp), where a new command adds its name.
/// The setup function adds its subcommand (with an example in its footer) to
/// the CLI11 app and sets a callback that runs it. Errors are thrown as
/// bodytwin::Error and printed by main as one line.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "core/progress.hpp"

namespace bodytwin::app {

using CommandSetup = std::function<void(CLI::App&)>;

/// Registers the setup function of command `name` ("model dynamics" for a
/// command of a group).
bool register_command(const std::string& name, CommandSetup setup);

/// Runs every registered setup on `app` in the order of kCommandOrder; throws
/// std::logic_error for a registered name that the order does not list.
void setup_all_commands(CLI::App& app);

/// The sub-app `name` of `app` (e.g. "model"), created with `description` on
/// first use, so several files can add commands under one group.
CLI::App& command_group(CLI::App& app, const std::string& name, const std::string& description);

/// Renders a library's progress lines on stderr (nothing when `quiet`).
Progress stderr_progress(bool quiet = false);

/// Parses "v1,v2,..." into numbers; `what` names the option in errors.
std::vector<double> parse_number_list(const std::string& text, const std::string& what);

}  // namespace bodytwin::app
