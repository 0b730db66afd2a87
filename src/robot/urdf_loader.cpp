// URDF -> RobotModel: urdfdom parses, this file walks the tree, merges fixed joints into their
// moving parents and loads meshes with assimp.
#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <unordered_map>

#include "gecco/core/error.hpp"
#include "gecco/core/fs_query.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/robot/model.hpp"

#include "convex_hull.hpp"

namespace fs = std::filesystem;

namespace gecco::robot {
namespace {

/// Sizes a robot description may have: beyond them a file is refused before it is read, naming the
/// limit, instead of an out-of-memory kill while parsing.
/// - URDF: urdfdom's tinyxml tree and the merged model cost about 20 bytes of memory per byte of
///   text (measured: a 16 MB URDF of 40,000 links peaks at 420 MB RSS in `robot info`, 3.6 s), so
///   16 MiB is ~0.35 GB; ANYmal C's URDFs are 24 kB and 64 kB.
/// - a mesh file: ANYmal C's 36 Collada meshes (8.3 MB) add 10 MB to `robot info`; 64 MiB per file
///   bounds one assimp import well under a gigabyte (the largest of them is 1.5 MB).
constexpr std::uintmax_t kMaxUrdfBytes = 16u << 20;
constexpr std::uintmax_t kMaxMeshBytes = 64u << 20;

// urdfdom reports parse problems through console_bridge only (parseURDF just returns null), so the
// messages are captured to put them into the one error the user sees.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

std::mutex& consoleMutex() {
  static std::mutex m;
  return m;
}

Iso3 toIso(const urdf::Pose& p) {
  Iso3 T = Iso3::Identity();
  double w = p.rotation.w, x = p.rotation.x, y = p.rotation.y, z = p.rotation.z;
  T.linear() = Quat(w, x, y, z).normalized().toRotationMatrix();
  T.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  return T;
}

Vec3 toVec(const urdf::Vector3& v) { return Vec3(v.x, v.y, v.z); }

/// Inertia of a point-mass distribution about `c` (for the parallel-axis theorem): m (|d|^2 1 - d d^T).
Mat3 steiner(double m, const Vec3& d) { return m * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()); }

struct Loader {
  fs::path urdf_path;
  UrdfOptions options;
  RobotModel model;
  std::unordered_map<std::string, std::size_t> joint_file_order;
  // The inertials of the links merged into each body, in body coordinates.
  struct Part {
    double m;
    Vec3 c;   // COM in body frame
    Mat3 I;   // about its own COM, body axes
  };
  std::vector<std::vector<Part>> parts;

  [[noreturn]] void fail(const std::string& problem) const {
    throw Error(urdf_path.string() + ": " + problem);
  }
  void warn(const std::string& w) { model.warnings.push_back(w); }

  std::vector<fs::path> packageRoots() const {
    std::vector<fs::path> roots = options.package_paths;
    // A URDF inside its own package (pkg/urdf/robot.urdf) finds pkg without any search path.
    fs::path dir = fs::absolute(urdf_path).parent_path();
    for (int i = 0; i < 3 && !dir.empty(); ++i) {
      roots.push_back(dir);
      if (dir == dir.parent_path()) break;
      dir = dir.parent_path();
    }
    return roots;
  }

  /// Resolves package://, file:// and relative mesh URIs; empty path if nothing exists.
  fs::path resolveUri(const std::string& uri, std::vector<std::string>& tried) const {
    const std::string pkg_prefix = "package://";
    const std::string file_prefix = "file://";
    if (uri.rfind(pkg_prefix, 0) == 0) {
      const std::string rest = uri.substr(pkg_prefix.size());
      const auto slash = rest.find('/');
      const std::string pkg = rest.substr(0, slash);
      const std::string inner = slash == std::string::npos ? "" : rest.substr(slash + 1);
      for (const fs::path& root : packageRoots()) {
        for (const fs::path& cand : {root / pkg / inner, root.filename() == pkg ? root / inner : fs::path()}) {
          if (cand.empty()) continue;
          tried.push_back(cand.string());
          if (isRegularFile(cand)) return cand;
        }
      }
      return {};
    }
    fs::path p = uri.rfind(file_prefix, 0) == 0 ? fs::path(uri.substr(file_prefix.size())) : fs::path(uri);
    if (p.is_absolute()) {
      tried.push_back(p.string());
      return isRegularFile(p) ? p : fs::path();
    }
    const fs::path local = fs::absolute(urdf_path).parent_path() / p;
    tried.push_back(local.string());
    if (isRegularFile(local)) return local;
    for (const fs::path& root : options.package_paths) {
      tried.push_back((root / p).string());
      if (isRegularFile(root / p)) return root / p;
    }
    return {};
  }

