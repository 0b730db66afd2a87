#include "gecco/eval/results_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "gecco/core/error.hpp"
#include "gecco/core/json.hpp"
#include "gecco/core/log.hpp"
#include "gecco/core/unique_fd.hpp"
#include "gecco/eval/run_record.hpp"

namespace fs = std::filesystem;

namespace gecco::eval {

namespace {

constexpr const char* kFormatName = "gecco-bench-trials";

std::string hex16(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

bool parseHex16(const std::string& s, std::uint64_t* out) {
  if (s.size() != 16) return false;
  std::uint64_t v = 0;
  for (char c : s) {
    int d;
    if (c >= '0' && c <= '9') d = c - '0';
    else if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
    else if (c >= 'A' && c <= 'F') d = c - 'A' + 10;
    else return false;
    v = (v << 4) | std::uint64_t(d);
  }
  *out = v;
  return true;
}

// JSON has no NaN or infinity; a non-finite value (e.g. a tracking error with no stage ended) is
// written as null and read back as NaN.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

fs::path trialsPath(const fs::path& p) {
  std::error_code ec;
  if (fs::is_directory(p, ec)) return p / kTrialsFileName;
  return p;
}

std::string where(const fs::path& file, std::size_t line) {
  return file.string() + ":" + std::to_string(line);
}

// Field readers over core's JsonValue: every error names the file, the line and the key.
std::uint32_t u32(const JsonValue& v, const char* key) {
  return static_cast<std::uint32_t>(v.at(key).asUInt(std::numeric_limits<std::uint32_t>::max()));
}
int i32(const JsonValue& v, const char* key) {
  return static_cast<int>(v.at(key).asInt(std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
}

/// The first pair of lines that differ (the policy contract of one policy, not every policy's).
std::pair<std::string, std::string> firstDifference(const std::vector<std::string>& a,
                                                    const std::vector<std::string>& b) {
  for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    const std::string x = i < a.size() ? a[i] : "(none)";
    const std::string y = i < b.size() ? b[i] : "(none)";
    if (x != y) return {x, y};
  }
  return {"", ""};
}

RunHeader headerFromJson(const JsonValue& j) {
  RunHeader h;
  h.format_version = i32(j, "version");
  if (h.format_version != kResultsFormatVersion)
    j.at("version").fail("results format version " + std::to_string(h.format_version) +
                         "; this binary reads version " + std::to_string(kResultsFormatVersion));
  h.suite_name = j.at("suite").asString();
  h.suite_digest = j.at("suite_digest").asString();
  h.revision = j.at("revision").asString();
  h.sim_params = j.at("sim_params").asString();
  try {
    h.shard = Shard::parse(j.at("shard").asString());
  } catch (const ConfigError&) {
    throw;
  } catch (const Error& e) {
    j.at("shard").fail(e.what());
  }
  h.created = j.at("created").asString();
  h.terrains = j.at("terrains").asStringVector();
  h.policies = j.at("policies").asStringVector();
  h.seeds = u32(j, "seeds");
  h.trials = u32(j, "trials");
  if (const auto c = j.find("contracts")) {
    h.contracts = c->asStringVector();
    if (h.contracts.size() != h.policies.size())
      c->fail("expected one contract per policy (" + std::to_string(h.policies.size()) + "), got " +
              std::to_string(h.contracts.size()));
  }
  if (const auto ids = j.find("identities")) {
    h.identities = policy::identitiesFromJson(*ids);
    if (h.identities.size() != h.policies.size())
      ids->fail("expected one identity per policy (" + std::to_string(h.policies.size()) + "), got " +
                std::to_string(h.identities.size()));
    for (std::size_t i = 0; i < h.identities.size(); ++i)
      if (h.identities[i].role != h.policies[i])
        (*ids)[i].fail("identity " + std::to_string(i) + " is of policy '" + h.identities[i].role +
                       "', the header's policy " + std::to_string(i) + " is '" + h.policies[i] + "'");
  }
  if (const auto r = j.find("robot")) h.robot = robotIdentityFromJson(*r);
  if (const auto v = j.find("variants")) {
    h.variants = v->asStringVector();
    if (h.variants.empty()) v->fail("expected at least one physics variant");
    h.reference_variant = j.at("reference_variant").asString();
    if (std::find(h.variants.begin(), h.variants.end(), h.reference_variant) == h.variants.end())
      j.at("reference_variant").fail("reference variant '" + h.reference_variant + "' is not one of the variants");
    h.variant_params = j.at("variant_params").asStringVector();
    if (h.variant_params.size() != h.variants.size())
      j.at("variant_params").fail("expected one parameter line per variant (" + std::to_string(h.variants.size()) +
                                  "), got " + std::to_string(h.variant_params.size()));
  }
  if (const auto p = j.find("perturbations")) {
    h.perturbations = p->asStringVector();
    if (h.perturbations.empty()) p->fail("expected at least one perturbation axis");
  }
  if (const auto l = j.find("levels")) {
    h.levels = l->asStringVector();
    if (h.levels.empty()) l->fail("expected at least one perturbation level");
    if (h.perturbations.empty()) l->fail("perturbation levels in a header without perturbations");
    if (std::set<std::string>(h.levels.begin(), h.levels.end()).size() != h.levels.size())
      l->fail("a perturbation level is listed twice");
  }
  return h;
}

TrialResult trialFromJson(const JsonValue& j) {
  if (!j.isObject()) j.fail("corrupt trial record: not a JSON object");
  TrialResult t;
  t.terrain = j.at("terrain").asString();
  t.policy = j.at("policy").asString();
  if (const auto v = j.find("variant")) t.variant = v->asString();
  if (const auto l = j.find("level")) t.level = l->asString();
  t.seed_index = u32(j, "seed");
  t.trial_index = u32(j, "trial");
  if (!parseHex16(j.at("key").asString(), &t.key)) j.at("key").fail("expected 16 hex digits");
  t.success = j.at("success").asBool();
  const std::string outcome = j.at("outcome").asString();
  if (!parseOutcome(outcome, &t.outcome)) j.at("outcome").fail("unknown outcome '" + outcome + "'");
  if (t.success != (t.outcome == Outcome::Success))
    j.at("success").fail("disagrees with outcome '" + outcome + "'");
  t.distance = j.at("distance").asNumberOrNaN();
  t.time = j.at("time").asNumberOrNaN();
  t.stages_reached = i32(j, "stages");
  t.mean_tracking_error = j.at("tracking_error").asNumberOrNaN();
  t.step_length = j.at("step_length").asNumberOrNaN();
  // Absent from records written before it existed: unknown, not zero.
  const auto legs = j.find("leg_contact");
  t.leg_contact = legs ? legs->asNumberOrNaN() : std::numeric_limits<double>::quiet_NaN();
  if (const auto p = j.find("perturbation")) {
    if (!p->isObject()) p->fail("expected an object of axis: value");
    for (const std::string& name : p->keys()) {
      const JsonValue v = p->at(name);
      PerturbationValue pv;
      pv.name = name;
      auto isInt = [](const JsonValue& x) { return x.kind() == JsonValue::Kind::Int || x.kind() == JsonValue::Kind::UInt; };
      if (v.isArray()) {
        pv.integer = v.size() > 0;
        for (std::size_t i = 0; i < v.size(); ++i) {
          if (!v[i].isNumber() && !v[i].isNull()) v[i].fail("expected a number");
          pv.values.push_back(v[i].asNumberOrNaN());
          pv.integer = pv.integer && isInt(v[i]);
        }
      } else {
        if (!v.isNumber() && !v.isNull()) v.fail("expected a number or a list of numbers");
        pv.values.push_back(v.asNumberOrNaN());
        pv.integer = isInt(v);
      }
      t.perturbation.push_back(std::move(pv));
    }
  }
  return t;
}

void writeAll(int fd, const std::string& data, const fs::path& file) {
  const char* p = data.data();
  std::size_t left = data.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error(file.string() + ": write failed: " + std::strerror(errno));
    }
    p += n;
    left -= std::size_t(n);
  }
}

// Creates `dir` and proves it writable, or throws naming it.
void prepareDirectory(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw Error("output folder '" + dir.string() + "' is not a folder (a file of that name exists)");
  fs::create_directories(dir, ec);
  if (ec) throw Error("cannot create output folder '" + dir.string() + "': " + ec.message());
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw Error("output folder '" + dir.string() + "' is not writable: " + std::strerror(errno));
}

std::map<std::string, std::size_t> orderMap(const std::vector<std::string>& names) {
  std::map<std::string, std::size_t> m;
  for (std::size_t i = 0; i < names.size(); ++i) m.emplace(names[i], i);
  return m;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

Shard Shard::parse(const std::string& s, const std::string& what) {
  const auto slash = s.find('/');
  auto bad = [&]() -> Error {
    return Error(what + " '" + s + "': expected i/N with 0 <= i < N (e.g. 0/3)");
  };
  if (slash == std::string::npos || slash == 0 || slash + 1 >= s.size()) throw bad();
  auto digits = [](const std::string& t) {
    return !t.empty() && t.size() < 10 && std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  const std::string a = s.substr(0, slash), b = s.substr(slash + 1);
  if (!digits(a) || !digits(b)) throw bad();
  Shard sh{static_cast<std::uint32_t>(std::stoul(a)), static_cast<std::uint32_t>(std::stoul(b))};
  if (sh.count < 1 || sh.index >= sh.count) throw bad();
  return sh;
}

std::string Shard::str() const { return std::to_string(index) + "/" + std::to_string(count); }

std::string TrialId::str() const {
  return terrain + "/" + policy + "/s" + std::to_string(seed_index) + "/t" + std::to_string(trial_index) +
         (variant.empty() ? "" : "/" + variant) + (level.empty() ? "" : "@" + level);
}

std::string utcNowIso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string trialToJson(const TrialResult& r) {
  // ordered_json keeps the field order fixed, so files are byte-comparable.
  nlohmann::ordered_json j;
  j["terrain"] = r.terrain;
  j["policy"] = r.policy;
  // Only with variants, so that the line of a run without them is byte for byte as before.
  if (!r.variant.empty()) j["variant"] = r.variant;
  if (!r.level.empty()) j["level"] = r.level;
  j["seed"] = r.seed_index;
  j["trial"] = r.trial_index;
  j["key"] = hex16(r.key);
  j["success"] = r.success;
  j["outcome"] = outcomeName(r.outcome);
  j["distance"] = number(r.distance);
  j["time"] = number(r.time);
  j["stages"] = r.stages_reached;
  j["tracking_error"] = number(r.mean_tracking_error);
  j["step_length"] = number(r.step_length);
  j["leg_contact"] = number(r.leg_contact);
  // Only with perturbations, so that the line of a run without them is byte for byte as before.
  if (!r.perturbation.empty()) {
    nlohmann::ordered_json p = nlohmann::ordered_json::object();
    auto one = [](double v, bool integer) {
      return integer && std::isfinite(v) ? nlohmann::ordered_json(static_cast<long long>(v)) : nlohmann::ordered_json(number(v));
    };
    for (const auto& v : r.perturbation) {
      if (v.values.size() == 1) {
        p[v.name] = one(v.values[0], v.integer);
      } else {
        nlohmann::ordered_json a = nlohmann::ordered_json::array();
        for (double x : v.values) a.push_back(one(x, v.integer));
        p[v.name] = a;
      }
    }
    j["perturbation"] = p;
  }
  return j.dump();
}

std::string headerToJson(const RunHeader& h) {
  nlohmann::ordered_json j;
  j["format"] = kFormatName;
  j["version"] = h.format_version;
  j["suite"] = h.suite_name;
  j["suite_digest"] = h.suite_digest;
  j["revision"] = h.revision;
  j["sim_params"] = h.sim_params;
  j["shard"] = h.shard.str();
  j["created"] = h.created;
  j["terrains"] = h.terrains;
  j["policies"] = h.policies;
  j["seeds"] = h.seeds;
  j["trials"] = h.trials;
  // Written only when known, so that a header without contracts reads and writes as it always did.
  if (!h.contracts.empty()) j["contracts"] = h.contracts;
  if (!h.identities.empty()) j["identities"] = nlohmann::ordered_json::parse(policy::identitiesToJson(h.identities));
  if (!h.robot.name.empty()) j["robot"] = nlohmann::ordered_json::parse(robotIdentityToJson(h.robot));
  if (!h.variants.empty()) {
    j["variants"] = h.variants;
    j["reference_variant"] = h.reference_variant;
    j["variant_params"] = h.variant_params;
  }
  if (!h.perturbations.empty()) j["perturbations"] = h.perturbations;
  if (!h.levels.empty()) j["levels"] = h.levels;
  return j.dump();
}

ResultsFile readResults(const fs::path& path) {
  const fs::path file = trialsPath(path);
  std::error_code ec;
  if (!fs::exists(file, ec)) throw Error(file.string() + ": no such results file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file.string() + ": cannot open results file for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseResults(ss.str(), file);
}

ResultsFile parseResults(const std::string& text, const fs::path& file) {
  ResultsFile out;
  out.path = file;
  const std::string name = file.string();
  if (text.empty()) throw Error(name + ":1: empty file: not a gecco-bench results file (no header)");

  std::set<TrialId> seen;
  std::map<std::string, std::size_t> terrains, policies, variants, levels;
  std::size_t pos = 0, line = 0;
  while (pos < text.size()) {
    ++line;
    const std::size_t nl = text.find('\n', pos);
    const bool last_without_newline = nl == std::string::npos;
    const std::size_t end = last_without_newline ? text.size() : nl;
    const std::string content = text.substr(pos, end - pos);
    std::optional<JsonValue> j;
    std::string parse_error;
    try {
      j = JsonValue::parse(content, name, static_cast<int>(line));
    } catch (const ConfigError& e) {
      // Keep the problem only: the message below names the file and line itself.
      const std::string what = e.what(), prefix = where(file, line) + ": ";
      parse_error = what.compare(0, prefix.size(), prefix) == 0 ? what.substr(prefix.size()) : what;
    }
    if (line == 1) {
      if (!j || !j->isObject() || !j->has("format") || !j->at("format").isString() ||
          j->at("format").asString() != kFormatName)
        throw Error(where(file, 1) + ": not a gecco-bench results file (the first line is not a '" +
                    kFormatName + "' header)");
      out.header = headerFromJson(*j);
      terrains = orderMap(out.header.terrains);
      policies = orderMap(out.header.policies);
      variants = orderMap(out.header.variants);
      levels = orderMap(out.header.levels);
    } else if (!j) {
      // A record cut short by a kill can only be the last one, and only without its newline.
      if (last_without_newline) {
        out.truncated_tail = true;
        log::warn("{}: the last line is cut short (an interrupted run); ignoring it", where(file, line));
        break;
      }
      throw Error(where(file, line) + ": corrupt trial record" +
                  (content.empty() ? std::string(" (empty line)") : ": " + parse_error));
    } else {
      TrialResult t = trialFromJson(*j);
      if (!terrains.count(t.terrain))
        j->at("terrain").fail("terrain '" + t.terrain + "' is not one of the header's terrains");
      if (!policies.count(t.policy))
        j->at("policy").fail("policy '" + t.policy + "' is not one of the header's policies");
      if (variants.empty() && !t.variant.empty())
        j->at("variant").fail("trial of variant '" + t.variant + "' in a run without physics variants");
      if (!variants.empty() && !variants.count(t.variant))
        (t.variant.empty() ? *j : j->at("variant"))
            .fail(t.variant.empty() ? std::string("trial without a variant in a run of physics variants")
                                    : "variant '" + t.variant + "' is not one of the header's variants");
      if (levels.empty() && !t.level.empty())
        j->at("level").fail("trial of level '" + t.level + "' in a run without perturbation levels");
      if (!levels.empty() && !levels.count(t.level))
        (t.level.empty() ? *j : j->at("level"))
            .fail(t.level.empty() ? std::string("trial without a level in a run of perturbation levels")
                                  : "level '" + t.level + "' is not one of the header's levels");
      if (!seen.insert(TrialId::of(t)).second)
        throw Error(where(file, line) + ": trial " + TrialId::of(t).str() + " appears twice");
      out.trials.push_back(std::move(t));
    }
    out.valid_bytes = end + (last_without_newline ? 0 : 1);
    pos = end + 1;
  }
  return out;
}

void sortCanonical(std::vector<TrialResult>& trials, const std::vector<std::string>& terrain_order,
                   const std::vector<std::string>& policy_order, const std::vector<std::string>& variant_order,
                   const std::vector<std::string>& level_order) {
  const auto t_ord = orderMap(terrain_order), p_ord = orderMap(policy_order), v_ord = orderMap(variant_order),
             l_ord = orderMap(level_order);
  auto rank = [](const std::map<std::string, std::size_t>& m, const std::string& name) {
    auto it = m.find(name);
    return it == m.end() ? m.size() : it->second;
  };
  std::stable_sort(trials.begin(), trials.end(), [&](const TrialResult& a, const TrialResult& b) {
    return std::make_tuple(rank(t_ord, a.terrain), std::cref(a.terrain), rank(p_ord, a.policy),
                           std::cref(a.policy), rank(v_ord, a.variant), std::cref(a.variant), rank(l_ord, a.level),
                           std::cref(a.level), a.seed_index, a.trial_index) <
           std::make_tuple(rank(t_ord, b.terrain), std::cref(b.terrain), rank(p_ord, b.policy),
                           std::cref(b.policy), rank(v_ord, b.variant), std::cref(b.variant), rank(l_ord, b.level),
                           std::cref(b.level), b.seed_index, b.trial_index);
  });
}

void writeResultsFile(const fs::path& file, const RunHeader& header, const std::vector<TrialResult>& trials) {
  std::string data = headerToJson(header) + "\n";
  for (const auto& t : trials) data += trialToJson(t) + "\n";
  const fs::path tmp = file.string() + ".tmp";
  UniqueFd fd(::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
  if (!fd) throw Error("cannot write '" + tmp.string() + "': " + std::strerror(errno));
  try {
    writeAll(fd.get(), data, tmp);
    if (::fsync(fd.get()) != 0) throw Error(tmp.string() + ": fsync failed: " + std::strerror(errno));
    if (fd.close() != 0) throw Error(tmp.string() + ": close failed: " + std::strerror(errno));
  } catch (...) {
    fd.reset();
    ::unlink(tmp.c_str());
    throw;
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) {
    ::unlink(tmp.c_str());
    throw Error("cannot replace '" + file.string() + "': " + ec.message());
  }
}

void sortResultsFile(const fs::path& run_dir_or_file) {
  ResultsFile rf = readResults(run_dir_or_file);
  sortCanonical(rf.trials, rf.header.terrains, rf.header.policies, rf.header.variants, rf.header.levels);
  // A cut-short tail is dropped here, as the reader does.
  writeResultsFile(rf.path, rf.header, rf.trials);
}

// ---------------------------------------------------------------------------------------------

namespace {

// Holds `dir`/run.lock with flock for as long as the returned handle lives: a second writer of the
// same folder (another `run`, a `--resume` while the first still runs) is refused instead of
// interleaving lines. The kernel drops the lock when the process dies, however it dies, so a kill
// never leaves a stale lock behind (the file stays; its content is only the holder's pid).
UniqueFd lockRunDirectory(const fs::path& dir) {
  const fs::path lock = dir / kLockFileName;
  UniqueFd fd(::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644));
  if (!fd) throw Error("cannot create the run lock '" + lock.string() + "': " + std::strerror(errno));
  if (::flock(fd.get(), LOCK_EX | LOCK_NB) != 0) {
    if (errno != EWOULDBLOCK) throw Error("cannot lock '" + lock.string() + "': " + std::strerror(errno));
    char buf[32] = {};
    const ssize_t n = ::pread(fd.get(), buf, sizeof buf - 1, 0);
    std::string holder = n > 0 ? std::string(buf, std::size_t(n)) : std::string();
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    throw Error("'" + dir.string() + "' is in use by another gecco-bench run" +
                (holder.empty() ? std::string() : " (pid " + holder + ")") + ", which holds " + lock.string() +
                "; wait for it to end, or choose another output folder");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd.get(), 0) == 0) (void)!::pwrite(fd.get(), pid.data(), pid.size(), 0);
  return fd;
}

// Fault injection (tests and docs/reliability.md): GECCO_FAULT_DISK_BYTES=N makes the results file
// behave as if the disk were full once it holds N bytes: the write that crosses N writes what fits
// and then fails with ENOSPC, as write(2) does on a full disk.
std::uint64_t faultDiskLimit() {
  const char* v = std::getenv("GECCO_FAULT_DISK_BYTES");
  if (!v || !*v) return std::numeric_limits<std::uint64_t>::max();
  char* end = nullptr;
  const unsigned long long n = std::strtoull(v, &end, 10);
  if (*end != '\0') throw Error("GECCO_FAULT_DISK_BYTES='" + std::string(v) + "': expected a byte count");
  return n;
}

}  // namespace

ResultsWriter::ResultsWriter(const fs::path& dir, RunHeader header, bool resume, bool fsync)
    : path_(dir / kTrialsFileName), header_(std::move(header)), fsync_(fsync), disk_limit_(faultDiskLimit()) {
  if (header_.terrains.empty() || header_.policies.empty())
    throw Error("results header for '" + path_.string() + "' lists no terrains or no policies");
  if (header_.created.empty()) header_.created = utcNowIso8601();
  prepareDirectory(dir);
  // Before the file is read or cut: a live writer's last line may look cut short.
  lock_ = lockRunDirectory(dir);

  std::error_code ec;
  const bool exists = fs::exists(path_, ec) && fs::file_size(path_, ec) > 0;
  bool need_newline = false;
  if (exists && !resume)
    throw Error("'" + path_.string() + "' already holds results; pass --resume to continue that run, "
                "or choose another output folder");
  if (exists) {
    ResultsFile rf = readResults(path_);
    const RunHeader& old = rf.header;
    auto refuse = [&](const std::string& what, const std::string& was, const std::string& now) {
      throw Error("cannot resume '" + path_.string() + "': it was written with " + what + " '" + was +
                  "', this run has '" + now + "'; use a new output folder");
    };
    if (old.suite_digest != header_.suite_digest) refuse("suite digest", old.suite_digest, header_.suite_digest);
    if (old.revision != header_.revision) refuse("binary revision", old.revision, header_.revision);
    if (old.sim_params != header_.sim_params) refuse("simulator parameters", old.sim_params, header_.sim_params);
    if (old.shard != header_.shard) refuse("shard", old.shard.str(), header_.shard.str());
    if (old.variant_params != header_.variant_params) {
      const auto d = firstDifference(old.variant_params, header_.variant_params);
      refuse("physics variant", d.first, d.second);
    }
    // The digest covers them too; this says which axis differs.
    if (old.perturbations != header_.perturbations) {
      const auto d = firstDifference(old.perturbations, header_.perturbations);
      refuse("perturbation", d.first, d.second);
    }
    if (!old.contracts.empty() && !header_.contracts.empty() && old.contracts != header_.contracts) {
      const auto d = firstDifference(old.contracts, header_.contracts);
      refuse("policy contract", d.first, d.second);
    }
    if (!old.identities.empty() && !header_.identities.empty()) {
      const std::string d = policy::identitiesDiffer(old.identities, header_.identities);
      if (!d.empty())
        throw Error("cannot resume '" + path_.string() + "': it was written with " + d +
                    " of this run (another policy file or checkpoint); use a new output folder");
    }
    if (old.suite_name != header_.suite_name) refuse("suite", old.suite_name, header_.suite_name);
    header_ = old;
    resumed_ = std::move(rf.trials);
    for (const auto& t : resumed_) done_at_open_.insert(TrialId::of(t));
    done_ = done_at_open_;
    // Cut a record left half-written by a kill, so the next record starts on its own line.
    if (rf.truncated_tail) {
      fs::resize_file(path_, rf.valid_bytes, ec);
      if (ec) throw Error("cannot cut the interrupted last line of '" + path_.string() + "': " + ec.message());
      log::info("{}: removed the interrupted last line; resuming after {} trials", path_.string(),
                resumed_.size());
    }
    // A last record complete but without its newline (killed between the two) needs one.
    std::ifstream in(path_, std::ios::binary);
    in.seekg(-1, std::ios::end);
    need_newline = in.get() != '\n';
  }

  fd_ = UniqueFd(::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644));
  if (!fd_) throw Error("cannot write results file '" + path_.string() + "': " + std::strerror(errno));
  if (!exists && ::ftruncate(fd_.get(), 0) != 0)
    throw Error(path_.string() + ": cannot truncate: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_.get(), &st) != 0) throw Error(path_.string() + ": cannot stat: " + std::strerror(errno));
  size_ = static_cast<std::uint64_t>(st.st_size);
  try {
    if (!exists) {
      writeRecord(headerToJson(header_) + "\n");
    } else if (need_newline) {
      writeRecord("\n");
    }
    if (fsync_) ::fsync(fd_.get());
  } catch (...) {
    fd_.reset();
    // A header that did not fit leaves no file that later looks like a foreign one.
    if (!exists) ::unlink(path_.c_str());
    throw;
  }
}

ResultsWriter::~ResultsWriter() {
  try {
    close();
  } catch (...) {
  }
}

bool ResultsWriter::isDone(const TrialId& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return done_.count(id) > 0;
}

std::size_t ResultsWriter::written() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return written_;
}

void ResultsWriter::writeRecord(const std::string& data) {
  if (!failure_.empty()) throw Error(failure_);
  const bool over = disk_limit_ - std::min(disk_limit_, size_) < data.size();
  try {
    if (over) {
      writeAll(fd_.get(), data.substr(0, std::size_t(disk_limit_ - std::min(disk_limit_, size_))), path_);
      throw Error(path_.string() + ": write failed: " + std::strerror(ENOSPC) + " (GECCO_FAULT_DISK_BYTES)");
    }
    writeAll(fd_.get(), data, path_);
  } catch (const Error& e) {
    // Take back the part of the record that did get written, so the file ends with its last whole
    // record; if even that fails, the reader still skips a cut-short last line.
    const bool cut = ::ftruncate(fd_.get(), static_cast<off_t>(size_)) == 0;
    const std::size_t kept = done_at_open_.size() + written_;
    failure_ = std::string(e.what()) + "; " + path_.string() + " keeps its " + std::to_string(kept) +
               " complete trial records" + (cut ? "" : " (and a cut-short last line, skipped when it is read)") +
               "; free space, then continue the run with --resume";
    throw Error(failure_);
  }
  size_ += data.size();
}

void ResultsWriter::append(const TrialResult& r) {
  const std::string line = trialToJson(r) + "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  if (!fd_) throw Error(path_.string() + ": results writer is closed");
  if (!failure_.empty()) throw Error(failure_);
  const TrialId id = TrialId::of(r);
  if (!done_.insert(id).second) throw Error(path_.string() + ": trial " + id.str() + " was already written");
  try {
    writeRecord(line);
  } catch (...) {
    done_.erase(id);
    throw;
  }
  if (fsync_ && ::fsync(fd_.get()) != 0) throw Error(path_.string() + ": fsync failed: " + std::strerror(errno));
  ++written_;
}

bool ResultsWriter::failed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return !failure_.empty();
}

void ResultsWriter::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!fd_) return;
  if (fsync_) ::fsync(fd_.get());
  if (fd_.close() != 0) throw Error(path_.string() + ": close failed: " + std::strerror(errno));
}

