// gecco-bench: the command line. Each module's subcommands live in their own cmd_*.cpp file.
#include <algorithm>
#include <cstdio>
#include <exception>

#include "command.hpp"
#include "gecco/core/error.hpp"
#include "gecco/core/log.hpp"
#include "gecco/core/paths.hpp"

namespace gecco::app {

std::vector<std::pair<int, CommandFactory>>& CommandRegistry::entries() {
  static std::vector<std::pair<int, CommandFactory>> e;
  return e;
}

RegisterCommand::RegisterCommand(int order, CommandFactory f) {
  CommandRegistry::entries().emplace_back(order, std::move(f));
}

int& exitCode() {
  static int code = 0;
  return code;
}

}  // namespace gecco::app

int main(int argc, char** argv) {
  using namespace gecco;
  CLI::App root{"gecco-bench: a benchmark harness for legged-robot locomotion policies on Bullet"};
  root.require_subcommand(1);
  // Flag callbacks run before subcommand callbacks, so the level is set before any work starts.
  root.add_flag_callback("-v,--verbose", [] { log::setLevel(log::Level::Debug); }, "Debug logging");
  root.add_flag_callback("-q,--quiet", [] { log::setLevel(log::Level::Warn); }, "Warnings and errors only");
  root.set_version_flag("--version", "gecco-bench " + gitRevision());

  auto& entries = app::CommandRegistry::entries();
  std::stable_sort(entries.begin(), entries.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [order, factory] : entries) factory(root);

  try {
    root.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error is "bad input" (2), like a bad file.
    return root.exit(e) == 0 ? 0 : 2;
  } catch (const gecco::Error& e) {
    std::fprintf(stderr, "gecco-bench: error: %s\n", e.what());
    return app::exitCode() != 0 ? app::exitCode() : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gecco-bench: error: %s\n", e.what());
    return 2;
  }
  return app::exitCode();
}
