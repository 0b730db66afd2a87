// The command lines that README.md and docs/ show a user must parse against the real CLI: each is
// fed to `gecco-bench --dry-parse`, which runs CLI11's parse (subcommands, options, positionals,
// validators) and none of the work. A renamed option or subcommand then fails here, not for a reader.
#include <gtest/gtest.h>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <algorithm>
#include <filesystem>
#include <future>
#include <regex>
#include <yaml-cpp/yaml.h>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;

/// A command line found in a document. `mention` is an inline `code span` in prose, which may name a
/// command without its required arguments ("`gecco-bench merge` joins the parts"); a line of a code
/// block or a CI file is a command to copy and must parse completely.
struct DocCommand {
  std::string where;  // file:line
  std::string text;
  bool mention = false;
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

bool startsWith(const std::string& s, const std::string& p) { return s.compare(0, p.size(), p) == 0; }

bool isBenchCommand(const std::string& s) {
  for (const char* exe : {"gecco-bench", "build/gecco-bench", "./build/gecco-bench"}) {
    const std::string e(exe);
    if (s == e || startsWith(s, e + " ")) return true;
  }
  return false;
}

/// Shell-like word splitting of one command line: quotes and backslashes as a shell reads them;
/// the command ends at an unquoted pipe, list operator, redirection or comment.
std::vector<std::string> splitWords(const std::string& line) {
  std::vector<std::string> words;
  std::string cur;
  bool in_word = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '\'') {
      const auto end = line.find('\'', i + 1);
      cur += line.substr(i + 1, end == std::string::npos ? std::string::npos : end - i - 1);
      i = end == std::string::npos ? line.size() : end;
      in_word = true;
    } else if (c == '"') {
      for (++i; i < line.size() && line[i] != '"'; ++i) {
        if (line[i] == '\\' && i + 1 < line.size() && std::string("\"\\$`").find(line[i + 1]) != std::string::npos)
          ++i;
        cur += line[i];
      }
      in_word = true;
    } else if (c == '\\' && i + 1 < line.size()) {
      cur += line[++i];
      in_word = true;
    } else if (c == ' ' || c == '\t') {
      if (in_word) words.push_back(cur);
      cur.clear();
      in_word = false;
    } else if (std::string("|;&<>").find(c) != std::string::npos || (c == '#' && !in_word)) {
      break;
    } else {
      cur += c;
      in_word = true;
    }
  }
  if (in_word) words.push_back(cur);
  return words;
}

/// Inline code spans of one paragraph (lines joined, so that a span may wrap) that start with the
/// binary; `lines` holds each joined line's number.
void spanCommands(const std::vector<std::pair<int, std::string>>& lines, const std::string& file,
                  std::vector<DocCommand>& out) {
  std::string text;
  std::vector<std::pair<std::size_t, int>> starts;  // offset in text -> line number
  for (const auto& [n, l] : lines) {
    starts.emplace_back(text.size(), n);
    text += l + " ";
  }
  for (std::size_t b = text.find('`'); b != std::string::npos; b = text.find('`', b)) {
    const auto e = text.find('`', b + 1);
    if (e == std::string::npos) break;
    std::string span = text.substr(b + 1, e - b - 1);
    while (span.find("  ") != std::string::npos) span.replace(span.find("  "), 2, " ");
    span = trim(span);
    // The binary's name alone ("the binary is `build/gecco-bench`") names it; it is no command line.
    if (isBenchCommand(span) && span.find(' ') != std::string::npos) {
      int line = starts.front().second;
      for (const auto& [off, n] : starts)
        if (off <= b) line = n;
      out.push_back({file + ":" + std::to_string(line), span, true});
    }
    b = e + 1;
  }
}

