// gecco-bench: the command line. Each module's subcommands live in their own cmd_*.cpp file.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "command.hpp"
#include "gecco/core/error.hpp"
#include "gecco/core/log.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/core/suggest.hpp"

namespace gecco::app {

std::vector<std::pair<int, CommandFactory>>& CommandRegistry::entries() {
  static std::vector<std::pair<int, CommandFactory>> e;
  return e;
}

RegisterCommand::RegisterCommand(int order, CommandFactory f) {
  CommandRegistry::entries().emplace_back(order, std::move(f));
}

int& exitCode() {
  static int code = 0;
  return code;
}

}  // namespace gecco::app

namespace {

// Dry parsing keeps every option, positional and validator check but does none of the work the
// commands would do. Thrown by the root's parse-complete callback in --dry-parse mode: CLI11 runs it after every
// option, requirement and check, before any subcommand's callback. The callbacks are left in place
// (not replaced by empty ones) because they own the state their options write into: dropping them
// freed that state, and parsing then wrote into freed memory (a crash depending on stack layout).
struct DryParseDone {};

std::string parsedPath(CLI::App& app) {
  std::string path;
  for (CLI::App* sub : app.get_subcommands()) path += " " + sub->get_name() + parsedPath(*sub);
  return path;
}

// A hint for a command line CLI11 refused: the subcommand or long option nearest to a mistyped one
// ("rnu" -> run, "--trails" -> --trials). CLI11 says only "A subcommand is required" or "not
// expected". Walks the words as CLI11 does: subcommands descend, an option's value is skipped, and
// the options of the subcommands passed count too (fallthrough).
std::string typoHint(CLI::App& root, int argc, char** argv) {
  CLI::App* app = &root;
  std::vector<CLI::App*> chain{&root};
  auto findOption = [&](const std::string& lname) -> const CLI::Option* {
    for (const CLI::App* a : chain)
      for (const CLI::Option* o : a->get_options())
        for (const auto& l : o->get_lnames())
          if (l == lname) return o;
    return nullptr;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string w = argv[i];
    if (w == "--") break;
    if (w.size() > 2 && w.compare(0, 2, "--") == 0) {
      const std::string name = w.substr(2, w.find('=') == std::string::npos ? std::string::npos : w.find('=') - 2);
      const CLI::Option* o = findOption(name);
      if (!o) {
        std::vector<std::string> known;
        for (const CLI::App* a : chain)
          for (const CLI::Option* opt : a->get_options())
            for (const auto& l : opt->get_lnames()) known.push_back("--" + l);
        return "unknown option '--" + name + "'" + gecco::didYouMean("--" + name, known);
      }
      if (w.find('=') == std::string::npos && o->get_expected_max() > 0 && o->get_type_size_max() > 0) ++i;  // its value
      continue;
    }
    if (w.size() == 2 && w[0] == '-') {
      bool takes_value = false;
      for (const CLI::App* a : chain)
        for (const CLI::Option* o : a->get_options())
          for (const auto& sn : o->get_snames())
            takes_value |= sn == w.substr(1) && o->get_expected_max() > 0 && o->get_type_size_max() > 0;
      if (takes_value) ++i;
      continue;
    }
    if (w.size() > 1 && w[0] == '-') continue;
    CLI::App* sub = nullptr;
    for (CLI::App* s : app->get_subcommands([](const CLI::App*) { return true; }))
      if (s->check_name(w)) sub = s;
    if (sub) {
      app = sub;
      chain.push_back(sub);
      continue;
    }
    if (app->get_require_subcommand_min() > 0) {
      std::vector<std::string> known;
      for (CLI::App* s : app->get_subcommands([](const CLI::App*) { return true; })) known.push_back(s->get_name());
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      const std::string where = app == &root ? "" : " of '" + app->get_name() + "'";
      return "unknown subcommand '" + w + "'" + where + gecco::didYouMean(w, known) + " (known: " + list + ")";
    }
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace gecco;
  // Hidden first argument `--dry-parse`: validate a command line against the real CLI and run nothing
  // (exit 0 if it parses, 2 if not). The documentation test checks every command of README.md and
  // docs/ this way, so a renamed option breaks the build of the docs, not a user's first try.
  // The hints and reports print commands starting with the binary as it was run (not on PATH
  // unless installed).
  setInvocation(argv[0]);
  const bool dry_parse = argc > 1 && std::strcmp(argv[1], "--dry-parse") == 0;
  if (dry_parse) {
    argv[1] = argv[0];
    ++argv;
    --argc;
  }
  CLI::App root{"gecco-bench: a benchmark harness for legged-robot locomotion policies on Bullet"};
  root.require_subcommand(1);
  // -q and -v are accepted after the subcommand too (`gecco-bench run bench/smoke.yaml -q`).
  root.fallthrough();
  // Flag callbacks run before subcommand callbacks, so the level is set before any work starts.
  root.add_flag_callback("-v,--verbose", [] { log::setLevel(log::Level::Debug); }, "Debug logging");
  root.add_flag_callback("-q,--quiet", [] { log::setLevel(log::Level::Warn); }, "Warnings and errors only");
  root.set_version_flag("--version", "gecco-bench " + gitRevision());

  auto& entries = app::CommandRegistry::entries();
  std::stable_sort(entries.begin(), entries.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [order, factory] : entries) factory(root);
  if (dry_parse) root.parse_complete_callback([] { throw DryParseDone{}; });

  try {
    root.parse(argc, argv);
  } catch (const DryParseDone&) {
    std::printf("dry-parse ok: gecco-bench%s\n", parsedPath(root).c_str());
    return 0;
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error is "bad input" (2), like a bad file.
    if (e.get_exit_code() == 0) return root.exit(e);
    // The same prefix as every other error, and the likely typo named.
    const std::string hint = typoHint(root, argc, argv);
    std::fprintf(stderr, "gecco-bench: error: %s\nRun with --help for more information.\n",
                 hint.empty() ? e.what() : hint.c_str());
    return 2;
  } catch (const gecco::Error& e) {
    std::fprintf(stderr, "gecco-bench: error: %s\n", e.what());
    return app::exitCode() != 0 ? app::exitCode() : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gecco-bench: error: %s\n", e.what());
    return 2;
  }
  return app::exitCode();
}
