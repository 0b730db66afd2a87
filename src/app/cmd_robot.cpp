// gecco-bench robot info <robot.yaml|robot.urdf>: what the harness makes of a robot description.
#include <cmath>
#include <cstdio>
#include <string>

#include "command.hpp"
#include "gecco/core/error.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/robot/model.hpp"

namespace gecco::app {
namespace {

const char* jointTypeName(robot::JointType t) {
  switch (t) {
    case robot::JointType::Floating: return "floating";
    case robot::JointType::Revolute: return "revolute";
    case robot::JointType::Continuous: return "continuous";
    case robot::JointType::Prismatic: return "prismatic";
  }
  return "?";
}

void printJoint(const robot::Body& b, const char* default_pos) {
  // %g-style limits: the URDF's figures as written (-0.83776, 45.43), not rounded to a fixed width.
  std::printf("  %-14s %-10s axis (%+.3f %+.3f %+.3f)  limits [%+.5g, %+.5g]  effort %.4g  velocity %.4g%s\n",
              b.joint_name.c_str(), jointTypeName(b.joint_type), b.axis_J.x(), b.axis_J.y(), b.axis_J.z(),
              b.lower, b.upper, b.effort_limit, b.velocity_limit, default_pos);
}

void printModel(const robot::RobotModel& m) {
  std::printf("robot %s (%s)\n", m.name.c_str(), m.source.string().c_str());
  std::printf("total mass %.4f kg, %zu bodies, %zu moving joints\n", m.totalMass(), m.bodies.size(),
              m.bodies.size() - 1);
  std::printf("bodies (model order; mass, centre of mass in the body frame, collision shapes):\n");
  for (const auto& b : m.bodies) {
    const auto& in = b.inertial;
    std::printf("  %-12s %8.4f kg  com (%+.5f %+.5f %+.5f)  %zu collision, %zu visual",
                b.name.c_str(), in.mass, in.p_BCom.x(), in.p_BCom.y(), in.p_BCom.z(), b.collisions.size(),
                b.visuals.size());
    if (b.parent >= 0) std::printf("  <- %s", m.bodies[b.parent].name.c_str());
    std::printf("\n");
    if (!b.merged_links.empty()) {
      std::printf("    merged:");
      for (const auto& l : b.merged_links) std::printf(" %s", l.c_str());
      std::printf("\n");
    }
  }
}

void printWarnings(const robot::RobotModel& m) {
  std::printf("warnings (%zu):\n", m.warnings.size());
  for (const auto& w : m.warnings) std::printf("  %s\n", w.c_str());
}

void info(const std::string& file, const std::vector<std::string>& package_paths) {
  const std::filesystem::path p(file);
  const std::string ext = p.extension().string();
  if (ext == ".urdf" || ext == ".xml") {
    robot::UrdfOptions opt;
    for (const auto& pp : package_paths) opt.package_paths.push_back(pp);
    const robot::RobotModel m = robot::loadUrdf(p, opt);
    printModel(m);
    std::printf("joints (URDF order):\n");
    for (std::size_t i = 1; i < m.bodies.size(); ++i) printJoint(m.bodies[i], "");
    printWarnings(m);
    return;
  }
  const robot::Robot r = robot::loadRobot(p);
  const auto& c = r.config;
  std::printf("config %s: %s\n", c.file.string().c_str(), c.name.c_str());
  printModel(r.model);
  std::printf("joints (policy order; default position):\n");
  for (std::size_t i = 0; i < c.joint_order.size(); ++i) {
    char def[64];
    std::snprintf(def, sizeof def, "  default %+.4f", c.default_joint_pos[static_cast<Eigen::Index>(i)]);
    std::printf("  [%2zu]", i);
    printJoint(r.model.bodies[r.policy_to_body[i]], def);
  }
  std::printf("feet:\n");
  for (const auto& f : c.feet) {
    const auto& fr = r.model.frame(f.frame);
    const Vec3 p_B = fr.T_BF * f.offset_F;
    std::printf("  %-8s frame %-8s offset (%+.4f %+.4f %+.4f) r %.4f  on body %s at (%+.5f %+.5f %+.5f)\n",
                f.name.c_str(), f.frame.c_str(), f.offset_F.x(), f.offset_F.y(), f.offset_F.z(), f.radius,
                r.model.bodies[fr.body].name.c_str(), p_B.x(), p_B.y(), p_B.z());
  }
  std::printf("termination bodies:");
  for (const auto& t : c.termination_bodies) std::printf(" %s", t.c_str());
  std::printf("\nspawn height %.3f m, nominal base height %.3f m, foot contact threshold %.2f N (%s)\n",
              c.spawn_height, c.nominal_base_height, c.foot_contact_threshold,
              c.foot_contact == robot::FootContact::Link ? "every shape of the foot's link" : "within the sphere");
  const auto& a = c.actuator;
  std::printf("actuator %s: kp %.2f kd %.2f effort %.1f saturation %.1f velocity %.2f%s%s\n", a.type.c_str(), a.kp,
              a.kd, a.effort_limit, a.saturation_effort, a.velocity_limit, a.network.empty() ? "" : " network ",
              a.network.string().c_str());
  if (a.effort_limits.size() > 0)
    std::printf("  effort limit per joint (N m): %s\n", a.describeEffort(c.joint_order).c_str());
  printWarnings(r.model);
}

RegisterCommand reg(20, [](CLI::App& root) {
  auto* robot = root.add_subcommand("robot", "Inspect robot descriptions");
  robot->require_subcommand(1);
  auto* cmd = robot->add_subcommand("info", "Mass, bodies, joints (policy order), feet, merged links, warnings");
  auto file = std::make_shared<std::string>();
  auto pkgs = std::make_shared<std::vector<std::string>>();
  cmd->add_option("file", *file, "robot.yaml, or a URDF")->required();
  cmd->add_option("--package-path", *pkgs, "Directory searched for package:// URIs (URDF only)");
  cmd->callback([file, pkgs] { info(*file, *pkgs); });

  auto* merge = robot->add_subcommand(
      "merge", "Write a URDF with fixed joints merged (one link per moving body, primitive shapes)");
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto keep = std::make_shared<std::vector<std::string>>();
  merge->add_option("urdf", *in, "Input URDF")->required();
  merge->add_option("-o,--output", *out, "Output URDF (default: stdout)");
  merge->add_option("--keep-frame", *keep, "Link kept as a massless fixed frame (e.g. a foot)");
  merge->add_option("--package-path", *pkgs, "Directory searched for package:// URIs");
  merge->callback([in, out, keep, pkgs] {
    robot::UrdfOptions opt;
    for (const auto& pp : *pkgs) opt.package_paths.push_back(pp);
    const std::string text = robot::toUrdf(robot::loadUrdf(*in, opt), *keep);
    if (out->empty()) {
      std::fputs(text.c_str(), stdout);
      return;
    }
    std::FILE* f = std::fopen(out->c_str(), "w");
    if (f == nullptr) throw Error(*out + ": cannot open for writing");
    const bool ok = std::fputs(text.c_str(), f) >= 0;
    if (std::fclose(f) != 0 || !ok) throw Error(*out + ": write failed");
  });
});

}  // namespace
}  // namespace gecco::app
