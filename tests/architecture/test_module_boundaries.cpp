// The module order of ../shared/DESIGN.md, checked on the sources: a module includes only modules
// above it (core, robot, terrain, sim, plan, policy, eval, then render and report), policy never
// includes sim or eval, only policy includes the reference controllers (eval takes kinematics
// from robot), no file reaches into another module's private headers, Bullet and MuJoCo stay in
// sim's sources and OpenCV DNN in policy's. The checker reads files as text; it is run on the
// project and on a small tree with one violation of each kind (so it is known to fail).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

// DESIGN.md's order; a module may include those before it, less the pairs refused outright.
const std::vector<std::string> kOrder = {"core", "robot", "terrain", "sim", "plan", "policy", "eval", "render", "report"};
const std::set<std::pair<std::string, std::string>> kRefused = {{"policy", "sim"}, {"render", "report"}};

bool allowed(const std::string& from, const std::string& to) {
  if (from == to) return true;
  const auto a = std::find(kOrder.begin(), kOrder.end(), from), b = std::find(kOrder.begin(), kOrder.end(), to);
  if (a == kOrder.end() || b == kOrder.end()) return false;
  return b < a && !kRefused.count({from, to});
}

// Every violation under `root` (its src/ and include/gecco/), one line each: "file:line: what".
std::vector<std::string> violations(const fs::path& root) {
  std::vector<std::string> out;
  const std::regex include_re(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  for (const std::string& m : kOrder) {
    for (const fs::path& dir : {root / "src" / m, root / "include" / "gecco" / m}) {
      if (!fs::is_directory(dir)) continue;
      const bool is_src = dir.parent_path().filename() == "src";
      for (const auto& entry : fs::recursive_directory_iterator(dir)) {
        if (!entry.is_regular_file()) continue;
        const std::string ext = entry.path().extension().string();
        if (ext != ".cpp" && ext != ".hpp" && ext != ".h") continue;
        std::ifstream in(entry.path());
        std::string line;
        for (int n = 1; std::getline(in, line); ++n) {
          std::smatch mt;
          if (!std::regex_search(line, mt, include_re)) continue;
          const std::string path = mt[2], where = fs::relative(entry.path(), root).string() + ":" + std::to_string(n) + ": ";
          if (path.rfind("gecco/", 0) == 0) {
            const std::string to = path.substr(6, path.find('/', 6) - 6);
            if (!allowed(m, to)) out.push_back(where + m + " includes " + to + " (" + path + ")");
            // The reference controllers are policy's business: robot kinematics come from robot.
            else if (path.rfind("gecco/policy/reference/", 0) == 0 && m != "policy")
              out.push_back(where + m + " includes the reference controllers' internals (" + path + ")");
          } else if (mt[1] == "\"") {
            // A private header: it must sit in the including file's own module folder.
            const fs::path target = fs::weakly_canonical(entry.path().parent_path() / path);
            const fs::path own = fs::weakly_canonical(dir);
            const std::string rel = fs::relative(target, own).string();
            if (rel.empty() || rel.rfind("..", 0) == 0) out.push_back(where + "a header outside " + m + " (" + path + ")");
          }
          const bool bullet = path.rfind("bt", 0) == 0 || path.rfind("Bullet", 0) == 0 || path.rfind("LinearMath/", 0) == 0;
          if (bullet && !(m == "sim" && is_src)) out.push_back(where + "Bullet outside sim's sources (" + path + ")");
          if (path.rfind("mujoco/", 0) == 0 && !(m == "sim" && is_src))
            out.push_back(where + "MuJoCo outside sim's sources (" + path + ")");
          if (path.rfind("opencv2/dnn", 0) == 0 && !(m == "policy" && is_src))
            out.push_back(where + "OpenCV DNN outside policy's sources (" + path + ")");
        }
      }
    }
  }
  return out;
}

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

}  // namespace

TEST(ModuleBoundaries, NoModuleIncludesALaterOneAnotherModulesInternalsOrAnotherModulesLibrary) {
  const std::vector<std::string> v = violations(GECCO_SOURCE_DIR);
  std::string all;
  for (const auto& s : v) all += s + "\n";
  EXPECT_TRUE(v.empty()) << all;
}

TEST(ModuleBoundaries, TheCheckerFindsEachKindOfViolation) {
  const fs::path root = fs::path(GECCO_TEST_OUTPUT_DIR) / "module_boundaries";
  fs::remove_all(root);
  write(root / "src/policy/a.cpp", "#include \"gecco/policy/a.hpp\"\n#include \"gecco/robot/x.hpp\"\n"
                                   "#include \"gecco/sim/world.hpp\"\n#include \"gecco/eval/runner.hpp\"\n");
  write(root / "src/eval/b.cpp", "#include \"private.hpp\"\n#include \"../policy/reference/x.hpp\"\n"
                                 "#include \"gecco/policy/reference/leg_kinematics.hpp\"\n#include \"gecco/policy/policy.hpp\"\n");
  write(root / "src/eval/private.hpp", "\n");
  write(root / "include/gecco/robot/c.hpp", "#include <btBulletDynamicsCommon.h>\n#include <Eigen/Dense>\n");
  write(root / "src/sim/d.cpp", "#include <btBulletDynamicsCommon.h>\n#include <opencv2/dnn.hpp>\n");
  write(root / "src/eval/e.cpp", "#include <mujoco/mujoco.h>\n");
  const std::vector<std::string> v = violations(root);
  std::string all;
  for (const auto& s : v) all += s + "\n";
  ASSERT_EQ(v.size(), 7u) << all;
  EXPECT_NE(all.find("src/eval/b.cpp:3: eval includes the reference controllers' internals"), std::string::npos) << all;
  EXPECT_NE(all.find("src/policy/a.cpp:3: policy includes sim"), std::string::npos) << all;
  EXPECT_NE(all.find("src/policy/a.cpp:4: policy includes eval"), std::string::npos) << all;
  EXPECT_NE(all.find("src/eval/b.cpp:2: a header outside eval"), std::string::npos) << all;
  EXPECT_NE(all.find("include/gecco/robot/c.hpp:1: Bullet outside sim's sources"), std::string::npos) << all;
  EXPECT_NE(all.find("src/sim/d.cpp:2: OpenCV DNN outside policy's sources"), std::string::npos) << all;
  EXPECT_NE(all.find("src/eval/e.cpp:1: MuJoCo outside sim's sources"), std::string::npos) << all;
}
