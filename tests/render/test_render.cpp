// Rendered trials: an MP4 and PNG frames that decode to the frames a trial's length asks for, show
// the robot where the camera looks, and leave the trial's record as the runner gives it.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <nlohmann/json.hpp>
#include <sstream>

#include "gecco/eval/episode.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/runner.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/eval/trace.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/render/scene.hpp"
#include "gecco/render/video.hpp"
#include "support/shared_data.hpp"

using namespace gecco;
namespace fs = std::filesystem;

namespace {

// One folder per process: ctest runs each test in a process of its own, two at a time.
const fs::path kOut = fs::path(GECCO_TEST_OUTPUT_DIR) / "render" / ("p" + std::to_string(getpid()));

// A process's folder goes when all its tests passed (what failed stays to be looked at).
class RemoveOutputWhenPassed : public ::testing::Environment {
 public:
  void TearDown() override {
    if (::testing::UnitTest::GetInstance()->Passed()) fs::remove_all(kOut);
  }
};
[[maybe_unused]] ::testing::Environment* const kCleanUp =
    ::testing::AddGlobalTestEnvironment(new RemoveOutputWhenPassed);

fs::path suiteFile() {
  fs::create_directories(kOut);
  const std::string src = GECCO_SOURCE_DIR;
  const fs::path p = kOut / "render.yaml";
  // The shipped reference controllers (no ../shared needed), 2 s trials on flat ground.
  std::ofstream(p) << "name: render\nseed: 5\nseeds: 1\ntrials: 2\nrobot: " << src
                   << "/robots/anymal_c/robot.yaml\nterrains: [flat]\npolicies:\n  contact: " << src
                   << "/policies/contact_ref.yaml\n  velocity: " << src
                   << "/policies/velocity_ref.yaml\nplanner:\n  gait: trot\n  duration: 2\n  initial_duration: 10\n"
                      "time_limit: 2.0\nsuccess_distance: 5.0\n";
  return p;
}

struct Traced {
  eval::Suite suite;
  std::unique_ptr<eval::SuiteEnvironmentFactory> factory;
  eval::TrialSpec spec;
  eval::TrialTrace trace;
  terrain::Terrain terrain;
};

Traced traced(const std::string& policy) {
  Traced t;
  t.suite = eval::loadSuite(suiteFile());
  t.factory = std::make_unique<eval::SuiteEnvironmentFactory>(t.suite);
  t.spec = eval::findTrial(t.suite, "flat", policy, 0, 0);
  t.trace = eval::traceTrial(*t.factory, t.spec);
  t.terrain = terrain::generate(t.factory->terrainSpec(t.spec.terrain_index), t.spec.key);
  return t;
}

render::RenderOptions small() {
  render::RenderOptions o;
  o.width = 192;
  o.height = 108;
  o.hold_end = 0.0;
  return o;
}

// Frames at 0, 1/30, ... up to the trial's end: counted from the record's time, not the renderer.
int expectedFrames(const eval::TrialTrace& tr, double fps) {
  return static_cast<int>(std::floor(tr.result.time * fps + 1e-6)) + 1;
}

// The base's orange (SceneRenderer::baseColor, lit): red well above green, green well above blue.
bool robotOrange(const cv::Vec3b& bgr) {
  const int b = bgr[0], g = bgr[1], r = bgr[2];
  return r > 90 && r > 1.6 * g && g > 1.6 * b + 5;
}

struct Blob {
  int count = 0;
  double cx = 0, cy = 0;
};

Blob orangeBlob(const cv::Mat& bgr) {
  Blob o;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x)
      if (robotOrange(bgr.at<cv::Vec3b>(y, x))) {
        ++o.count;
        o.cx += x;
        o.cy += y;
      }
  if (o.count > 0) o.cx /= o.count, o.cy /= o.count;
  return o;
}

struct CliRun {
  int exit_code = -1;
  std::string output;
};

CliRun cli(const std::string& args, const std::string& name) {
  const fs::path out = kOut / (name + ".out");
  const std::string cmd = std::string("'") + GECCO_BENCH_EXE + "' " + args + " > '" + out.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  CliRun r;
  if (status != -1 && WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  std::ifstream f(out);
  r.output.assign(std::istreambuf_iterator<char>(f), {});
  return r;
}

}  // namespace

