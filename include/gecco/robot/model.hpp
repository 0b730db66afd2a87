#pragma once
// RobotModel: the static description of a robot as the simulator needs it, built once from a URDF
// with fixed joints merged into their parents (MuJoCo's model/data split: this never changes during a
// trial; RobotState does).
//
// Bodies are the moving links after merging, in topological order with the floating base first
// (index 0). A body's frame is the URDF frame of the link that heads it (not its inertial frame:
// Bullet's base frame is the inertial principal-axes frame, and sim::World converts).
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "gecco/core/types.hpp"

namespace gecco::robot {

enum class JointType { Floating, Revolute, Continuous, Prismatic };

enum class ShapeType { Box, Cylinder, Sphere, ConvexHull };

struct Shape {
  ShapeType type = ShapeType::Box;
  Iso3 T_BS = Iso3::Identity();  ///< pose of the shape in its body frame (cylinders along local z)
  Vec3 size = Vec3::Zero();      ///< Box: full extents; Cylinder: (radius, length, -); Sphere: (radius, -, -)
  std::vector<Vec3> points;      ///< ConvexHull: vertices in the shape frame (scale applied, duplicates removed)
  std::string source_link;       ///< URDF link the shape came from (before merging)
  std::filesystem::path mesh_file;  ///< ConvexHull: the resolved mesh file it was read from
  Vec3 mesh_scale = Vec3::Ones();   ///< ConvexHull: the URDF scale applied to the mesh file's vertices
};

struct Inertial {
  double mass = 0.0;                ///< kg
  Vec3 p_BCom = Vec3::Zero();       ///< centre of mass in the body frame
  Mat3 I_Com_B = Mat3::Zero();      ///< inertia about the COM, axes of the body frame, kg m^2
};

struct Body {
  std::string name;              ///< name of the URDF link heading the body
  int parent = -1;               ///< parent body index (-1 for the base)
  std::string joint_name;        ///< joint connecting it to the parent ("" for the base)
  JointType joint_type = JointType::Floating;
  Iso3 T_PJ = Iso3::Identity();  ///< joint frame (= this body's frame at q = 0) in the parent body frame
  Vec3 axis_J = Vec3::UnitX();   ///< joint axis in the joint frame (unit)
  double lower = 0.0, upper = 0.0;   ///< position limits (rad or m); Continuous: +-inf
  double effort_limit = 0.0;         ///< N m (or N), from the URDF
  double velocity_limit = 0.0;       ///< rad/s (or m/s), from the URDF
  Inertial inertial;
  std::vector<Shape> collisions;
  std::vector<Shape> visuals;
  std::vector<std::string> merged_links;  ///< URDF links merged into this body (fixed joints)
};

/// A URDF link frame after merging: which body it lives in, and where.
struct Frame {
  int body = -1;
  Iso3 T_BF = Iso3::Identity();
};

class RobotModel {
 public:
  std::string name;
  std::filesystem::path source;   ///< the URDF it came from
  std::vector<Body> bodies;       ///< base first, topological order
  std::map<std::string, Frame> frames;  ///< every URDF link, including merged ones
  std::vector<std::string> warnings;    ///< things ignored or approximated during loading

  /// Index of the body whose joint is `joint_name`, or -1.
  int bodyOfJoint(const std::string& joint_name) const;
  /// Index of the body named `name` (its heading link), or -1.
  int bodyIndex(const std::string& name) const;
  /// Moving joints in body order (URDF-derived order, NOT the policy order).
  std::vector<std::string> jointNames() const;
  double totalMass() const;
  const Frame& frame(const std::string& link) const;  ///< throws gecco::Error if unknown
};

struct UrdfOptions {
  /// Where `package://name/...` URIs are looked up: each entry is a directory that contains the
  /// package folder `name`, or the package folder itself.
  std::vector<std::filesystem::path> package_paths;
  bool load_meshes = true;  ///< mesh collision geometry becomes convex hulls; visual meshes are kept
};

/// Loads and merges a URDF. Throws gecco::Error naming the file and problem (parse failure,
/// missing mesh, no root link, ...).
RobotModel loadUrdf(const std::filesystem::path& urdf, const UrdfOptions& options = {});

/// Pose of every body frame in the base frame for joint positions `q_body` indexed by BODY
/// (q_body[b] is body b's joint; entry 0, the base, is ignored). Size must be bodies.size().
std::vector<Iso3> bodyPosesInBase(const RobotModel& model, const VecX& q_body);

/// The model as a compact URDF: one link per body with its merged inertial (at the COM, body axes)
/// and its collision shapes (repeated as primitive visuals); each link in `keep_frames` stays as a
/// massless link on a fixed joint carrying the shapes that came from it. Loading the result gives
/// the same bodies, inertials, joints and shapes.
std::string toUrdf(const RobotModel& model, const std::vector<std::string>& keep_frames = {});

}  // namespace gecco::robot