/// Command lines of a markdown text: every logical line (backslash continuations joined) of a fenced
/// code block that starts with the gecco-bench binary, optionally after a `$ ` prompt, and every
/// inline code span outside the blocks that does.
std::vector<DocCommand> markdownCommands(const std::string& text, const std::string& file) {
  std::vector<DocCommand> out;
  std::istringstream in(text);
  std::string line, pending;
  std::vector<std::pair<int, std::string>> paragraph;
  int n = 0, pending_start = 0;
  bool fenced = false;
  while (std::getline(in, line)) {
    ++n;
    const std::string t = trim(line);
    if (startsWith(t, "```")) {
      spanCommands(paragraph, file, out);
      paragraph.clear();
      fenced = !fenced;
      pending.clear();
      continue;
    }
    if (fenced) {
      if (pending.empty()) pending_start = n;
      std::string part = t;
      const bool continued = !part.empty() && part.back() == '\\';
      if (continued) part.pop_back();
      pending += part + " ";
      if (continued) continue;
      std::string cmd = trim(pending);
      pending.clear();
      if (startsWith(cmd, "$ ")) cmd = trim(cmd.substr(2));
      if (isBenchCommand(cmd)) out.push_back({file + ":" + std::to_string(pending_start), cmd, false});
      continue;
    }
    if (t.empty()) {
      spanCommands(paragraph, file, out);
      paragraph.clear();
    } else {
      paragraph.emplace_back(n, t);
    }
  }
  spanCommands(paragraph, file, out);
  return out;
}

/// Command lines of a CI file (YAML): a line, after a list dash and a `run:` or `script:` key, that
/// starts with the binary; backslash continuations joined.
std::vector<DocCommand> ciFileCommands(const std::string& text, const std::string& file) {
  std::vector<DocCommand> out;
  std::istringstream in(text);
  std::string line, pending;
  int n = 0, start = 0;
  while (std::getline(in, line)) {
    ++n;
    std::string t = trim(line);
    if (pending.empty()) {
      if (startsWith(t, "- ")) t = trim(t.substr(2));
      for (const char* key : {"run:", "script:"})
        if (startsWith(t, key)) t = trim(t.substr(std::string(key).size()));
      if (!isBenchCommand(t)) continue;
      start = n;
    }
    const bool continued = !t.empty() && t.back() == '\\';
    if (continued) t.pop_back();
    pending += t + " ";
    if (continued) continue;
    out.push_back({file + ":" + std::to_string(start), trim(pending), false});
    pending.clear();
  }
  return out;
}

struct Outcome {
  int status = -1;
  std::string output;
};