  /// All vertices of a mesh file in its own frame (node transforms applied, URDF scale applied),
  /// duplicates removed.
  std::vector<Vec3> loadMeshPoints(const fs::path& file, const Vec3& scale, const std::string& what) {
    if (const std::uintmax_t bytes = fileSize(file); bytes > kMaxMeshBytes)
      fail(what + ": mesh '" + file.string() + "' is " + std::to_string(bytes) + " bytes, more than the " +
           std::to_string(kMaxMeshBytes >> 20) + " MiB a mesh file may have (kMaxMeshBytes)");
    Assimp::Importer importer;
    // URDF meshes are expressed in the link frame as written. The Collada importer would otherwise
    // rotate Z_UP files (all of ANYmal's) into Y-up.
    importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
    const aiScene* scene = importer.ReadFile(
        file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices);
    if (scene == nullptr || scene->mNumMeshes == 0)
      fail(what + ": cannot read mesh '" + file.string() + "': " +
           (scene == nullptr ? importer.GetErrorString() : "no meshes in file"));
    std::vector<Vec3> pts;
    std::set<std::tuple<long long, long long, long long>> seen;
    for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
      const aiMesh* mesh = scene->mMeshes[mi];
      for (unsigned vi = 0; vi < mesh->mNumVertices; ++vi) {
        const aiVector3D& v = mesh->mVertices[vi];
        const Vec3 p(v.x * scale.x(), v.y * scale.y(), v.z * scale.z());
        // Deduplicate at 1e-9 m: meshes split per material repeat their seam vertices.
        const auto key = std::make_tuple(std::llround(p.x() * 1e9), std::llround(p.y() * 1e9), std::llround(p.z() * 1e9));
        if (seen.insert(key).second) pts.push_back(p);
      }
    }
    return pts;
  }

  /// Converts one URDF geometry into a Shape at pose T_BS; false if it was skipped.
  bool makeShape(const urdf::GeometrySharedPtr& g, const Iso3& T_BS, const std::string& link,
                 bool collision, Shape& out) {
    const std::string what = "link '" + link + "' " + (collision ? "collision" : "visual");
    out = Shape{};
    out.T_BS = T_BS;
    out.source_link = link;
    if (!g) {
      warn(what + " without geometry ignored");
      return false;
    }
    switch (g->type) {
      case urdf::Geometry::BOX: {
        auto b = std::dynamic_pointer_cast<urdf::Box>(g);
        out.type = ShapeType::Box;
        out.size = toVec(b->dim);
        if ((out.size.array() <= 0.0).any()) fail(what + ": box with a non-positive size");
        return true;
      }
      case urdf::Geometry::CYLINDER: {
        auto c = std::dynamic_pointer_cast<urdf::Cylinder>(g);
        out.type = ShapeType::Cylinder;
        out.size = Vec3(c->radius, c->length, 0.0);
        if (c->radius <= 0.0 || c->length <= 0.0) fail(what + ": cylinder with a non-positive size");
        return true;
      }
      case urdf::Geometry::SPHERE: {
        auto s = std::dynamic_pointer_cast<urdf::Sphere>(g);
        out.type = ShapeType::Sphere;
        out.size = Vec3(s->radius, 0.0, 0.0);
        if (s->radius <= 0.0) fail(what + ": sphere with a non-positive radius");
        return true;
      }
      case urdf::Geometry::MESH: {
        auto m = std::dynamic_pointer_cast<urdf::Mesh>(g);
        if (!options.load_meshes) {
          warn(what + " mesh '" + m->filename + "' not loaded (meshes disabled)");
          return false;
        }
        std::vector<std::string> tried;
        const fs::path file = resolveUri(m->filename, tried);
        if (file.empty()) {
          std::string searched;
          for (const auto& t : tried) searched += (searched.empty() ? "" : ", ") + t;
          fail(what + ": mesh '" + m->filename + "' not found (searched: " + searched + ")");
        }
        out.type = ShapeType::ConvexHull;
        out.mesh_file = file;
        out.mesh_scale = toVec(m->scale);
        out.points = loadMeshPoints(file, toVec(m->scale), what);
        if (out.points.size() < 4) fail(what + ": mesh '" + m->filename + "' has fewer than 4 distinct vertices");
        if (collision) {
          const std::size_t all = out.points.size();
          out.points = detail::convexHullVertices(out.points);
          if (all > 4 && out.points.size() == all && all > 1000)
            warn(what + ": mesh '" + m->filename + "' is flat or its hull keeps all " + std::to_string(all) + " vertices");
        }
        return true;
      }
    }
    warn(what + " of unknown geometry type ignored");
    return false;
  }

