#pragma once
// The policy identities of a suite's run (policy::PolicyIdentity), and those of a run whose results
// header predates identities, computed later from the files it names.
#include <filesystem>
#include <string>
#include <vector>

#include "gecco/eval/results_file.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/policy/identity.hpp"

namespace gecco::eval {

/// Every policy of `suite`, in its order (policy files read, checkpoints hashed, none loaded).
std::vector<policy::PolicyIdentity> suiteIdentities(const Suite& suite);

/// For a header without identities: the identities of the policies of `suite_file`, marked as
/// recorded at "report" time, but only when that file, narrowed to the header's terrains, policies,
/// seeds and trials, has the run's suite digest. A terrain or policy the file lacks (added with
/// --terrain / --policy) is taken as the shipped terrains/NAME.yaml or policies/NAME.yaml. The digest covers the suite's settings and the
/// bytes of its robot, terrain and policy files, so a match proves the policy files are the ones
/// run; a checkpoint's bytes are not covered by it (the identity's `recorded` says so). Returns an
/// empty list and sets `*problem` (a sentence naming the file and both digests) otherwise.
std::vector<policy::PolicyIdentity> reportTimeIdentities(const RunHeader& header,
                                                         const std::filesystem::path& suite_file,
                                                         std::string* problem);

/// For a header without a robot identity: the robot of `suite_file` under the same condition as
/// reportTimeIdentities (its digest is the run's), recorded "report"; an empty name and `*problem`
/// set otherwise.
RobotIdentity reportTimeRobot(const RunHeader& header, const std::filesystem::path& suite_file, std::string* problem);

}  // namespace gecco::eval