TEST(RenderVideo, AnMp4DecodesToOneFrameEveryThirtiethOfASecondOfTheTrialAtItsSize) {
  const Traced t = traced("contact");
  render::SceneRenderer r(t.factory->policyRobot(t.spec.policy_index), t.terrain, small());
  const fs::path mp4 = kOut / "contact.mp4";
  fs::remove(mp4);
  render::writeVideo(r, t.trace, mp4);

  cv::VideoCapture cap(mp4.string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(cap.isOpened()) << mp4;
  EXPECT_DOUBLE_EQ(cap.get(cv::CAP_PROP_FPS), 30.0);
  int frames = 0;
  cv::Mat f;
  while (cap.read(f)) {
    ++frames;
    EXPECT_EQ(f.cols, 192);
    EXPECT_EQ(f.rows, 108);
  }
  EXPECT_NEAR(t.trace.result.time, 2.0, 1e-9);  // the time limit: the reference trot stands its 2 s
  EXPECT_EQ(frames, expectedFrames(t.trace, 30.0));
  EXPECT_EQ(frames, 61);
}

TEST(RenderFrames, PngFramesShowTheOrangeBaseWhereEachCameraLooks) {
  const Traced t = traced("velocity");
  const fs::path dir = kOut / "frames_side";
  fs::remove_all(dir);
  render::RenderOptions o = small();
  o.fps = 10.0;
  o.overlay = false;  // its band darkens the top half of so small a frame
  render::SceneRenderer side(t.factory->policyRobot(t.spec.policy_index), t.terrain, o);
  render::writeFrames(side, t.trace, dir);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.path().extension() == ".png";
  EXPECT_EQ(files, expectedFrames(t.trace, 10.0));

  // Every camera aims at the base: its orange must be there, around the image's centre.
  for (const auto& [name, frame] : {std::pair<std::string, cv::Mat>{"side", cv::imread((dir / "frame_00000.png").string())}}) {
    ASSERT_FALSE(frame.empty()) << name;
    ASSERT_EQ(frame.cols, 192);
    ASSERT_EQ(frame.rows, 108);
    const Blob b = orangeBlob(frame);
    // At 3.2 m a 108 px high frame spans 2.33 m (40 degrees): the base's 0.58 x 0.18 m side is
    // ~27 x 8 px, some of it behind the legs.
    EXPECT_GT(b.count, 60) << name;
    EXPECT_NEAR(b.cx, 96, 192 * 0.1) << name;
    EXPECT_NEAR(b.cy, 54, 108 * 0.15) << name;
  }
  for (render::Camera cam : {render::Camera::Follow, render::Camera::Top}) {
    o.camera = cam;
    render::SceneRenderer r(t.factory->policyRobot(t.spec.policy_index), t.terrain, o);
    const terrain::RgbImage img = r.renderFrame(t.trace, 5);
    cv::Mat rgb(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.pixels.data())), bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    const Blob b = orangeBlob(bgr);
    EXPECT_GT(b.count, 60) << render::cameraName(cam);
    EXPECT_NEAR(b.cx, 96, 192 * 0.15) << render::cameraName(cam);
    EXPECT_NEAR(b.cy, 54, 108 * 0.2) << render::cameraName(cam);
  }
}

TEST(RenderFrames, AFrameWithoutTheRobotHasNoneOfItsOrange) {
  // The same scene with the robot's joints made invalid (so it is not drawn): the orange counted
  // above is the robot's and nothing else's.
  Traced t = traced("velocity");
  for (auto& s : t.trace.steps) s.q.setConstant(std::nan(""));
  render::RenderOptions o = small();
  o.overlay = false;
  render::SceneRenderer r(t.factory->policyRobot(t.spec.policy_index), t.terrain, o);
  const terrain::RgbImage img = r.renderFrame(t.trace, 0);
  cv::Mat rgb(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.pixels.data())), bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  EXPECT_EQ(orangeBlob(bgr).count, 0);
}