/// Runs the binary with `--dry-parse` and the command's arguments (no shell), stdout and stderr joined.
Outcome dryParse(const std::vector<std::string>& words) {
  std::vector<std::string> args{GECCO_BENCH_EXE, "--dry-parse"};
  args.insert(args.end(), words.begin() + 1, words.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int fds[2];
  // Close-on-exec, so that a child spawned by another checking thread does not hold this pipe open.
  if (pipe2(fds, O_CLOEXEC) != 0) return {};
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 2);
  posix_spawn_file_actions_addclose(&fa, fds[0]);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(fds[1]);
  Outcome o;
  char buf[4096];
  for (ssize_t k; (k = read(fds[0], buf, sizeof buf)) > 0;) o.output.append(buf, static_cast<std::size_t>(k));
  close(fds[0]);
  if (rc != 0) return o;
  int status = 0;
  waitpid(pid, &status, 0);
  o.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

/// Empty when the command parses; else why not. A mention may leave out required arguments (CLI11
/// reports a missing one before an unknown option, so a mention without them is checked for its
/// subcommands only). A mention that stops short of a subcommand ("`gecco-bench plan`") fails: an
/// unknown subcommand gives the same message.
std::string check(const DocCommand& c) {
  const Outcome o = dryParse(splitWords(c.text));
  if (o.status == 0) return "";
  if (c.mention && o.status == 2 && o.output.find("is required") != std::string::npos &&
      o.output.find("A subcommand is required") == std::string::npos)
    return "";
  return c.where + ": `" + c.text + "` (exit " + std::to_string(o.status) + "): " + trim(o.output);
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<DocCommand> projectDocCommands() {
  const fs::path root(GECCO_SOURCE_DIR);
  std::vector<fs::path> files{root / "README.md"};
  if (fs::is_directory(root / "docs"))
    for (const auto& e : fs::recursive_directory_iterator(root / "docs"))
      if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin() + 1, files.end());
  std::vector<DocCommand> all;
  for (const fs::path& f : files) {
    const std::string rel = fs::relative(f, root).string();
    const std::string ext = f.extension().string();
    std::vector<DocCommand> found;
    if (ext == ".md") found = markdownCommands(readFile(f), rel);
    else if (ext == ".yml" || ext == ".yaml") found = ciFileCommands(readFile(f), rel);
    all.insert(all.end(), found.begin(), found.end());
  }
  return all;
}

TEST(DocCommands, EveryCommandLineInTheReadmeAndDocsParsesAgainstTheCli) {
  const std::vector<DocCommand> commands = projectDocCommands();
  std::size_t full = 0;
  for (const auto& c : commands) full += c.mention ? 0 : 1;
  // A checker that finds nothing passes anything: the README alone shows more than this.
  ASSERT_GE(full, 10u) << "too few command lines found in README.md and docs/";
  // Each check starts the binary (about 0.2 s of library loading): a few at a time.
  std::string failures;
  constexpr std::size_t kParallel = 4;
  for (std::size_t i = 0; i < commands.size(); i += kParallel) {
    std::vector<std::future<std::string>> running;
    for (std::size_t j = i; j < std::min(commands.size(), i + kParallel); ++j)
      running.push_back(std::async(std::launch::async, [&c = commands[j]] { return check(c); }));
    for (auto& r : running) {
      const std::string why = r.get();
      if (!why.empty()) failures += why + "\n";
    }
  }
  EXPECT_TRUE(failures.empty()) << failures;
  std::printf("checked %zu command lines (%zu mentions)\n", commands.size(), commands.size() - full);
}

TEST(DocCommands, ABogusOptionAnUnknownSubcommandOrAMissingArgumentInACodeBlockFails) {
  const std::string md =
      "# t\n"
      "```bash\n"
      "build/gecco-bench run bench/smoke.yaml --no-such-option 3\n"
      "gecco-bench frobnicate bench/smoke.yaml\n"
      "gecco-bench merge --out x\n"
      "gecco-bench compare --reference a.json --candidate b --tolerance lots\n"
      "gecco-bench run bench/smoke.yaml \\\n"
      "    --shard 1/8 --threads 2 --out run/part_1\n"
      "```\n"
      "A mention: `gecco-bench merge` and a wrong one: `gecco-bench\n"
      "frobnicate`, wrapped.\n";
  const std::vector<DocCommand> cs = markdownCommands(md, "t.md");
  ASSERT_EQ(cs.size(), 7u);
  EXPECT_NE(check(cs[0]), "");
  EXPECT_NE(check(cs[0]).find("no-such-option"), std::string::npos) << check(cs[0]);
  EXPECT_NE(check(cs[1]), "");
  EXPECT_NE(check(cs[2]), "");
  EXPECT_NE(check(cs[3]), "");
  EXPECT_EQ(cs[4].where, "t.md:7");
  EXPECT_EQ(check(cs[4]), "");
  EXPECT_TRUE(cs[5].mention);
  EXPECT_EQ(check(cs[5]), "");
  EXPECT_EQ(cs[6].text, "gecco-bench frobnicate");
  EXPECT_EQ(cs[6].where, "t.md:10");
  EXPECT_NE(check(cs[6]), "");
}

TEST(DocCommands, CiFileRunLinesAreFound) {
  const std::string yml =
      "steps:\n"
      "  - run: build/gecco-bench run bench/smoke.yaml --threads 2 --out run\n"
      "  - run: |\n"
      "      build/gecco-bench compare --reference results/smoke/summary.json \\\n"
      "        --candidate run --markdown verdict.md\n"
      "      echo done\n";
  const std::vector<DocCommand> cs = ciFileCommands(yml, "ci.yml");
  ASSERT_EQ(cs.size(), 2u);
  EXPECT_EQ(cs[1].where, "ci.yml:4");
  EXPECT_EQ(check(cs[0]), "");
  EXPECT_EQ(check(cs[1]), "");
}

TEST(DocCommands, WordsSplitAsAShellSplitsThemAndEndAtAPipeOrRedirection) {
  EXPECT_EQ(splitWords("gecco-bench run 'a b' \"c \\\"d\\\"\" e\\ f"),
            (std::vector<std::string>{"gecco-bench", "run", "a b", "c \"d\"", "e f"}));
  EXPECT_EQ(splitWords("gecco-bench report run | tee out.txt"),
            (std::vector<std::string>{"gecco-bench", "report", "run"}));
  EXPECT_EQ(splitWords("gecco-bench report run > out.txt"), (std::vector<std::string>{"gecco-bench", "report", "run"}));
  EXPECT_EQ(splitWords("gecco-bench report run   # a comment"),
            (std::vector<std::string>{"gecco-bench", "report", "run"}));
  EXPECT_EQ(splitWords("gecco-bench run s --shard $SLURM_ARRAY_TASK_ID/8 && echo"),
            (std::vector<std::string>{"gecco-bench", "run", "s", "--shard", "$SLURM_ARRAY_TASK_ID/8"}));
}

TEST(DocCommands, DryParseRunsNothing) {
  const fs::path out = fs::path(GECCO_TEST_OUTPUT_DIR) / "doc_commands_dry_parse_run";
  fs::remove_all(out);
  const Outcome o = dryParse({"gecco-bench", "run", "bench/smoke.yaml", "--trials", "1", "--out", out.string()});
  EXPECT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("dry-parse ok: gecco-bench run"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(out)) << "a dry parse must not start the run";
}

}  // namespace

