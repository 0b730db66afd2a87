#pragma once
// Plan files: a user's own planner can feed the harness (`--plan file`), and every run can save the
// plans it used. JSON and YAML carry the same structure:
//
//   format: gecco-contact-plan      # optional; when present it must say this
//   version: 1                      # optional; only 1 exists
//   foot_names: [LF_FOOT, LH_FOOT, RF_FOOT, RH_FOOT]
//   stages:
//     - independent: false          # optional, default false
//       base: {position: [x, y, z], yaw: 0.0}   # optional nominal base pose
//       feet:                       # every foot of foot_names, by name, nothing else
//         LF_FOOT: {center: [x, y, z], radius: 0.1, duration: 10, mode: ground}   # radius, duration, mode optional
//         ...
//
// Reading goes through gecco::ConfigNode (for both formats: JSON is YAML), so a bad file is a
// ConfigError naming file, line and key. Writing prints every double in its shortest round-trip
// form, so write -> read gives back the same plan bit for bit.
#include <filesystem>
#include <string>

#include "gecco/core/config.hpp"
#include "gecco/plan/contact_plan.hpp"

namespace gecco::plan {

enum class PlanFormat { Json, Yaml };

/// Json for ".json", Yaml for ".yaml"/".yml"; anything else is a gecco::Error.
PlanFormat planFormatFor(const std::filesystem::path& file);

/// Parses and validates a plan from a config node (the root of a plan file).
ContactPlan planFromConfig(const ConfigNode& root);
ContactPlan loadPlan(const std::filesystem::path& file);
ContactPlan parsePlan(const std::string& text, const std::string& name);

std::string planToJson(const ContactPlan& plan);
std::string planToYaml(const ContactPlan& plan);
/// Writes in the format its extension names; throws gecco::Error when the file cannot be written.
void savePlan(const ContactPlan& plan, const std::filesystem::path& file);

const char* modeName(ContactMode mode);

}  // namespace gecco::plan
