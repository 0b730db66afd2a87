#include "verdict_options.hpp"

#include <cstdio>
#include <fstream>

#include "gecco/core/error.hpp"

namespace gecco::app {

report::GateOptions VerdictArgs::options() const {
  report::GateOptions o;
  o.tolerance = tolerance;
  o.alpha = alpha;
  o.strict_physics = strict_physics;
  report::checkGateOptions(o);
  return o;
}

void addVerdictOptions(CLI::App* cmd, VerdictArgs& a) {
  cmd->add_option("--tolerance", a.tolerance,
                  "Largest allowed drop of a cell's success rate, as a fraction (0.05 = 5 percentage points)")
      ->capture_default_str();
  cmd->add_option("--alpha", a.alpha, "Significance level of the paired McNemar test")->capture_default_str();
  cmd->add_option("--markdown", a.markdown_out,
                  "Also write the verdict to this file (a CI comment; append it to $GITHUB_STEP_SUMMARY in a CI job)");
  cmd->add_flag("--strict-physics", a.strict_physics,
                "A regression within the reference's physics sensitivity (its outcome flips between physics "
                "variants) fails too; without it such a cell is reported but passes (docs/ci.md)");
}

int reportVerdict(const report::GateResult& r, const std::string& markdown, const VerdictArgs& a) {
  std::printf("%s", markdown.c_str());
  if (!a.markdown_out.empty()) {
    std::ofstream out(a.markdown_out, std::ios::binary | std::ios::trunc);
    out << markdown;
    if (!out) throw Error("cannot write '" + a.markdown_out + "'");
  }
  return r.regression() ? 1 : 0;
}

}  // namespace gecco::app
