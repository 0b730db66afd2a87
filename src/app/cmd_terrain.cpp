// gecco-bench terrain list | export | preview: the terrain suite from the command line.
#include <cstdio>
#include <memory>
#include <string>

#include "command.hpp"
#include "gecco/core/error.hpp"
#include "gecco/terrain/export.hpp"
#include "gecco/terrain/preview.hpp"
#include "gecco/terrain/terrain.hpp"

namespace gecco::app {
namespace {

struct KeyArgs {
  std::string terrain;
  std::uint64_t seed = 0;
  std::uint32_t seed_index = 0;
  std::uint32_t trial = 0;
};

void addKeyOptions(CLI::App* cmd, KeyArgs& k) {
  cmd->add_option("terrain", k.terrain, "Terrain name (see 'terrain list') or a terrain .yaml file")->required();
  cmd->add_option("--seed", k.seed, "Suite seed of the trial key")->capture_default_str();
  cmd->add_option("--seed-index", k.seed_index, "Seed index of the trial key")->capture_default_str();
  cmd->add_option("--trial", k.trial, "Trial index of the trial key")->capture_default_str();
}

terrain::Terrain build(const KeyArgs& k) {
  const terrain::TerrainSpec spec = terrain::loadTerrainSpec(k.terrain);
  return terrain::generate(spec, TrialKey{k.seed, spec.name, k.seed_index, k.trial});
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
  addKeyOptions(e, *ex);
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
  addKeyOptions(p, *pv);
  p->add_option("--png", *png, "Output PNG")->required();
  p->add_option("--ppm", *ppm, "Pixels per metre")->capture_default_str()->check(CLI::PositiveNumber);
  p->callback([pv, png, ppm] {
    const terrain::Terrain tr = build(*pv);
    terrain::PreviewOptions o;
    o.pixels_per_metre = *ppm;
    o.title = tr.name + "  (seed " + std::to_string(pv->seed) + ", seed index " + std::to_string(pv->seed_index) +
              ", trial " + std::to_string(pv->trial) + ")";
    terrain::writePreviewPng(tr, *png, o);
    std::printf("%s -> %s\n", tr.name.c_str(), png->c_str());
  });
});

}  // namespace
}  // namespace gecco::app