// results/README.md says which binary produced each committed folder; the folder's summary.json
// says it too (its "revision"): a claim that is not the file's is a wrong claim.
TEST(DocCommands, ResultsReadmeNamesEachFoldersSummaryRevision) {
  const fs::path results = fs::path(GECCO_SOURCE_DIR) / "results";
  std::ifstream in(results / "README.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(results)) {
    const fs::path summary = entry.path() / "summary.json";
    if (!fs::is_regular_file(summary)) continue;
    const std::string name = entry.path().filename().string();
    std::ifstream js(summary);
    std::stringstream jss;
    jss << js.rdbuf();
    const std::string j = jss.str();
    const std::string key = "\"revision\": \"";
    auto at = j.find(key);
    if (at == std::string::npos) at = j.find("\"revision\":\"");
    ASSERT_NE(at, std::string::npos) << summary;
    const std::size_t v = j.find('"', j.find(':', at) + 1) + 1;
    const std::string revision = j.substr(v, 7);
    // The folder's bullet: from "- `name/" to the next bullet.
    const std::string head = "- `" + name + "/";
    const auto b = text.find(head);
    ASSERT_NE(b, std::string::npos) << "results/README.md does not describe results/" << name;
    const auto e = text.find("\n- ", b + 1);
    std::string bullet = text.substr(b, e == std::string::npos ? std::string::npos : e - b);
    // One space for every run of blanks and line breaks: a claim may wrap.
    std::string flat;
    for (char c : bullet) {
      const bool blank = c == ' ' || c == '\n';
      if (!(blank && !flat.empty() && flat.back() == ' ')) flat += blank ? ' ' : c;
    }
    bullet = flat;
    EXPECT_NE(bullet.find("binary `" + revision), std::string::npos)
        << "results/" << name << "/summary.json has revision " << revision << "; its README bullet says:\n" << bullet;
    ++checked;
  }
  EXPECT_GE(checked, 5);
}

