// Joining the shard parts of one run (results_merge.hpp).
#include "gecco/eval/results_merge.hpp"

#include <map>
#include <optional>

#include "gecco/core/error.hpp"
#include "gecco/eval/header_check.hpp"
#include "gecco/eval/run_record.hpp"
#include "run_folder.hpp"

namespace fs = std::filesystem;

namespace gecco::eval {

ResultsFile merge(const std::vector<fs::path>& part_dirs, const fs::path& out_dir) {
  if (part_dirs.empty()) throw Error("merge: no parts given");
  std::vector<ResultsFile> parts;
  parts.reserve(part_dirs.size());
  for (const auto& p : part_dirs) parts.push_back(readResults(p));

  const RunHeader& first = parts.front().header;
  const std::string first_name = parts.front().path.string();
  std::map<std::uint32_t, std::string> shard_owner;
  for (const auto& part : parts) {
    const RunHeader& h = part.header;
    if (const auto d = refusal(headerDifferences(first, h, HeaderUse::Merge)))
      throw Error("merge: '" + part.path.string() + "' is from a different " + d->what + " ('" + d->second + "') than '" +
                  first_name + "' ('" + d->first + "'); refusing to join them");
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

  prepareRunDirectory(out_dir);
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
