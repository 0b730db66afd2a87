// Placeholder until the MuJoCo backend lands (branch mujoco); never merged to main.
#include "backend.hpp"
#include "gecco/core/error.hpp"
namespace gecco::sim::detail {
std::string mujocoDescribe(const WorldOptions&) { return "mujoco (not built)"; }
std::string mujocoVersion() { return "mujoco (not built)"; }
std::unique_ptr<Backend> makeMujocoBackend(const robot::Robot&, const WorldOptions&, const std::vector<FootSpec>&) {
  throw Error("the MuJoCo backend is not built");
}
}  // namespace gecco::sim::detail
