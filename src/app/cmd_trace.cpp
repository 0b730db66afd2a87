// gecco-bench trace: one trial of a suite re-run alone and recorded at every policy step, to see
// why it failed (where the feet were, which touched, where the plan wanted them, how the body moved).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include <cstdio>
#include <fstream>
#include <optional>

#include "command.hpp"
#include "gecco/core/error.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/core/suggest.hpp"
#include "gecco/eval/episode.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/run_record.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/eval/trace.hpp"
#include "gecco/render/scene.hpp"
#include "gecco/render/side_view.hpp"
#include "gecco/render/video.hpp"

namespace gecco::app {
namespace {

struct TraceArgs {
  std::string suite, run, terrain, policy, out, robot, png, video, frames, level, variant;
  std::string camera = "side", size = "640x360";
  double fps = 30.0;
  int seed = 0, trial = 0;
  std::optional<double> time_limit;
  std::vector<std::string> checkpoints;
  std::string engine;
};

render::RenderOptions renderOptions(const TraceArgs& a) {
  render::RenderOptions o;
  o.camera = render::parseCamera(a.camera);
  int w = 0, h = 0;
  char x = 0, rest = 0;
  if (std::sscanf(a.size.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || x != 'x')
    throw Error("--size '" + a.size + "': expected WIDTHxHEIGHT, e.g. 640x360");
  o.width = w;
  o.height = h;
  o.fps = a.fps;
  render::validate(o);
  return o;
}

int traceCommand(const TraceArgs& a) {
  // Rendering options are checked before the trial runs: a typo costs no simulation.
  const render::RenderOptions ro = renderOptions(a);
  if (a.suite.empty() == a.run.empty())
    throw Error("trace: give either a suite file or --run DIR (a run folder, whose run.json has the suite as it ran)");
  eval::Suite suite;
  if (!a.run.empty()) {
    suite = eval::suiteOfRun(a.run);
  } else {
    suite = eval::loadSuite(findProjectFile(a.suite));
  }
  // On top of the suite (and a run's overrides): this one terrain and policy, and trace's own options.
  eval::SuiteOverrides o;
  o.terrains = {a.terrain};
  // NAME=path.yaml adds (or replaces) NAME as in `run --policy`; either way the trace is NAME's.
  const auto eq = a.policy.find('=');
  if (eq != std::string::npos) {
    o.policies = {a.policy};
  } else {
    // Checked here: applyOverrides would name the --only it is given, a flag the user never typed.
    std::vector<std::string> names;
    for (const auto& p : suite.policies) names.push_back(p.name);
    if (std::find(names.begin(), names.end(), a.policy) == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw Error("--policy " + a.policy + ": the suite " + (a.run.empty() ? a.suite : "of --run " + a.run) +
                  " has no policy named '" + a.policy + "'" + didYouMean(a.policy, names) + " (it has: " + list +
                  "; NAME=path.yaml adds one)");
    }
  }
  o.only = {a.policy.substr(0, eq)};
  o.checkpoints = a.checkpoints;
  if (a.time_limit) o.time_limit = *a.time_limit;
  o.robot = a.robot;
  o.engine = a.engine;
  eval::applyOverrides(suite, o);
  const eval::TrialSpec spec =
      eval::findTrial(suite, suite.terrains.front().name, suite.policies.front().name, a.seed, a.trial, a.level, a.variant);
  const std::string out = a.out.empty() ? fmt::format("trace_{}_{}_s{}_t{}.csv", suite.terrains.front().name,
                                                      suite.policies.front().name, a.seed, a.trial)
                                        : a.out;
  eval::SuiteEnvironmentFactory factory(suite);
  // Opened after loading, so that bad input leaves no empty file behind.
  std::ofstream f(out);
  if (!f) throw Error("cannot write " + out);
  const eval::TrialTrace tr = eval::traceTrial(factory, spec);
  eval::writeTraceCsv(tr, f);
  f.close();
  if (!f) throw Error("writing " + out + " failed");
  std::printf("%s\n", eval::trialToJson(tr.result).c_str());
  std::printf("trace: %s (%zu steps of %.3f s)\n", out.c_str(), tr.steps.size(), tr.policy_dt);
  std::fflush(stdout);
  if (a.png.empty() && a.video.empty() && a.frames.empty()) return 0;
  const terrain::Terrain terrain = terrain::generate(factory.terrainSpec(spec.terrain_index), spec.key);
  if (!a.png.empty()) {
    render::drawSideView(tr, terrain, factory.robot().config.foot_contact_threshold, a.png);
    std::printf("side view: %s\n", a.png.c_str());
  }
  if (a.video.empty() && a.frames.empty()) return 0;
  // The trace was recorded with the policy's robot (its actuator); the bodies and feet are the suite's.
  render::SceneRenderer renderer(factory.policyRobot(spec.policy_index), terrain, ro);
  if (!a.video.empty()) {
    const render::VideoInfo v = render::writeVideo(renderer, tr, a.video);
    std::printf("video: %s (%d frames, %dx%d at %g fps, %s camera; drawn at %.0f frames/s)\n", a.video.c_str(),
                v.frames, v.width, v.height, v.fps, render::cameraName(ro.camera),
                v.render_seconds > 0 ? v.frames / v.render_seconds : 0.0);
  }
  if (!a.frames.empty()) {
    const render::VideoInfo v = render::writeFrames(renderer, tr, a.frames);
    std::printf("frames: %s/frame_*.png (%d frames, %dx%d at %g fps)\n", a.frames.c_str(), v.frames, v.width,
                v.height, v.fps);
  }
  return 0;
}

RegisterCommand reg(15, [](CLI::App& root) {
  auto args = std::make_shared<TraceArgs>();
  CLI::App* c = root.add_subcommand(
      "trace", "Re-run one trial of a suite alone and write its state at every policy step (CSV): why did it fail?");
  c->add_option("suite", args->suite, "Suite file (bench/paper.yaml, bench/smoke.yaml); or --run");
  c->add_option("--run", args->run,
                "Instead of the suite file: a run folder, whose run.json gives the suite as it ran (with its "
                "--policy, --terrain, --trials, ... overrides)");
  c->add_option("--terrain", args->terrain, "Terrain name (or file), as in `run --terrain`")->required();
  c->add_option("--policy", args->policy, "Policy name of the suite, or name=path.yaml, as in `run --policy`")->required();
  c->add_option("--seed", args->seed, "Seed index (0-based), the record's \"seed\"")->check(CLI::NonNegativeNumber);
  c->add_option("--trial", args->trial, "Trial index (0-based), the record's \"trial\"")->check(CLI::NonNegativeNumber);
  c->add_option("--level", args->level,
                "Perturbation level, the record's \"level\" (a suite with perturbation levels; default its first)");
  c->add_option("--out", args->out, "CSV file (default: trace_<terrain>_<policy>_s<seed>_t<trial>.csv)");
  c->add_option_function<double>("--time-limit", [args](const double& v) { args->time_limit = v; },
                                 "Seconds (default: the suite's)");
  c->add_option("--checkpoint", args->checkpoints, "NAME=model.onnx, as in `run --checkpoint`");
  c->add_option("--robot", args->robot, "robot.yaml replacing the suite's, as in `run --robot`");
  c->add_option("--variant", args->variant,
                "Physics variant, the record's \"variant\" (a suite with physics_variants; default its reference)");
  c->add_option("--engine", args->engine, "Physics engine, bullet or mujoco, as in `run --engine`");
  c->add_option("--png", args->png, "Also draw the trial from the side (terrain cut, base and feet paths) as PNG");
  c->add_option("--video", args->video, "Also render the trial in 3-D into this MP4 (H.264; needs ffmpeg)");
  c->add_option("--frames", args->frames, "Also render the trial in 3-D as PNG frames into this folder");
  c->add_option("--camera", args->camera, "side (from the right, following), follow (behind, above) or top")
      ->capture_default_str();
  c->add_option("--size", args->size, "Frame size WIDTHxHEIGHT (even numbers)")->capture_default_str();
  c->add_option("--fps", args->fps, "Frames per second of simulated time")->capture_default_str();
  c->callback([args] { exitCode() = traceCommand(*args); });
});

}  // namespace
}  // namespace gecco::app
