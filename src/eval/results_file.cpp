// trials.jsonl as a file: read (a killed run's last line tolerated), sorted, written whole. The
// encoding of a line is results_json.cpp's, the writer while a run goes results_writer.cpp's, the
// joining of shard parts results_merge.cpp's.
#include "gecco/eval/results_file.hpp"

#include <algorithm>
#include <ctime>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "gecco/core/error.hpp"
#include "gecco/core/fs_query.hpp"
#include "gecco/core/json.hpp"
#include "gecco/core/log.hpp"
#include "results_json.hpp"
#include "run_folder.hpp"

namespace fs = std::filesystem;

namespace gecco::eval {

namespace {

fs::path trialsPath(const fs::path& p) {
  std::error_code ec;
  if (fs::is_directory(p, ec)) return p / kTrialsFileName;
  return p;
}

std::string where(const fs::path& file, std::size_t line) {
  return file.string() + ":" + std::to_string(line);
}

std::map<std::string, std::size_t> orderMap(const std::vector<std::string>& names) {
  std::map<std::string, std::size_t> m;
  for (std::size_t i = 0; i < names.size(); ++i) m.emplace(names[i], i);
  return m;
}

}  // namespace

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

namespace {

std::ifstream openResults(const fs::path& file) {
  if (!pathExists(file)) throw Error(file.string() + ": no such results file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file.string() + ": cannot open results file for reading");
  return in;
}

}  // namespace

ResultsFile readResults(const fs::path& path) {
  const fs::path file = trialsPath(path);
  std::ifstream in = openResults(file);
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseResults(ss.str(), file);
}

RunHeader readResultsHeader(const fs::path& path) {
  const fs::path file = trialsPath(path);
  std::ifstream in = openResults(file);
  std::string first;
  std::getline(in, first);
  return parseResults(first, file).header;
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
      if (!j || !isResultsHeader(*j))
        throw Error(where(file, 1) + ": not a gecco-bench results file (the first line is not a '" +
                    kResultsFormatName + "' header)");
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
  writeFileAtomically(file, data);
}

void sortResultsFile(const fs::path& run_dir_or_file) {
  ResultsFile rf = readResults(run_dir_or_file);
  sortCanonical(rf.trials, rf.header.terrains, rf.header.policies, rf.header.variants, rf.header.levels);
  // A cut-short tail is dropped here, as the reader does.
  writeResultsFile(rf.path, rf.header, rf.trials);
}

}  // namespace gecco::eval