// The rows of a frame where the overlay drew text: pixels that are neither the scene as drawn without
// the overlay nor that scene under the band's darkening (x 0.45); one run of such rows per line of text.
int overlayTextLines(const terrain::RgbImage& with, const terrain::RgbImage& without) {
  const cv::Mat on(with.height, with.width, CV_8UC3, const_cast<std::uint8_t*>(with.pixels.data()));
  const cv::Mat off(without.height, without.width, CV_8UC3, const_cast<std::uint8_t*>(without.pixels.data()));
  const cv::Mat dark = off * 0.45;
  int lines = 0;
  bool in_line = false;
  for (int y = 0; y < on.rows; ++y) {
    bool text = false;
    for (int x = 0; x < on.cols && !text; ++x)
      text = on.at<cv::Vec3b>(y, x) != off.at<cv::Vec3b>(y, x) && on.at<cv::Vec3b>(y, x) != dark.at<cv::Vec3b>(y, x);
    lines += text && !in_line;
    in_line = text;
  }
  return lines;
}

TEST(RenderFrames, TheOverlayShowsTheOutcomeFromTheFrameWhereTheTrialEnds) {
  // Two lines (suite/trial/policy; time/distance) until the end, a third (the outcome) from the last step.
  const Traced t = traced("velocity");
  render::RenderOptions o = small();
  render::RenderOptions bare = o;
  bare.overlay = false;
  const robot::Robot& robot = t.factory->policyRobot(t.spec.policy_index);
  render::SceneRenderer with(robot, t.terrain, o), without(robot, t.terrain, bare);
  const double end = t.trace.steps.back().time;
  ASSERT_GT(end, 1.0);
  for (double at : {0.0, 0.5 * end, end - 0.1})
    EXPECT_EQ(overlayTextLines(with.renderAt(t.trace, at), without.renderAt(t.trace, at)), 2) << "at " << at << " s";
  EXPECT_EQ(overlayTextLines(with.renderAt(t.trace, end), without.renderAt(t.trace, end)), 3);
}

TEST(RenderFrames, TheOfficialDescriptionsVisualMeshesAreDrawnInsteadOfPrimitives) {
  GECCO_REQUIRE_SHARED();
  // ANYmal's published URDF (../shared) has Collada visuals; the project's repeats its primitives.
  const Traced t = traced("velocity");
  const std::string yaml = [] {
    std::ifstream in(std::string(GECCO_SOURCE_DIR) + "/robots/anymal_c/robot.yaml");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  const fs::path official = kOut / "robot_official.yaml";
  std::string text = yaml;
  const std::string from = "urdf: anymal_c.urdf";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(),
               "urdf: " + std::string(GECCO_SHARED_DIR) + "/robots/anymal_c_simple_description/urdf/anymal.urdf");
  std::ofstream(official) << text;
  const robot::Robot meshes = robot::loadRobot(official);
  int mesh_visuals = 0;
  for (const auto& b : meshes.model.bodies)
    for (const auto& v : b.visuals) mesh_visuals += !v.mesh_file.empty();
  ASSERT_GT(mesh_visuals, 10);

  render::RenderOptions o = small();
  o.overlay = false;
  auto orange = [&](const robot::Robot& r) {
    render::SceneRenderer sr(r, t.terrain, o);
    const terrain::RgbImage img = sr.renderFrame(t.trace, 0);
    cv::Mat rgb(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.pixels.data())), bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    return orangeBlob(bgr);
  };
  const Blob with_meshes = orange(meshes);
  const Blob primitives = orange(t.factory->policyRobot(t.spec.policy_index));
  EXPECT_GT(with_meshes.count, 60);
  EXPECT_NEAR(with_meshes.cx, primitives.cx, 192 * 0.05);  // the same pose: the same place
  // The same official robot without its visuals (what a renderer that ignored them draws: the collision
  // primitives): the meshes must change a good share of the base's outline, not a pixel or two.
  robot::Robot no_visuals = meshes;
  for (auto& b : no_visuals.model.bodies) b.visuals.clear();
  auto orangeMask = [&](const robot::Robot& r) {
    render::SceneRenderer sr(r, t.terrain, o);
    const terrain::RgbImage img = sr.renderFrame(t.trace, 0);
    cv::Mat rgb(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.pixels.data())), bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    cv::Mat mask(bgr.rows, bgr.cols, CV_8U);
    for (int y = 0; y < bgr.rows; ++y)
      for (int x = 0; x < bgr.cols; ++x) mask.at<std::uint8_t>(y, x) = robotOrange(bgr.at<cv::Vec3b>(y, x)) ? 255 : 0;
    return mask;
  };
  const cv::Mat drawn = orangeMask(meshes), fallback = orangeMask(no_visuals);
  cv::Mat changed, either;
  cv::bitwise_xor(drawn, fallback, changed);
  cv::bitwise_or(drawn, fallback, either);
  EXPECT_GT(cv::countNonZero(changed), 0.2 * cv::countNonZero(either))
      << cv::countNonZero(changed) << " of " << cv::countNonZero(either) << " orange pixels differ";
}