namespace {

/// A suite file's counts, read straight from its YAML (not through gecco's loader).
struct SuiteCounts {
  long terrains = 0, policies = 0, seeds = 0, trials = 0;
  long perCell() const { return seeds * trials; }
  long total(long with_policies = 0) const { return terrains * (with_policies ? with_policies : policies) * perCell(); }
};

SuiteCounts suiteCounts(const std::string& rel) {
  const YAML::Node y = YAML::LoadFile(std::string(GECCO_SOURCE_DIR) + "/" + rel);
  return {static_cast<long>(y["terrains"].size()), static_cast<long>(y["policies"].size()), y["seeds"].as<long>(),
          y["trials"].as<long>()};
}

long number(std::string s) {
  s.erase(std::remove(s.begin(), s.end(), ','), s.end());
  return std::stol(s);
}

/// Every count a document states about a shipped suite, checked against the suite file: the rows of
/// docs/running.md's suites table (`| \`bench/x.yaml\` | ... 3 seeds x 16 ... | 864 |`, "for N policies"
/// when the figure counts added ones) and sentences of the form "(`bench/x.yaml`, 9 terrains x 3 seeds
/// x 16 trials = 48 per cell, 2 reference controllers, 864 trials)". Returns one line per disagreement;
/// `checked` counts the statements found.
std::vector<std::string> suiteCountErrors(const std::string& rel, const std::string& text, int* checked) {
  std::vector<std::string> errors;
  auto where = [&](std::size_t pos) {
    return rel + ":" + std::to_string(1 + std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
  };
  auto expect = [&](std::size_t pos, const std::string& suite, const std::string& what, long said, long is) {
    if (said != is)
      errors.push_back(where(pos) + ": " + suite + " " + what + " " + std::to_string(said) + ", the file gives " +
                       std::to_string(is));
  };
  const std::regex row(R"(\n\| `(bench/[a-z_]+\.yaml)` \| ([^|\n]*) \| ([0-9,]+)(?: for (\d+) policies)? \|)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), row); it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    const std::size_t pos = static_cast<std::size_t>(m.position(0)) + 1;
    const SuiteCounts c = suiteCounts(m[1].str());
    const std::string what = m[2].str();
    std::smatch n;
    if (std::regex_search(what, n, std::regex(R"((\d+) terrains x (\d+) policies x)"))) {
      expect(pos, m[1].str(), "terrains", number(n[1].str()), c.terrains);
      expect(pos, m[1].str(), "policies", number(n[2].str()), c.policies);
    }
    if (std::regex_search(what, n, std::regex(R"((\d+) seeds x (\d+))"))) {
      expect(pos, m[1].str(), "seeds", number(n[1].str()), c.seeds);
      expect(pos, m[1].str(), "trials per seed", number(n[2].str()), c.trials);
    }
    expect(pos, m[1].str(), "trials in all", number(m[3].str()), c.total(m[4].matched ? number(m[4].str()) : 0));
    ++*checked;
  }
  const std::regex sentence(
      R"(`(bench/[a-z_]+\.yaml)`, (\d+) terrains x (\d+) seeds x (\d+) trials = (\d+) per cell,\s+(\d+) [a-z ]+, ([0-9,]+) trials)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), sentence); it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    const std::size_t pos = static_cast<std::size_t>(m.position(0));
    const SuiteCounts c = suiteCounts(m[1].str());
    expect(pos, m[1].str(), "terrains", number(m[2].str()), c.terrains);
    expect(pos, m[1].str(), "seeds", number(m[3].str()), c.seeds);
    expect(pos, m[1].str(), "trials per seed", number(m[4].str()), c.trials);
    expect(pos, m[1].str(), "trials per cell", number(m[5].str()), c.perCell());
    expect(pos, m[1].str(), "policies", number(m[6].str()), c.policies);
    expect(pos, m[1].str(), "trials in all", number(m[7].str()), c.total());
    ++*checked;
  }
  return errors;
}

}  // namespace

TEST(DocCounts, TheSuiteFiguresInRunningAndCiAreTheSuiteFilesCounts) {
  // README.md's quick start is checked the same way once its figures are the smoke suite's again.
  int checked = 0;
  std::vector<std::string> errors;
  for (const char* rel : {"docs/running.md", "docs/ci.md"}) {
    const auto e = suiteCountErrors(rel, readFile(fs::path(GECCO_SOURCE_DIR) / rel), &checked);
    errors.insert(errors.end(), e.begin(), e.end());
  }
  EXPECT_GE(checked, 4) << "the suites table of docs/running.md (3 rows) and ci.md's smoke-suite sentence";
  for (const auto& e : errors) ADD_FAILURE() << e;
}

TEST(DocCounts, AFigureThatDisagreesWithItsSuiteFileIsNamedWithItsLine) {
  // The smoke suite as docs/running.md described it before its trials per seed doubled (3 x 8, 432).
  int checked = 0;
  const std::string doc =
      "intro\n\n| suite | what | trials | time |\n|---|---|---:|---|\n"
      "| `bench/smoke.yaml` | the same terrains, 3 seeds x 8: CI's gate | 432 | about 45 s |\n"
      "The gate (`bench/smoke.yaml`, 9 terrains x 3 seeds x 16 trials = 48 per cell,\n2 reference controllers, 864 trials).\n";
  const auto errors = suiteCountErrors("doc.md", doc, &checked);
  EXPECT_EQ(checked, 2);
  EXPECT_EQ(errors, (std::vector<std::string>{"doc.md:5: bench/smoke.yaml trials per seed 8, the file gives 16",
                                              "doc.md:5: bench/smoke.yaml trials in all 432, the file gives 864"}));
}