  /// Adds link `link` (with frame T_BL in body `b`) and everything fixed below it; starts new bodies
  /// at moving joints.
  void addLink(const urdf::LinkConstSharedPtr& link, int b, const Iso3& T_BL) {
    model.frames[link->name] = Frame{b, T_BL};
    Body& body = model.bodies[b];
    if (link->name != body.name) body.merged_links.push_back(link->name);

    if (link->inertial) {
      const auto& in = *link->inertial;
      if (in.mass < 0.0) fail("link '" + link->name + "': negative mass");
      const Iso3 T_BI = T_BL * toIso(in.origin);
      Mat3 I_I;
      I_I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      const Mat3 R = T_BI.linear();
      parts[b].push_back(Part{in.mass, T_BI.translation(), R * I_I * R.transpose()});
      if (in.mass == 0.0) warn("link '" + link->name + "' has an inertial of zero mass");
    }
    for (const auto& c : link->collision_array) {
      Shape s;
      if (c && makeShape(c->geometry, T_BL * toIso(c->origin), link->name, true, s))
        model.bodies[b].collisions.push_back(std::move(s));
    }
    for (const auto& v : link->visual_array) {
      Shape s;
      if (v && makeShape(v->geometry, T_BL * toIso(v->origin), link->name, false, s))
        model.bodies[b].visuals.push_back(std::move(s));
    }

    // Children in file order (urdfdom keeps them in joint-name order), so bodies read like the URDF.
    std::vector<urdf::JointSharedPtr> joints = link->child_joints;
    std::stable_sort(joints.begin(), joints.end(), [&](const auto& a, const auto& c) {
      return fileOrder(a->name) < fileOrder(c->name);
    });
    for (const auto& j : joints) {
      urdf::LinkConstSharedPtr child;
      for (const auto& cl : link->child_links)
        if (cl->name == j->child_link_name) child = cl;
      if (!child) fail("joint '" + j->name + "': child link '" + j->child_link_name + "' missing");
      const Iso3 T_BJ = T_BL * toIso(j->parent_to_joint_origin_transform);
      if (j->mimic) warn("joint '" + j->name + "': <mimic> ignored (the joint moves independently)");
      if (j->dynamics && (j->dynamics->damping != 0.0 || j->dynamics->friction != 0.0))
        warn("joint '" + j->name + "': <dynamics> damping/friction ignored");
      if (j->type == urdf::Joint::FIXED) {
        addLink(child, b, T_BJ);
        continue;
      }
      Body nb;
      nb.name = child->name;
      nb.parent = b;
      nb.joint_name = j->name;
      nb.T_PJ = T_BJ;
      switch (j->type) {
        case urdf::Joint::REVOLUTE: nb.joint_type = JointType::Revolute; break;
        case urdf::Joint::CONTINUOUS: nb.joint_type = JointType::Continuous; break;
        case urdf::Joint::PRISMATIC: nb.joint_type = JointType::Prismatic; break;
        case urdf::Joint::FLOATING: fail("joint '" + j->name + "': floating joints are only supported at the root");
        case urdf::Joint::PLANAR: fail("joint '" + j->name + "': planar joints are not supported");
        default: fail("joint '" + j->name + "': unknown joint type");
      }
      const Vec3 axis = toVec(j->axis);
      if (axis.norm() < 1e-9) fail("joint '" + j->name + "': zero axis");
      nb.axis_J = axis.normalized();
      if (j->limits) {
        nb.effort_limit = j->limits->effort;
        nb.velocity_limit = j->limits->velocity;
        nb.lower = j->limits->lower;
        nb.upper = j->limits->upper;
      }
      if (nb.joint_type == JointType::Continuous) {
        nb.lower = -std::numeric_limits<double>::infinity();
        nb.upper = std::numeric_limits<double>::infinity();
      } else if (nb.lower > nb.upper) {
        fail("joint '" + j->name + "': lower limit above upper limit");
      }
      if (nb.effort_limit <= 0.0) warn("joint '" + j->name + "': no effort limit");
      if (nb.velocity_limit <= 0.0) warn("joint '" + j->name + "': no velocity limit");
      model.bodies.push_back(std::move(nb));
      parts.emplace_back();
      addLink(child, static_cast<int>(model.bodies.size()) - 1, Iso3::Identity());
    }
  }