TEST(RenderTrace, TheRenderedTrialsRecordIsTheRunnersRecord) {
  const eval::Suite s = eval::loadSuite(suiteFile());
  eval::SuiteEnvironmentFactory f(s);
  const auto all = eval::enumerateTrials(s);
  eval::RunnerOptions ro;
  ro.threads = 1;
  ro.batch_size = 2;
  const auto results = eval::runTrials(all, f, ro);
  const eval::TrialSpec spec = eval::findTrial(s, "flat", "contact", 0, 1);
  std::string expected;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (all[i].policy_index == spec.policy_index && all[i].key.trial_index == 1) expected = eval::trialToJson(results[i]);
  ASSERT_FALSE(expected.empty());

  const fs::path mp4 = kOut / "cli.mp4";
  fs::remove(mp4);
  const CliRun r = cli("trace '" + suiteFile().string() + "' --terrain flat --policy contact --trial 1 --out '" +
                        (kOut / "cli.csv").string() + "' --video '" + mp4.string() + "' --frames '" +
                        (kOut / "cli_frames").string() + "' --size 160x90 --camera follow",
                    "cli");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(expected + "\n"), std::string::npos) << r.output << "\nexpected:\n" << expected;
  EXPECT_TRUE(fs::file_size(mp4) > 1000);
  // The last frame is held for a second (30 frames) after the trial's own frames.
  const auto record = nlohmann::json::parse(expected);
  int files = 0;
  for (const auto& e : fs::directory_iterator(kOut / "cli_frames")) files += e.path().extension() == ".png";
  EXPECT_EQ(files, static_cast<int>(std::floor(record["time"].get<double>() * 30 + 1e-6)) + 1 + 30);
}

TEST(RenderTrace, AnUnwritableVideoPathIsOneErrorNamingItAndTheCsvIsStillWritten) {
  const fs::path csv = kOut / "bad_video.csv";
  fs::remove(csv);
  const CliRun r = cli("trace '" + suiteFile().string() + "' --terrain flat --policy velocity --out '" + csv.string() +
                        "' --video /no/such/folder/trial.mp4",
                    "bad_video");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("error: cannot write '/no/such/folder/trial.mp4'"), std::string::npos) << r.output;
  std::ifstream in(csv);
  std::string header, row;
  ASSERT_TRUE(std::getline(in, header)) << csv;
  EXPECT_EQ(header.rfind("time,stage,", 0), 0u);
  int rows = 0;
  while (std::getline(in, row)) ++rows;
  EXPECT_EQ(rows, 101);  // 2 s of 0.02 s steps and the row after the reset
}

TEST(RenderTrace, AnUnknownCameraIsOneErrorNamingTheChoicesBeforeAnyTrialRuns) {
  const fs::path csv = kOut / "bad_camera.csv";
  fs::remove(csv);
  const CliRun r = cli("trace '" + suiteFile().string() + "' --terrain flat --policy velocity --out '" + csv.string() +
                        "' --video '" + (kOut / "x.mp4").string() + "' --camera sideways",
                    "bad_camera");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("error: unknown camera 'sideways' (choose side, follow or top)"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(csv));
}

TEST(RenderTrace, ATrialOutsideTheSuiteIsOneErrorNamingIt) {
  const CliRun r = cli("trace '" + suiteFile().string() + "' --terrain flat --policy velocity --trial 7 --video '" +
                        (kOut / "y.mp4").string() + "'",
                    "bad_trial");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("trial 7 is outside 0..1"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(kOut / "y.mp4"));
}
