#pragma once
// The report module's text helpers, shared by its sections in other files (report.cpp owns them),
// so that every table prints a rate the same way.
#include <string>

namespace gecco::report {

/// A fraction as percent with `decimals` decimals ("80.0"); "-" when not finite.
std::string percentText(double v, int decimals = 1);
/// `s` safe inside a Markdown table cell.
std::string markdownEscape(const std::string& s);

}  // namespace gecco::report
