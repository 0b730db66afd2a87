// gecco-bench terrain list | export | preview: the terrain suite from the command line.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "command.hpp"
#include "gecco/core/error.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/terrain/export.hpp"
#include "gecco/terrain/preview.hpp"
#include "gecco/terrain/terrain.hpp"

namespace gecco::app {
namespace {

// A trial's terrain: `--seed` and `--trial` are the indices of `trace` and of a results line; the
// suite seed is the suite's (bench/paper.yaml's by default), so that a preview shows what a trial met.
struct KeyArgs {
  std::string terrain;
  std::string suite = "bench/paper.yaml";
  std::optional<std::uint64_t> suite_seed;
  std::uint32_t seed_index = 0;
  std::uint32_t trial = 0;
};

void addKeyOptions(CLI::App* cmd, const std::shared_ptr<KeyArgs>& k) {
  cmd->add_option("terrain", k->terrain, "Terrain name (see 'terrain list') or a terrain .yaml file")->required();
  cmd->add_option("--suite", k->suite, "Suite whose seed makes the trial key")->capture_default_str();
  cmd->add_option("--seed", k->seed_index, "Seed index (0-based), the record's \"seed\", as in `trace`")
      ->capture_default_str();
  cmd->add_option("--trial", k->trial, "Trial index (0-based), the record's \"trial\", as in `trace`")
      ->capture_default_str();
  cmd->add_option_function<std::uint64_t>("--suite-seed", [k](const std::uint64_t& v) { k->suite_seed = v; },
                                          "Suite seed of the trial key (default: the suite's)");
}

TrialKey keyOf(const KeyArgs& k, const std::string& terrain_name) {
  const std::uint64_t seed = k.suite_seed ? *k.suite_seed : eval::loadSuite(findProjectFile(k.suite)).seed;
  return TrialKey{seed, terrain_name, k.seed_index, k.trial};
}

terrain::Terrain build(const KeyArgs& k) {
  const terrain::TerrainSpec spec = terrain::loadTerrainSpec(k.terrain);
  return terrain::generate(spec, keyOf(k, spec.name));
}

void list() {
  for (const auto& n : terrain::terrainNames()) {
    try {
      const auto s = terrain::loadTerrainSpec(n);
      std::printf("%-22s %-16s %s\n", n.c_str(), terrain::generatorName(s.generator), s.description.c_str());
    } catch (const Error& e) {
      std::printf("%-22s INVALID: %s\n", n.c_str(), e.what());
      exitCode() = 1;
    }
  }
}

RegisterCommand reg(30, [](CLI::App& root) {
  auto* t = root.add_subcommand("terrain", "The terrain suite: list, export meshes, preview images");
  t->require_subcommand(1);

  t->add_subcommand("list", "Shipped terrains (terrains/*.yaml) with their generator")->callback(list);

  auto ex = std::make_shared<KeyArgs>();
  auto out = std::make_shared<std::string>();
  auto* e = t->add_subcommand("export", "Write one trial's terrain as a mesh (.obj .stl .ply .glb) through assimp");
  addKeyOptions(e, ex);
  e->add_option("--out,-o", *out, "Output file; the extension picks the format")->required();
  e->callback([ex, out] {
    const auto fmt = terrain::meshFormatFromPath(*out);  // before generating: fail fast on a bad name
    const terrain::Terrain tr = build(*ex);
    terrain::exportMesh(tr.geometry, *out, fmt);
    std::printf("%s: %zu boxes, %zu heightfields -> %s\n", tr.name.c_str(), tr.geometry.boxes.size(),
                tr.geometry.heightfields.size(), out->c_str());
  });

  auto pv = std::make_shared<KeyArgs>();
  auto png = std::make_shared<std::string>();
  auto ppm = std::make_shared<double>(100.0);
  auto* p = t->add_subcommand("preview", "Top-down height map (PNG): colour scale, course line, goal mark, pits");
  addKeyOptions(p, pv);
  p->add_option("--png", *png, "Output PNG")->required();
  p->add_option("--ppm", *ppm, "Pixels per metre")->capture_default_str()->check(CLI::PositiveNumber);
  p->callback([pv, png, ppm] {
    const terrain::Terrain tr = build(*pv);
    terrain::PreviewOptions o;
    o.pixels_per_metre = *ppm;
    const TrialKey key = keyOf(*pv, tr.name);
    o.title = tr.name + "  (suite seed " + std::to_string(key.suite_seed) + ", seed " + std::to_string(key.seed_index) +
              ", trial " + std::to_string(key.trial_index) + ")";
    terrain::writePreviewPng(tr, *png, o);
    std::printf("%s -> %s\n", tr.name.c_str(), png->c_str());
  });
});

}  // namespace
}  // namespace gecco::app
