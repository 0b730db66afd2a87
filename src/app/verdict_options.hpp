#pragma once
// What `compare` and `gate` share: the judgement's options (--tolerance, --alpha, --strict-physics),
// where the verdict goes (stdout, --markdown), their checks and the exit code. One declaration, so
// that the two commands cannot come to read or check an option differently.
#include <CLI/CLI.hpp>

#include <string>

#include "gecco/report/compare.hpp"

namespace gecco::app {

struct VerdictArgs {
  double tolerance = 0.05;
  double alpha = 0.05;
  bool strict_physics = false;
  std::string markdown_out;

  /// The options as the gate takes them (no policy filter), checked (report::checkGateOptions): a
  /// bad value fails before any file is read.
  report::GateOptions options() const;
};

/// Adds --tolerance, --alpha, --markdown and --strict-physics to `cmd`, read into `a`.
void addVerdictOptions(CLI::App* cmd, VerdictArgs& a);

/// Prints the verdict's markdown, writes it to --markdown when given, and returns the exit code:
/// 1 when the verdict fails the gate, 0 otherwise.
int reportVerdict(const report::GateResult& r, const std::string& markdown, const VerdictArgs& a);

}  // namespace gecco::app