// ---------------------------------------------------------------------------------------------

ResultsFile merge(const std::vector<fs::path>& part_dirs, const fs::path& out_dir) {
  if (part_dirs.empty()) throw Error("merge: no parts given");
  std::vector<ResultsFile> parts;
  parts.reserve(part_dirs.size());
  for (const auto& p : part_dirs) parts.push_back(readResults(p));

  const RunHeader& first = parts.front().header;
  const std::string first_name = parts.front().path.string();
  auto mismatch = [&](const ResultsFile& part, const std::string& what, const std::string& a, const std::string& b) {
    throw Error("merge: '" + part.path.string() + "' is from a different " + what + " ('" + b + "') than '" +
                first_name + "' ('" + a + "'); refusing to join them");
  };
  std::map<std::uint32_t, std::string> shard_owner;
  for (const auto& part : parts) {
    const RunHeader& h = part.header;
    if (h.suite_name != first.suite_name) mismatch(part, "suite", first.suite_name, h.suite_name);
    if (h.suite_digest != first.suite_digest) mismatch(part, "suite (digest)", first.suite_digest, h.suite_digest);
    if (h.revision != first.revision) mismatch(part, "binary (revision)", first.revision, h.revision);
    if (h.sim_params != first.sim_params) mismatch(part, "simulator setup", first.sim_params, h.sim_params);
    if (!h.contracts.empty() && !first.contracts.empty() && h.contracts != first.contracts) {
      const auto d = firstDifference(first.contracts, h.contracts);
      mismatch(part, "policy contract", d.first, d.second);
    }
    if (!h.identities.empty() && !first.identities.empty()) {
      const std::string d = policy::identitiesDiffer(first.identities, h.identities);
      if (!d.empty())
        throw Error("merge: '" + part.path.string() + "' ran other policy files or checkpoints than '" + first_name +
                    "': " + d + "; refusing to join them");
    }
    if (h.variant_params != first.variant_params || h.reference_variant != first.reference_variant) {
      const auto d = firstDifference(first.variant_params, h.variant_params);
      mismatch(part, "physics variant", d.first.empty() ? first.reference_variant : d.first,
               d.second.empty() ? h.reference_variant : d.second);
    }
    if (h.shard.count != first.shard.count)
      mismatch(part, "shard split", first.shard.str(), h.shard.str());
    if (h.perturbations != first.perturbations) {
      const auto d = firstDifference(first.perturbations, h.perturbations);
      mismatch(part, "perturbation", d.first, d.second);
    }
    if (h.terrains != first.terrains || h.policies != first.policies || h.levels != first.levels ||
        h.seeds != first.seeds || h.trials != first.trials)
      throw Error("merge: '" + part.path.string() + "' lists other terrains, policies or counts than '" +
                  first_name + "'; refusing to join them");
    if (part.truncated_tail)
      throw Error("merge: '" + part.path.string() +
                  "' was interrupted (its last line is cut short); resume that part before merging");
    auto [it, inserted] = shard_owner.emplace(h.shard.index, part.path.string());
    if (!inserted)
      throw Error("merge: shard " + h.shard.str() + " is given twice ('" + it->second + "' and '" +
                  part.path.string() + "')");
  }
  for (std::uint32_t i = 0; i < first.shard.count; ++i)
    if (!shard_owner.count(i))
      throw Error("merge: shard " + Shard{i, first.shard.count}.str() + " is missing (" +
                  std::to_string(parts.size()) + " of " + std::to_string(first.shard.count) + " parts given)");

  std::map<TrialId, std::string> owner;
  std::vector<TrialResult> all;
  for (const auto& part : parts) {
    for (const auto& t : part.trials) {
      auto [it, inserted] = owner.emplace(TrialId::of(t), part.path.string());
      if (!inserted)
        throw Error("merge: trial " + it->first.str() + " is in both '" + it->second + "' and '" +
                    part.path.string() + "' (overlapping shards)");
      all.push_back(t);
    }
  }
  if (const std::size_t expected = first.expectedTrials(); expected > 0 && all.size() != expected) {
    // Name one missing trial so the user can tell which part is short.
    std::string example;
    const std::vector<std::string> variants = first.variants.empty() ? std::vector<std::string>{""} : first.variants;
    const std::vector<std::string> levels = first.levels.empty() ? std::vector<std::string>{""} : first.levels;
    for (const auto& terrain : first.terrains)
      for (const auto& policy : first.policies)
        for (const auto& variant : variants)
          for (const auto& level : levels)
            for (std::uint32_t s = 0; s < first.seeds && example.empty(); ++s)
              for (std::uint32_t t = 0; t < first.trials && example.empty(); ++t)
                if (!owner.count(TrialId{terrain, policy, s, t, variant, level}))
                  example = TrialId{terrain, policy, s, t, variant, level}.str();
    throw Error("merge: the parts hold " + std::to_string(all.size()) + " of the run's " + std::to_string(expected) +
                " trials" + (example.empty() ? std::string() : " (e.g. " + example + " is missing)") +
                "; finish the parts (--resume) before merging");
  }

  // Carried, so that the merged folder resumes, traces and re-runs its gallery as its parts would.
  const std::optional<RunRecord> record = mergedRunRecord(part_dirs);

  prepareDirectory(out_dir);
  const fs::path out_file = out_dir / kTrialsFileName;
  std::error_code ec;
  if (fs::exists(out_file, ec))
    throw Error("merge: '" + out_file.string() + "' already exists; choose an empty output folder");

  ResultsFile merged;
  merged.path = out_file;
  merged.header = first;
  merged.header.shard = Shard{0, 1};
  merged.header.created = utcNowIso8601();
  merged.trials = std::move(all);
  sortCanonical(merged.trials, merged.header.terrains, merged.header.policies, merged.header.variants,
                merged.header.levels);
  writeResultsFile(out_file, merged.header, merged.trials);
  if (record) writeRunRecord(out_dir, *record);
  merged.valid_bytes = fs::file_size(out_file, ec);
  return merged;
}

}  // namespace gecco::eval
