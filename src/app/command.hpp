#pragma once
// Subcommands register themselves at static-initialisation time, one file per module's commands,
// so that adding a command never means editing main.cpp.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace gecco::app {

/// Adds a subcommand to the root app. The callback given to CLI11 runs the command; it returns the
/// process exit code through `exitCode()`.
using CommandFactory = std::function<void(CLI::App& root)>;

struct CommandRegistry {
  static std::vector<std::pair<int, CommandFactory>>& entries();
};

/// Registers a factory; `order` sorts the help listing (lower first).
struct RegisterCommand {
  RegisterCommand(int order, CommandFactory f);
};

/// The exit code a command wants (0 unless set).
int& exitCode();

}  // namespace gecco::app
