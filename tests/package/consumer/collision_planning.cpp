// The FCL and OMPL adapters under their names (TaskMatrix::collision, TaskMatrix::planning): the
// humanoid standing straight is free of self-collision, and the planning skill agrees.
#include <taskmatrix/collision/collision_model.hpp>
#include <taskmatrix/collision/exclusions_file.hpp>
#include <taskmatrix/io/robot_loader.hpp>
#include <taskmatrix/planning/planning_skill.hpp>

#include <humanoid26/humanoid26.hpp>

#include <cstdio>
#include <string>

int main() {
  using taskmatrix::robots::Humanoid26;
  const auto model = taskmatrix::io::load_robot_model<Humanoid26>();
  const auto allowed = taskmatrix::collision::read_collision_exclusions(model, taskmatrix::installed_robot(model.name));
  taskmatrix::collision::CollisionModel<Humanoid26> collision(model, allowed);
  const auto q = model.constant(0).cwiseMax(model.lower).cwiseMin(model.upper);
  collision.update(q, {});
  const bool self = collision.self_collision();
  taskmatrix::planning::PlanningSkill<Humanoid26> planner(model, allowed);
  std::string why;
  const bool valid = planner.valid(q, {}, taskmatrix::WorldState{}, &why);
  std::printf("collision_planning: standing straight, self-collision %s, planner says %s%s\n", self ? "yes" : "no",
              valid ? "valid" : "invalid: ", why.c_str());
  return !self && valid ? 0 : 1;
}
