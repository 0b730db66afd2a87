#pragma once
// Internal to the eval module: a results line as JSON and back (the public writers are trialToJson
// and headerToJson in results_file.hpp). Both directions go through core's JSON (JsonOut, JsonValue),
// so what is written is what is read.
#include "gecco/core/json.hpp"
#include "gecco/eval/results_file.hpp"

namespace gecco::eval {

/// A first line that names the results format (its other keys not yet checked).
bool isResultsHeader(const JsonValue& j);
/// The header of a parsed first line; errors name the file, the line and the key.
RunHeader headerFromJson(const JsonValue& j);
/// One trial of a parsed line; errors name the file, the line and the key.
TrialResult trialFromJson(const JsonValue& j);

}  // namespace gecco::eval