  /// urdfdom skips elements it does not know without a word; say which ones were skipped.
  void warnIgnoredElements(std::string text) {
    static const std::regex comment(R"(<!--[\s\S]*?-->)");
    text = std::regex_replace(text, comment, "");
    for (const char* block : {"gazebo", "transmission"}) {
      const std::regex re(std::string("<") + block + R"((\s[^>]*)?>[\s\S]*?</)" + block + R"(\s*>)");
      const auto n = std::distance(std::sregex_iterator(text.begin(), text.end(), re), std::sregex_iterator());
      if (n > 0) warn("<" + std::string(block) + "> elements ignored (" + std::to_string(n) + ")");
      text = std::regex_replace(text, re, "");
    }
    static const std::set<std::string> known = {
        "robot", "link", "joint", "inertial", "origin", "mass", "inertia", "visual", "collision",
        "geometry", "box", "cylinder", "sphere", "mesh", "material", "color", "texture", "parent",
        "child", "axis", "calibration", "dynamics", "limit", "safety_controller", "mimic"};
    static const std::regex tag(R"(<([A-Za-z_][\w:.\-]*))");
    std::map<std::string, int> unknown;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), tag); it != std::sregex_iterator(); ++it)
      if (!known.count((*it)[1].str())) ++unknown[(*it)[1].str()];
    for (const auto& [name, count] : unknown)
      warn("<" + name + "> elements ignored (" + std::to_string(count) + ")");
  }

  std::size_t fileOrder(const std::string& joint) const {
    const auto it = joint_file_order.find(joint);
    return it == joint_file_order.end() ? std::numeric_limits<std::size_t>::max() : it->second;
  }

  void mergeInertials() {
    for (std::size_t b = 0; b < model.bodies.size(); ++b) {
      Inertial& out = model.bodies[b].inertial;
      out = Inertial{};
      for (const Part& p : parts[b]) out.mass += p.m;
      if (out.mass <= 0.0) {
        warn("body '" + model.bodies[b].name + "' has no mass");
        continue;
      }
      Vec3 c = Vec3::Zero();
      for (const Part& p : parts[b]) c += p.m * p.c;
      c /= out.mass;
      Mat3 I = Mat3::Zero();
      for (const Part& p : parts[b]) I += p.I + steiner(p.m, p.c - c);
      out.p_BCom = c;
      out.I_Com_B = 0.5 * (I + I.transpose());
    }
  }

  void run() {
    std::string text;
    if (const std::uintmax_t bytes = fileSize(urdf_path); bytes > kMaxUrdfBytes)
      throw Error(urdf_path.string() + ": the URDF is " + std::to_string(bytes) + " bytes, more than the " +
                  std::to_string(kMaxUrdfBytes >> 20) + " MiB a robot description may have (kMaxUrdfBytes)");
    try {
      text = readTextFile(urdf_path);
    } catch (const Error&) {
      throw Error(urdf_path.string() + ": URDF file not found or not readable");
    }
    // File order of joints (urdfdom does not keep it).
    static const std::regex joint_re(R"(<joint\s[^>]*name\s*=\s*["']([^"']+)["'])");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), joint_re); it != std::sregex_iterator(); ++it)
      joint_file_order.emplace((*it)[1].str(), joint_file_order.size());

    urdf::ModelInterfaceSharedPtr urdf;
    std::vector<std::string> messages;
    {
      std::lock_guard<std::mutex> lock(consoleMutex());
      CaptureHandler handler;
      console_bridge::useOutputHandler(&handler);
      try {
        urdf = urdf::parseURDF(text);
      } catch (const std::exception& e) {
        handler.messages.push_back(e.what());
      }
      console_bridge::restorePreviousOutputHandler();
      messages = handler.messages;
    }
    if (!urdf) {
      std::string why;
      for (const auto& m : messages) why += (why.empty() ? "" : "; ") + m;
      fail("URDF does not parse" + (why.empty() ? std::string() : ": " + why));
    }
    warnIgnoredElements(text);

    model.name = urdf->getName();
    model.source = urdf_path;
    urdf::LinkConstSharedPtr root = urdf->getRoot();
    if (!root) fail("no root link");
    // A massless "world" root attached by a single joint is a placeholder: the robot has a floating
    // base here whatever that joint says.
    if (!root->inertial && root->collision_array.empty() && root->child_joints.size() == 1 &&
        (root->child_joints[0]->type == urdf::Joint::FIXED || root->child_joints[0]->type == urdf::Joint::FLOATING)) {
      warn("root link '" + root->name + "' (massless, joint '" + root->child_joints[0]->name +
           "') dropped: the base '" + root->child_links[0]->name + "' floats");
      root = root->child_links[0];
    }
    Body base;
    base.name = root->name;
    base.joint_type = JointType::Floating;
    model.bodies.push_back(base);
    parts.emplace_back();
    addLink(root, 0, Iso3::Identity());
    mergeInertials();
  }
};

}  // namespace

RobotModel loadUrdf(const fs::path& urdf, const UrdfOptions& options) {
  Loader l;
  l.urdf_path = urdf;
  l.options = options;
  l.run();
  return std::move(l.model);
}

}  // namespace gecco::robot
