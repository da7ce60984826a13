#pragma once
/// \file
/// How subcommands join the `bodytwin` program: each apps/cmd_*.cpp defines a
/// setup function and registers it with a file-scope
///   static const bool registered = bodytwin::app::register_command(&setup);
/// The setup function adds its subcommand (with an example in its footer) to
/// the CLI11 app and sets a callback that runs it. Errors are thrown as
/// bodytwin::Error and printed by main as one line.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace bodytwin::app {

using CommandSetup = std::function<void(CLI::App&)>;

/// Registers a setup function; `order` sorts the help listing.
bool register_command(CommandSetup setup, int order = 100);

/// Runs every registered setup on `app`, in order.
void setup_all_commands(CLI::App& app);

/// The sub-app `name` of `app` (e.g. "model"), created with `description` on
/// first use, so several files can add commands under one group.
CLI::App& command_group(CLI::App& app, const std::string& name, const std::string& description);

/// Parses "v1,v2,..." into numbers; `what` names the option in errors.
std::vector<double> parse_number_list(const std::string& text, const std::string& what);

}  // namespace bodytwin::app
