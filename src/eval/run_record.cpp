#include "gecco/eval/run_record.hpp"

#include <limits>

#include "gecco/core/error.hpp"
#include "gecco/core/fs_query.hpp"
#include "gecco/core/json.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/terrain/terrain.hpp"
#include "run_folder.hpp"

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

// Keys in the order nlohmann's sorted object wrote them before JsonOut, so run.json reads as it did.
std::string recordJson(const RunRecord& r) {
  const SuiteOverrides& o = r.overrides;
  JsonOut ov = JsonOut::object();
  auto list = [&](const char* key, const std::vector<std::string>& v) {
    if (!v.empty()) ov.set(key, v);
  };
  std::vector<std::string> checkpoints, policies, terrains;
  for (const auto& x : o.checkpoints) checkpoints.push_back(absoluteAssignment(x));
  for (const auto& x : o.policies) policies.push_back(absoluteAssignment(x));
  // A terrain is a name of the project's or a file (terrain::isTerrainFile); only files become absolute.
  for (const auto& t : o.terrains) terrains.push_back(terrain::isTerrainFile(t) ? absolutePath(t) : t);
  if (o.batch_size) ov.set("batch", *o.batch_size);
  list("checkpoint", checkpoints);
  if (!o.engine.empty()) ov.set("engine", o.engine);
  list("only", o.only);
  list("policy", policies);
  if (!o.robot.empty()) ov.set("robot", absolutePath(o.robot));
  if (o.num_seeds) ov.set("seeds", *o.num_seeds);
  list("terrain", terrains);
  if (o.time_limit) ov.set("time_limit", *o.time_limit);
  if (o.trials_per_seed) ov.set("trials", *o.trials_per_seed);
  JsonOut j = JsonOut::object();
  j.set("format", kFormat).set("overrides", ov);
  if (!r.shard.empty()) j.set("shard", r.shard);
  j.set("suite", absolutePath(r.suite)).set("version", 1);
  return j.dump(2) + "\n";
}

}  // namespace

void writeRunRecord(const fs::path& dir, const RunRecord& r) {
  writeFileAtomically(dir / kRunRecordFile, recordJson(r), "the run's suite and overrides, for --resume");
}

std::optional<RunRecord> readRunRecord(const fs::path& dir) {
  const fs::path file = dir / kRunRecordFile;
  if (!pathExists(file)) return std::nullopt;
  // core JsonValue, like every file the harness reads back: a hand-edited run.json gets file:line:key.
  const JsonValue j = JsonValue::loadFile(file);
  if (!j.hasFormat(kFormat))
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
  if (const auto e = ov.find("engine")) o.engine = e->asString();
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

namespace {

Suite recordedSuite(const RunRecord& r) {
  Suite suite = loadSuite(findProjectFile(r.suite));
  applyOverrides(suite, r.overrides);
  return suite;
}

}  // namespace

Suite resumedSuite(const fs::path& dir, ResumeArgs& a, const std::string& to_give) {
  const std::optional<RunRecord> rec = readRunRecord(dir);
  if (!rec) {
    if (a.suite_file.empty())
      throw Error("--resume --out " + dir.string() + ": " + (dir / kRunRecordFile).string() +
                  " not found (a run folder from before run.json, or not a run folder): give " + to_give);
    return recordedSuite({a.suite_file, a.shard, a.overrides});
  }
  const bool as_recorded = a.suite_file.empty() && !a.overrides.any();
  if (a.suite_file.empty()) a.suite_file = rec->suite;
  if (a.shard.empty()) a.shard = rec->shard;
  if (!a.overrides.any()) a.overrides = rec->overrides;  // the command line's win; the header check guards them
  // A folder whose run died before its header was written has no results to prove the suite by
  // (the writer then starts the file anew, as for a fresh run).
  if (as_recorded && fileSize(dir / kTrialsFileName) > 0) return suiteOfRun(dir);
  return recordedSuite({a.suite_file, a.shard, a.overrides});
}

Suite suiteOfRun(const fs::path& dir, const std::string& suite_file) {
  const RunHeader header = readResultsHeader(dir);
  std::string source;
  Suite suite;
  if (suite_file.empty()) {
    const std::optional<RunRecord> rec = readRunRecord(dir);
    if (!rec)
      throw Error(dir.string() + ": no " + kRunRecordFile +
                  " (a run folder from before run.json, or not a run folder): give the run's suite file");
    source = rec->suite + " with the overrides of " + (dir / kRunRecordFile).string();
    suite = recordedSuite(*rec);
  } else {
    const fs::path file = findProjectFile(suite_file);
    if (!isRegularFile(file)) throw Error(dir.string() + ": no suite file '" + suite_file + "'");
    source = file.string();
    suite = loadSuite(file);
  }
  if (suite.digest() != header.suite_digest)
    throw Error(dir.string() + ": the run's suite, " + source + ", has digest " + suite.digest() +
                " and the run has " + header.suite_digest +
                ": the suite file, or a robot, terrain or policy file it names, changed since the run" +
                (suite_file.empty() ? "" : " (or the run had overrides: name its suite with --suite)") +
                "; its trials would not be the run's");
  return suite;
}

}  // namespace gecco::eval
