#include "gecco/eval/trial_result.hpp"

namespace gecco::eval {

namespace {
constexpr const char* kNames[] = {"success",        "body_contact",   "stage_stall",   "time_limit",
                                  "invalid_state",  "invalid_action", "plan_exhausted"};
}

const char* outcomeName(Outcome o) { return kNames[static_cast<int>(o)]; }

bool parseOutcome(const std::string& s, Outcome* out) {
  for (int i = 0; i < static_cast<int>(sizeof(kNames) / sizeof(kNames[0])); ++i) {
    if (s == kNames[i]) {
      *out = static_cast<Outcome>(i);
      return true;
    }
  }
  return false;
}

}  // namespace gecco::eval
