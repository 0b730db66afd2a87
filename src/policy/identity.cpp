#include "gecco/policy/identity.hpp"

#include <fmt/format.h>

#include <limits>

#include <nlohmann/json.hpp>

#include "gecco/core/digest.hpp"
#include "gecco/core/error.hpp"
#include "gecco/core/json.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/policy/onnx_policy.hpp"

namespace fs = std::filesystem;

namespace gecco::policy {

namespace {

// `p` relative to `base` when it lies inside it.
bool under(const fs::path& p, const fs::path& base, fs::path* rel) {
  std::error_code ec;
  const fs::path a = fs::weakly_canonical(p, ec);
  const fs::path b = fs::weakly_canonical(base, ec);
  if (ec) return false;
  const fs::path r = a.lexically_relative(b);
  if (r.empty() || *r.begin() == "..") return false;
  *rel = r;
  return true;
}

}  // namespace

std::string displayPath(const fs::path& p) {
  fs::path rel;
  if (under(p, sharedDir(), &rel)) return "${GECCO_SHARED_DIR}/" + rel.generic_string();
  if (under(p, projectRoot(), &rel)) return rel.generic_string();
  std::error_code ec;
  return fs::weakly_canonical(p, ec).generic_string();
}

PolicyIdentity identify(const std::string& role, const PolicySpec& spec) {
  PolicyIdentity id;
  id.role = role;
  id.kind = spec.kind;
  id.policy_file = displayPath(spec.file);
  id.policy_sha256 = sha256File(spec.file).sha256;
  if (!spec.checkpoint.empty()) {
    id.has_checkpoint = true;
    id.checkpoint = displayPath(spec.checkpoint);
    const FileDigest d = sha256File(spec.checkpoint);
    id.checkpoint_bytes = d.bytes;
    id.checkpoint_sha256 = d.sha256;
    if (spec.kind == "onnx") {
      const OnnxGraphInfo g = inspectOnnx(spec.checkpoint);
      id.producer = g.producer;
      id.producer_version = g.producer_version;
      id.metadata = g.metadata;
    }
  }
  return id;
}

const char* identitySourceName(IdentitySource source) {
  switch (source) {
    case IdentitySource::Run: return "run";
    case IdentitySource::Report: return "report";
  }
  return "?";
}

std::string PolicyIdentity::line() const {
  std::string s = fmt::format("{}: {} {} sha256 {}", role, kind, policy_file, policy_sha256);
  if (!has_checkpoint) return s + " | no checkpoint (reference controller)";
  s += fmt::format(" | checkpoint {} {} bytes sha256 {}", checkpoint, checkpoint_bytes, checkpoint_sha256);
  if (!producer.empty() || !producer_version.empty())
    s += " | producer " + (producer.empty() ? std::string("?") : producer) +
         (producer_version.empty() ? "" : " " + producer_version);
  s += metadata.empty() ? " | no metadata" : fmt::format(" | metadata {} keys", metadata.size());
  if (recorded != IdentitySource::Run) s += fmt::format(" | computed at {} time", identitySourceName(recorded));
  return s;
}

std::string identitiesToJson(const std::vector<PolicyIdentity>& ids) {
  using oj = nlohmann::ordered_json;
  oj a = oj::array();
  for (const auto& id : ids) {
    oj j;
    j["role"] = id.role;
    j["kind"] = id.kind;
    j["policy_file"] = id.policy_file;
    j["policy_sha256"] = id.policy_sha256;
    if (id.has_checkpoint) {
      j["checkpoint"] = id.checkpoint;
      j["checkpoint_bytes"] = id.checkpoint_bytes;
      j["checkpoint_sha256"] = id.checkpoint_sha256;
      j["producer"] = id.producer;
      j["producer_version"] = id.producer_version;
      // [key, value] pairs, not an object: file order survives any JSON reader.
      oj m = oj::array();
      for (const auto& [k, v] : id.metadata) m.push_back({k, v});
      j["metadata"] = m;
    } else {
      j["checkpoint"] = nullptr;
    }
    j["recorded"] = identitySourceName(id.recorded);
    a.push_back(j);
  }
  return a.dump();
}

std::vector<PolicyIdentity> identitiesFromJson(const JsonValue& a) {
  if (!a.isArray()) a.fail("expected a list of policy identities");
  std::vector<PolicyIdentity> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const JsonValue j = a[i];
    if (!j.isObject()) j.fail("expected an object");
    PolicyIdentity id;
    id.role = j.at("role").asString();
    id.kind = j.at("kind").asString();
    id.policy_file = j.at("policy_file").asString();
    id.policy_sha256 = j.at("policy_sha256").asString();
    const std::string recorded = j.at("recorded").asString();
    if (recorded == identitySourceName(IdentitySource::Run)) id.recorded = IdentitySource::Run;
    else if (recorded == identitySourceName(IdentitySource::Report)) id.recorded = IdentitySource::Report;
    else j.at("recorded").fail("expected \"run\" or \"report\", got '" + recorded + "'");
    const JsonValue ck = j.at("checkpoint");  // null for a reference controller
    if (!ck.isNull()) {
      id.has_checkpoint = true;
      id.checkpoint = ck.asString();
      id.checkpoint_sha256 = j.at("checkpoint_sha256").asString();
      id.checkpoint_bytes = j.at("checkpoint_bytes").asUInt(std::numeric_limits<std::uint64_t>::max());
      id.producer = j.at("producer").asString();
      id.producer_version = j.at("producer_version").asString();
      const JsonValue m = j.at("metadata");
      if (!m.isArray()) m.fail("expected a list of [key, value]");
      for (std::size_t k = 0; k < m.size(); ++k) {
        const JsonValue kv = m[k];
        if (!kv.isArray() || kv.size() != 2 || !kv[0].isString() || !kv[1].isString())
          kv.fail("expected [key, value] strings");
        id.metadata.emplace_back(kv[0].asString(), kv[1].asString());
      }
    }
    out.push_back(std::move(id));
  }
  return out;
}

std::string identitiesDiffer(const std::vector<PolicyIdentity>& a, const std::vector<PolicyIdentity>& b) {
  for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    const std::string x = i < a.size() ? a[i].line() : "(none)";
    const std::string y = i < b.size() ? b[i].line() : "(none)";
    if (i >= a.size() || i >= b.size() || a[i].role != b[i].role || !a[i].sameBytes(b[i]))
      return "policy identity '" + x + "' against '" + y + "'";
  }
  return "";
}

}  // namespace gecco::policy
