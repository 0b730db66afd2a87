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
#include <cstddef>
#include <filesystem>
#include <string>

#include "gecco/core/config.hpp"
#include "gecco/plan/contact_plan.hpp"

namespace gecco::plan {

/// Limits a plan file may not exceed, refused before the parse (size) or when the stages are read:
/// - stages: a stage lasts at least one policy step (0.02 s), a realistic one two or more, so 10,000
///   stages are 200-400 s of walking, more than any trial (the evaluation planner's flat plan has 117);
/// - bytes: yaml-cpp's tree costs about 75 bytes of memory per byte of text (measured: a 10 MB plan of
///   20,000 stages peaks at 750 MB), so 8 MiB (10,000 stages as pretty-printed JSON) is 0.6 GB at the
///   limit; a plan of 10^7 stages (5 GB of text) is refused before a byte of it is parsed.
inline constexpr std::size_t kMaxPlanStages = 10'000;
inline constexpr std::size_t kMaxPlanFileBytes = 8u << 20;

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
