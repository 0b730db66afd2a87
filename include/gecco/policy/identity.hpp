#pragma once
// Which policy produced a result: the identity every results header, summary.json, report and gate
// verdict carries, so that a number can be traced to the exact bytes that made it.
//
// A policy's identity is its role (the policy's name in the suite: what the gate pairs on, so a
// renamed checkpoint file still pairs), the policy file and its SHA-256, and for a checkpoint policy
// the checkpoint's path, size, SHA-256, ONNX producer (ModelProto producer_name / producer_version)
// and metadata_props. A reference controller (a registered kind without a checkpoint) says so.
// Paths are written project-relative ("policies/x.yaml"), under "${GECCO_SHARED_DIR}/..." for the
// shared checkpoints, else absolute, so that results from two checkouts compare; the digests, not
// the paths, decide whether two identities are the same policy.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "gecco/policy/policy.hpp"
#include "gecco/core/json.hpp"

namespace gecco::policy {

/// Who computed an identity.
enum class IdentitySource {
  Run,     ///< the run that wrote the trials, from the files it loaded
  Report,  ///< `report`, later, for a results header that predates identities: the trials cannot
           ///< prove that these were the bytes run
};
/// "run" or "report": the identity's "recorded" value in results headers and summary.json.
const char* identitySourceName(IdentitySource source);

struct PolicyIdentity {
  std::string role;                 ///< the policy's name in the suite
  std::string kind;                 ///< "onnx" or a reference controller's kind
  std::string policy_file;          ///< display path (see above)
  std::string policy_sha256;
  bool has_checkpoint = false;      ///< false: a reference controller, no network
  std::string checkpoint;           ///< display path
  std::uint64_t checkpoint_bytes = 0;
  std::string checkpoint_sha256;
  std::string producer, producer_version;                   ///< ONNX ModelProto fields ("" if absent)
  std::vector<std::pair<std::string, std::string>> metadata; ///< ONNX metadata_props, file order
  IdentitySource recorded = IdentitySource::Run;  ///< who computed it

  /// One line: "role: policies/x.yaml sha256 ab12... | checkpoint ${GECCO_SHARED_DIR}/... 1234 bytes
  /// sha256 cd34... producer pytorch 2.1 | metadata 3 keys". Digests in full.
  std::string line() const;
  /// Same bytes: policy file and checkpoint digests (role and paths are not compared).
  bool sameBytes(const PolicyIdentity& o) const {
    return policy_sha256 == o.policy_sha256 && sameCheckpoint(o);
  }
  /// Byte-identical checkpoints (both reference controllers counts as the same: no network).
  bool sameCheckpoint(const PolicyIdentity& o) const {
    return has_checkpoint == o.has_checkpoint && checkpoint_sha256 == o.checkpoint_sha256;
  }
};

/// Hashes the policy file and (for a checkpoint policy) the checkpoint of `spec`, reads the ONNX
/// producer and metadata. `role` is the suite's name for the policy. Throws gecco::Error naming a
/// file that cannot be read.
PolicyIdentity identify(const std::string& role, const PolicySpec& spec);

/// "policies/x.yaml" for a file under the project, "${GECCO_SHARED_DIR}/..." under sharedDir().
std::string displayPath(const std::filesystem::path& p);

/// JSON (a compact array of objects, one per identity) for results headers and summary.json.
std::string identitiesToJson(const std::vector<PolicyIdentity>& ids);
/// Reads identitiesToJson's array from a parsed header or summary; errors name the file, line and
/// key (e.g. "trials.jsonl:1: key 'identities[0].checkpoint_sha256': expected a string").
std::vector<PolicyIdentity> identitiesFromJson(const JsonValue& array);

/// For a resume or merge: empty when `a` and `b` are the same policies (roles in order and
/// digests), else a sentence naming the first differing pair by both lines.
std::string identitiesDiffer(const std::vector<PolicyIdentity>& a, const std::vector<PolicyIdentity>& b);

}  // namespace gecco::policy
