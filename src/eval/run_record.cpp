#include "gecco/eval/run_record.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <limits>

#include "gecco/core/error.hpp"
#include "gecco/core/fs_query.hpp"
#include "gecco/core/json.hpp"
#include "gecco/core/paths.hpp"

namespace gecco::eval {
namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "gecco-bench-run-args";

std::string absolutePath(const std::string& p) { return fs::absolute(findProjectFile(p)).lexically_normal().string(); }

// NAME=path with the path made absolute.
std::string absoluteAssignment(const std::string& arg) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos) return arg;
  return arg.substr(0, eq + 1) + absolutePath(arg.substr(eq + 1));
}

std::string recordJson(const RunRecord& r) {
  const SuiteOverrides& o = r.overrides;
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = 1;
  j["suite"] = absolutePath(r.suite);
  if (!r.shard.empty()) j["shard"] = r.shard;
  nlohmann::json ov = nlohmann::json::object();
  auto list = [&](const char* key, const std::vector<std::string>& v, bool paths) {
    if (v.empty()) return;
    nlohmann::json a = nlohmann::json::array();
    for (const auto& x : v) a.push_back(paths ? absoluteAssignment(x) : x);
    ov[key] = a;
  };
  list("policy", o.policies, true);
  list("checkpoint", o.checkpoints, true);
  list("only", o.only, false);
  // A terrain is a name of the project's or a file; only files become absolute.
  std::vector<std::string> terrains;
  for (const auto& t : o.terrains)
    terrains.push_back(t.find('/') != std::string::npos || fs::path(t).has_extension() ? absolutePath(t) : t);
  list("terrain", terrains, false);
  if (!o.robot.empty()) ov["robot"] = absolutePath(o.robot);
  if (o.trials_per_seed) ov["trials"] = *o.trials_per_seed;
  if (o.num_seeds) ov["seeds"] = *o.num_seeds;
  if (o.batch_size) ov["batch"] = *o.batch_size;
  if (o.time_limit) ov["time_limit"] = *o.time_limit;
  j["overrides"] = ov;
  return j.dump(2) + "\n";
}

}  // namespace

void writeRunRecord(const fs::path& dir, const RunRecord& r) {
  const fs::path file = dir / kRunRecordFile, tmp = dir / (std::string(kRunRecordFile) + ".tmp");
  {
    std::ofstream f(tmp);
    f << recordJson(r);
    // The data reaches the disk at close: a full disk shows only there (an empty run.json would
    // make the folder impossible to resume by itself).
    f.close();
    if (!f) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw Error("cannot write " + file.string() + " (the run's suite and overrides, for --resume)");
    }
  }
  fs::rename(tmp, file);
}

std::optional<RunRecord> readRunRecord(const fs::path& dir) {
  const fs::path file = dir / kRunRecordFile;
  if (!pathExists(file)) return std::nullopt;
  // core JsonValue, like every file the harness reads back: a hand-edited run.json gets file:line:key.
  const JsonValue j = JsonValue::loadFile(file);
  if (!j.isObject() || !j.has("format") || !j.at("format").isString() || j.at("format").asString() != kFormat)
    throw Error(file.string() + ": not a gecco-bench run.json (no \"format\": \"" + kFormat + "\")");
  RunRecord r;
  r.suite = j.at("suite").asString();
  if (const auto shard = j.find("shard")) r.shard = shard->asString();
  const JsonValue ov = j.at("overrides");
  auto list = [&](const char* key) {
    const auto v = ov.find(key);
    return v ? v->asStringVector() : std::vector<std::string>{};
  };
  // Range checks are the suite's, as for the same value given on the command line.
  auto count = [&](const char* key, std::optional<int>& out) {
    if (const auto v = ov.find(key))
      out = static_cast<int>(v->asInt(std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
  };
  SuiteOverrides& o = r.overrides;
  o.policies = list("policy");
  o.checkpoints = list("checkpoint");
  o.only = list("only");
  o.terrains = list("terrain");
  if (const auto robot = ov.find("robot")) o.robot = robot->asString();
  count("trials", o.trials_per_seed);
  count("seeds", o.num_seeds);
  count("batch", o.batch_size);
  if (const auto t = ov.find("time_limit")) o.time_limit = t->asNumberOrNaN();
  return r;
}

std::optional<RunRecord> mergedRunRecord(const std::vector<fs::path>& part_dirs) {
  std::optional<RunRecord> merged;
  std::string merged_text, with, without;
  for (const auto& dir : part_dirs) {
    const fs::path where = isDirectory(dir) ? dir : dir.parent_path();
    std::optional<RunRecord> r = readRunRecord(where);
    if (!r) {
      if (without.empty()) without = where.string();
    } else {
      r->shard.clear();  // the one field the parts of one run differ in
      const std::string text = recordJson(*r);
      if (merged && text != merged_text)
        throw Error("merge: '" + (where / kRunRecordFile).string() + "' records another suite or other overrides than '" +
                    with + "'; refusing to join them:\n" + merged_text + "versus\n" + text);
      if (!merged) merged = r, merged_text = text, with = (where / kRunRecordFile).string();
    }
    // All or nothing: a merged folder with the record of some parts would claim to know how the others ran.
    if (merged && !without.empty())
      throw Error("merge: '" + without + "' has no " + kRunRecordFile + " while '" + with +
                  "' exists; refusing to join them (the parts of one run all have it, or all lack it)");
  }
  return merged;
}

Suite suiteOf(const RunRecord& r) {
  Suite suite = loadSuite(findProjectFile(r.suite));
  applyOverrides(suite, r.overrides);
  return suite;
}

}  // namespace gecco::eval
