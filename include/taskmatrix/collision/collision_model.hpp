#pragma once
/// \file collision_model.hpp
/// CollisionModel<R>: the robot's collision primitives as FCL objects, placed from forward
/// kinematics, checked against themselves (minus an allowed-collision set) and against the world.
/// Links described by meshes get their convex hulls or their triangles (mesh.hpp).
/// compute_allowed_pairs() builds that set by random sampling, as MoveIt's setup assistant does.
/// Objects a hand holds are carried with it (placed from its palm at every update()) and checked
/// against the other world objects and the rest of the robot, never against the hand itself.
///
/// This folder is the only place that includes FCL.

#include <taskmatrix/collision/allowed_collisions.hpp>
#include <taskmatrix/collision/fwd.hpp>
#include <taskmatrix/collision/mesh.hpp>
#include <taskmatrix/collision/policy.hpp>
#include <taskmatrix/core/error.hpp>
#include <taskmatrix/core/robot_model.hpp>
#include <taskmatrix/core/state.hpp>
#include <taskmatrix/skill/kinematics.hpp>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace taskmatrix::collision {

namespace detail {

/// Half extents of primitive `shape` along its own axes (its local bounding box, centred); zero
/// for a mesh (whose box is off its origin: make_geometry() gives it).
inline Eigen::Vector3d half_extents(const Shape& shape) {
  switch (shape.kind) {
    case Shape::Kind::box:
      return shape.size / 2;
    case Shape::Kind::sphere:
      return Eigen::Vector3d::Constant(shape.radius);
    case Shape::Kind::cylinder:
      return {shape.radius, shape.radius, shape.length / 2};
    case Shape::Kind::mesh:
      break;
  }
  return Eigen::Vector3d::Zero();
}

/// FCL geometry for a shape with its local bounding box (centre and half extents, own frame).
struct Geometry {
  std::shared_ptr<fcl::CollisionGeometryd> fcl;      ///< what FCL checks
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< bounding box centre
  Eigen::Vector3d half = Eigen::Vector3d::Zero();    ///< bounding box half extents
  std::shared_ptr<const MeshGeometry> mesh;          ///< a mesh's shared geometry (keeps it alive)
};

/// An FCL geometry for `shape`: a primitive, or a mesh (mesh_geometry(), as `meshes` says).
/// Throws ModelError naming `owner` for a degenerate primitive or a mesh that cannot be used.
inline Geometry make_geometry(const Shape& shape, const std::string& owner, MeshCollision meshes) {
  Geometry out;
  switch (shape.kind) {
    case Shape::Kind::box:
      if (!(shape.size.minCoeff() > 0)) throw ModelError(owner + ": a box needs three positive extents");
      out.fcl = std::make_shared<fcl::Boxd>(shape.size.x(), shape.size.y(), shape.size.z());
      out.half = half_extents(shape);
      return out;
    case Shape::Kind::sphere:
      if (!(shape.radius > 0)) throw ModelError(owner + ": a sphere needs a positive radius");
      out.fcl = std::make_shared<fcl::Sphered>(shape.radius);
      out.half = half_extents(shape);
      return out;
    case Shape::Kind::cylinder:
      if (!(shape.radius > 0) || !(shape.length > 0))
        throw ModelError(owner + ": a cylinder needs a positive radius and length");
      out.fcl = std::make_shared<fcl::Cylinderd>(shape.radius, shape.length);
      out.half = half_extents(shape);
      return out;
    case Shape::Kind::mesh:
      break;
  }
  out.mesh = mesh_geometry(shape, meshes, owner);
  out.fcl = out.mesh->geometry;
  out.center = out.mesh->center;
  out.half = out.mesh->half;
  return out;
}

/// Whether two oriented boxes (centre, axes as columns, half extents) are disjoint: the separating
/// axis test over their 15 axes (Ericson, Real-Time Collision Detection, 4.4.1). The narrow phase's
/// cheap first cut: two links whose boxes do not meet cannot touch.
inline bool boxes_disjoint(const Eigen::Vector3d& ca, const Eigen::Matrix3d& ra, const Eigen::Vector3d& ha,
                           const Eigen::Vector3d& cb, const Eigen::Matrix3d& rb, const Eigen::Vector3d& hb) {
  const Eigen::Matrix3d r = ra.transpose() * rb;
  const Eigen::Vector3d t = ra.transpose() * (cb - ca);
  const Eigen::Matrix3d a = r.cwiseAbs().array() + 1e-9;  // parallel edges: no false separation
  for (int i = 0; i < 3; ++i)
    if (std::abs(t(i)) > ha(i) + hb.dot(a.row(i))) return true;
  for (int j = 0; j < 3; ++j)
    if (std::abs(t.dot(r.col(j))) > ha.dot(a.col(j)) + hb(j)) return true;
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double extent = ha(i1) * a(i2, j) + ha(i2) * a(i1, j) + hb(j1) * a(i, j2) + hb(j2) * a(i, j1);
      if (std::abs(t(i2) * r(i1, j) - t(i1) * r(i2, j)) > extent) return true;
    }
  }
  return false;
}

/// A uniform double in [0, 1) from a 64-bit generator, the same on every standard library
/// (std::uniform_real_distribution is not), so sampled exclusion files are reproducible.
inline double unit_interval(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace detail

/// The robot's collision geometry in FCL (the robot traits' `collision_policy`). One object per
/// collision primitive of each link. Not thread-safe: queries reuse scratch results.
template <class R>
class CollisionModel {
public:
  /// A rigid transform in the robot's scalar.
  using Transform = Eigen::Transform<robot_scalar<R>, 3, Eigen::Isometry>;

  /// Builds the objects of `model`, excluding only adjacent link pairs (see adjacent_link_pairs()).
  /// Load the robot's exclusion file or call compute_allowed_pairs() for the full set.
  explicit CollisionModel(const RobotModel<R>& model) : CollisionModel(model, adjacent_link_pairs(model.description)) {}

  /// Builds the objects of `model` with the exclusions `allowed` (adjacent pairs are added to them).
  /// Meshes become convex hulls or triangle trees as `model.mesh_collision` says (mesh.hpp).
  /// Throws ModelError for a degenerate primitive or a mesh that cannot be read or used.
  CollisionModel(const RobotModel<R>& model, const AllowedCollisions& allowed)
      : model_(&model), data_(model), request_(1, false) {
    const auto& links = model.description.links;
    for (std::size_t l = 0; l < links.size(); ++l) {
      for (std::size_t g = 0; g < links[l].collision.size(); ++g) {
        const auto& geometry = links[l].collision[g];
        const std::string owner = "robot '" + model.name + "', link '" + links[l].name + "'";
        detail::Geometry made = detail::make_geometry(geometry.shape, owner, model.mesh_collision);
        auto object = std::make_unique<fcl::CollisionObjectd>(made.fcl);
        robot_.push_back({static_cast<int>(l), geometry.origin, made.center, made.half, std::move(object),
                          Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                          Eigen::Matrix3d::Identity(), std::move(made.mesh)});
      }
    }
    set_allowed(allowed);
    // The first contact FCL reports grows its result vector; do it now so later checks reuse it.
    if (!robot_.empty()) {
      result_.clear();
      fcl::collide(robot_[0].object.get(), robot_[0].object.get(), request_, result_);
      result_.clear();
    }
    update(data_);
  }

  CollisionModel(const CollisionModel&) = delete;
  CollisionModel& operator=(const CollisionModel&) = delete;
  /// Movable: FCL objects stay where they are on the heap.
  CollisionModel(CollisionModel&&) noexcept = default;
  /// Movable.
  CollisionModel& operator=(CollisionModel&&) noexcept = default;

  /// The robot model the objects come from.
  const RobotModel<R>& model() const noexcept { return *model_; }
  /// The exclusions in force (the given ones plus the adjacent pairs).
  const AllowedCollisions& allowed() const noexcept { return allowed_; }
  /// Number of link link pairs (as object pairs) a self-collision check visits.
  int checked_pair_count() const noexcept { return static_cast<int>(pairs_.size()); }

  /// Replaces the exclusions (adjacent pairs are always kept). Allocates; not for the tick.
  void set_allowed(const AllowedCollisions& allowed) {
    const int n = static_cast<int>(model_->description.links.size());
    if (allowed.link_count() != n && allowed.link_count() != 0)
      throw ModelError("robot '" + model_->name + "': the allowed-collision set covers " +
                       std::to_string(allowed.link_count()) + " links, the model has " + std::to_string(n));
    allowed_ = adjacent_link_pairs(model_->description);
    allowed_.samples = allowed.samples;
    allowed_.seed = allowed.seed;
    for (const auto& pair : allowed.pairs()) allowed_.allow(pair.a, pair.b, pair.reason);
    pairs_.clear();
    for (std::size_t i = 0; i < robot_.size(); ++i)
      for (std::size_t j = i + 1; j < robot_.size(); ++j)
        if (!allowed_.allowed(robot_[i].link, robot_[j].link))
          pairs_.push_back({static_cast<int>(i), static_cast<int>(j)});
  }

  /// Places every object from the link world poses in `data`. No heap allocation.
  void update(const robot_kinematics_data<R>& data) {
    using Kinematics = robot_kinematics<R>;
    for (auto& entry : robot_) {
      const fcl::Transform3d pose = Kinematics::frame(data, entry.link).template cast<double>() * entry.origin;
      entry.object->setTransform(pose);
      entry.object->computeAABB();
      // Our own tight box (|R| h) for the self-collision pre-test; FCL's is a bounding sphere's.
      const Eigen::Vector3d half = pose.linear().cwiseAbs() * entry.half;
      entry.world_center = pose * entry.center;
      entry.axes = pose.linear();
      entry.lower = entry.world_center - half;
      entry.upper = entry.world_center + half;
    }
    for (auto& entry : world_) {
      if (entry.palm < 0) continue;
      entry.object->setTransform(Kinematics::frame(data, entry.palm).template cast<double>() * entry.grip);
      entry.object->computeAABB();
    }
  }

  /// Forward kinematics of `q` at `base` into the model's own data, then update(). No heap allocation.
  void update(const JointVector<R>& q, const BasePose& base = {}) {
    robot_kinematics<R>::forward(*model_, data_, q, base);
    update(data_);
  }

  /// The kinematics data the second update() overload fills.
  const robot_kinematics_data<R>& kinematics() const noexcept { return data_; }

  /// True when two links not excluded from each other touch. With `colliding` null it stops at the
  /// first contact and allocates nothing in this code (FCL's libccd narrow phase allocates a small
  /// support object for box and cylinder pairs whose bounding boxes overlap; sphere pairs do not);
  /// otherwise it fills `colliding` with every touching link pair (a < b), once each.
  bool self_collision(std::vector<std::pair<int, int>>* colliding = nullptr) const {
    if (colliding) colliding->clear();
    bool any = false;
    for (const auto& pair : pairs_) {
      const auto& a = robot_[static_cast<std::size_t>(pair.first)];
      const auto& b = robot_[static_cast<std::size_t>(pair.second)];
      if ((a.lower.array() > b.upper.array()).any() || (b.lower.array() > a.upper.array()).any()) continue;
      if (detail::boxes_disjoint(a.world_center, a.axes, a.half, b.world_center, b.axes, b.half)) continue;
      // A link with several primitives meets another link through several object pairs.
      if (colliding &&
          std::find(colliding->begin(), colliding->end(), std::pair<int, int>(a.link, b.link)) != colliding->end())
        continue;
      result_.clear();
      if (fcl::collide(a.object.get(), b.object.get(), request_, result_) == 0) continue;
      any = true;
      if (!colliding) return true;
      colliding->emplace_back(a.link, b.link);
    }
    return any;
  }

  /// Builds the world objects (box, sphere, cylinder at `pose`) into a dynamic AABB tree. An object
  /// held by a hand (`held_by`) is not checked against that hand's links (see hand_links()); it
  /// moves with the hand instead of standing where it was: every update() places it at the palm's
  /// pose times its `grip` (as carry_held_objects() does), and world_collision() checks it against
  /// the other world objects and the robot's other links. Until the first update() it stands at
  /// `pose`. A mesh object is read as the robot's meshes are. Allocates; call it when the world changes, not every tick.
  void set_world(const WorldState& world) {
    manager_ = std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>();
    world_.clear();
    world_.reserve(world.objects.size());
    const std::size_t link_count = model_->description.links.size();
    for (const auto& object : world.objects) {
      WorldEntry entry;
      entry.name = object.name;
      detail::Geometry made =
          detail::make_geometry(object.shape, "world object '" + object.name + "'", model_->mesh_collision);
      entry.object = std::make_unique<fcl::CollisionObjectd>(made.fcl, object.pose);
      entry.mesh = std::move(made.mesh);
      entry.object->computeAABB();
      entry.ignored.assign(link_count, 0);
      if (object.held_by) {
        for (int link : hand_links(*object.held_by)) entry.ignored[static_cast<std::size_t>(link)] = 1;
        entry.palm = palm_of(*object.held_by);
        entry.grip = object.grip;
      }
      world_.push_back(std::move(entry));
    }
    // Only what stands still goes into the tree; carried objects are checked one by one.
    std::vector<fcl::CollisionObjectd*> objects;
    for (auto& entry : world_) {
      entry.object->setUserData(&entry);
      if (entry.palm < 0) objects.push_back(entry.object.get());
    }
    manager_->registerObjects(objects);
    manager_->setup();
  }

  /// Number of world objects from the last set_world().
  int world_object_count() const noexcept { return static_cast<int>(world_.size()); }

  /// True when a robot link touches a world object, or a held object touches another world object
  /// or a link outside its hand. With `colliding` null it stops at the first contact; otherwise it
  /// lists every contact, once per pair.
  bool world_collision(std::vector<WorldContact>* colliding = nullptr) const {
    if (colliding) colliding->clear();
    if (!manager_ || world_.empty()) return false;
    WorldQuery query{this, -1, colliding, false};
    for (const auto& entry : robot_) {
      query.link = entry.link;
      query.robot_object = entry.object.get();
      manager_->collide(entry.object.get(), &query, &CollisionModel::world_callback);
      if (query.found && !colliding) return true;
    }
    for (std::size_t h = 0; h < world_.size(); ++h) {
      const WorldEntry& held = world_[h];
      if (held.palm < 0) continue;
      // Against what stands still.
      query.link = held.palm;
      query.robot_object = held.object.get();
      query.held = &held;
      manager_->collide(held.object.get(), &query, &CollisionModel::world_callback);
      query.held = nullptr;
      if (query.found && !colliding) return true;
      // Against the robot, its own hand excepted.
      const auto& box = held.object->getAABB();
      for (const auto& robot : robot_) {
        if (held.ignored[static_cast<std::size_t>(robot.link)]) continue;
        if ((robot.lower.array() > box.max_.array()).any() || (box.min_.array() > robot.upper.array()).any()) continue;
        if (!touch(*robot.object, *held.object)) continue;
        query.found = true;
        if (!colliding) return true;
        record(*colliding, {robot.link, held.name, {}});
      }
      // Against what another hand holds.
      for (std::size_t k = h + 1; k < world_.size(); ++k) {
        if (world_[k].palm < 0 || !touch(*held.object, *world_[k].object)) continue;
        query.found = true;
        if (!colliding) return true;
        record(*colliding, {held.palm, world_[k].name, held.name});
      }
    }
    return query.found;
  }

  /// Distance between link `link` (any of its primitives) and world object `object`; 0 when they
  /// touch. Throws ModelError for an unknown object or a link without collision geometry.
  double distance(int link, std::string_view object) const {
    const WorldEntry& entry = world_entry(object);
    double best = std::numeric_limits<double>::infinity();
    bool has_geometry = false;
    for (const auto& robot : robot_) {
      if (robot.link != link) continue;
      has_geometry = true;
      best = std::min(best, pair_distance(*robot.object, *entry.object));
    }
    if (!has_geometry)
      throw ModelError("robot '" + model_->name + "': link " + link_name(link) + " has no collision geometry");
    return best;
  }
  /// distance() by link name.
  double distance(std::string_view link, std::string_view object) const {
    const auto index = model_->description.find_link(link);
    if (!index) throw ModelError("robot '" + model_->name + "' has no link '" + std::string(link) + "'");
    return distance(*index, object);
  }

  /// Smallest distance between the links `chain` moves and any world object (objects the chain's
  /// hand holds excepted); +infinity with no world or no geometry. `nearest` receives the object.
  double chain_distance(ChainId chain, std::string* nearest = nullptr) const {
    std::vector<char> in_chain(model_->description.links.size(), 0);
    for (int link : chain_links(chain)) in_chain[static_cast<std::size_t>(link)] = 1;
    double best = std::numeric_limits<double>::infinity();
    for (const auto& robot : robot_) {
      if (!in_chain[static_cast<std::size_t>(robot.link)]) continue;
      for (const auto& entry : world_) {
        if (entry.ignored[static_cast<std::size_t>(robot.link)]) continue;
        const double d = pair_distance(*robot.object, *entry.object);
        if (d < best) {
          best = d;
          if (nearest) *nearest = entry.name;
        }
      }
    }
    return best;
  }

  /// The links moved by the joints of `chain`: each joint's child link, the child link of every
  /// URDF mimic joint that follows one of them (a gripper's second finger), and what is bolted to
  /// them by fixed joints.
  std::vector<int> chain_links(ChainId chain) const {
    const auto& description = model_->description;
    std::vector<char> member(description.links.size(), 0);
    for (int joint : model_->chains[chain].joints) {
      const int j = model_->joint_of_index[static_cast<std::size_t>(joint)];
      member[static_cast<std::size_t>(description.joints[static_cast<std::size_t>(j)].child_link)] = 1;
    }
    add_followers(chain, member);
    return close_over_fixed(member);
  }

  /// Hook for held objects: the links a held object may touch without counting as a collision.
  /// Today the hand chain's links (with the fingers that follow its joints by URDF mimic) plus the
  /// link its joints hang from (the palm); the grasp skill may narrow this to the contact links.
  std::vector<int> hand_links(ChainId hand) const {
    const auto& description = model_->description;
    std::vector<char> member(description.links.size(), 0);
    for (int joint : model_->chains[hand].joints) {
      const auto& j =
          description.joints[static_cast<std::size_t>(model_->joint_of_index[static_cast<std::size_t>(joint)])];
      member[static_cast<std::size_t>(j.child_link)] = 1;
      member[static_cast<std::size_t>(j.parent_link)] = 1;
    }
    add_followers(hand, member);
    return close_over_fixed(member);
  }

  /// Marks in `member` the child link of every mimic joint whose leader is a joint of `chain`.
  void add_followers(ChainId chain, std::vector<char>& member) const {
    const auto& joints = model_->chains[chain].joints;
    for (const auto& mimic : model_->mimics)
      if (std::find(joints.begin(), joints.end(), mimic.leader) != joints.end()) {
        const int j = model_->joint_of_index[static_cast<std::size_t>(mimic.follower)];
        member[static_cast<std::size_t>(model_->description.joints[static_cast<std::size_t>(j)].child_link)] = 1;
      }
  }

  /// "a vs b, c vs d" with link names, for messages.
  std::string describe(const std::vector<std::pair<int, int>>& pairs) const {
    std::string out;
    for (const auto& [a, b] : pairs) out += (out.empty() ? "" : ", ") + link_name(a) + " vs " + link_name(b);
    return out;
  }
  /// "link vs 'object', ..." for messages ("'cup' (held by link) vs 'object'" for a held object).
  std::string describe(const std::vector<WorldContact>& contacts) const {
    std::string out;
    for (const auto& contact : contacts) {
      out += out.empty() ? "" : ", ";
      if (!contact.held.empty())
        out += "'" + contact.held + "' (held by " + link_name(contact.link) + ")";
      else
        out += link_name(contact.link);
      out += " vs '" + contact.object + "'";
    }
    return out;
  }
  /// Every self and world contact at the current placement as one sentence; empty when free. Allocates.
  std::string collisions() const {
    std::vector<std::pair<int, int>> self;
    std::vector<WorldContact> world;
    self_collision(&self);
    world_collision(&world);
    std::string out = describe(self);
    const std::string w = describe(world);
    if (!w.empty()) out += (out.empty() ? "" : ", ") + w;
    return out;
  }
  /// True when the current placement touches itself or the world.
  bool in_collision() const { return self_collision() || world_collision(); }

  /// The name of link `link`.
  std::string link_name(int link) const {
    const auto& links = model_->description.links;
    if (link < 0 || link >= static_cast<int>(links.size())) return "#" + std::to_string(link);
    return links[static_cast<std::size_t>(link)].name;
  }

private:
  struct RobotEntry {
    int link;
    Eigen::Isometry3d origin;  // primitive in the link frame
    Eigen::Vector3d center;    // local bounding box centre (a mesh's is off its origin)
    Eigen::Vector3d half;      // local half extents
    std::unique_ptr<fcl::CollisionObjectd> object;
    Eigen::Vector3d lower, upper;                            // world bounding box from the last update()
    Eigen::Vector3d world_center = Eigen::Vector3d::Zero();  // the local box's centre and axes in the world
    Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
    std::shared_ptr<const MeshGeometry> mesh;  // a mesh's shared geometry, or null
  };
  struct WorldEntry {
    std::string name;
    std::unique_ptr<fcl::CollisionObjectd> object;
    std::shared_ptr<const MeshGeometry> mesh;  // a mesh's shared geometry, or null
    std::vector<char> ignored;                 // per link: 1 when this (held) object may touch it
    int palm = -1;                             // held: the link it moves with; -1: it stands still (in the tree)
    Eigen::Isometry3d grip = Eigen::Isometry3d::Identity();  // held: its pose in the palm frame
  };
  struct WorldQuery {
    const CollisionModel* self;
    int link;
    std::vector<WorldContact>* out;
    bool found;
    const fcl::CollisionObjectd* robot_object = nullptr;  // the object queried against the tree
    const WorldEntry* held = nullptr;                     // when that object is a held one
  };

  static bool world_callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* cdata) {
    auto& query = *static_cast<WorldQuery*>(cdata);
    fcl::CollisionObjectd* world_object = o1 == query.robot_object ? o2 : o1;
    const auto* entry = static_cast<const WorldEntry*>(world_object->getUserData());
    if (!query.held && entry->ignored[static_cast<std::size_t>(query.link)]) return false;
    auto& result = query.self->result_;
    result.clear();
    if (fcl::collide(o1, o2, query.self->request_, result) == 0) return false;
    if (query.out) record(*query.out, {query.link, entry->name, query.held ? query.held->name : std::string()});
    query.found = true;
    return query.out == nullptr;  // stop the traversal when nobody wants the full list
  }

  // Adds `contact` to `out` unless it is there already.
  static void record(std::vector<WorldContact>& out, WorldContact contact) {
    const bool seen = std::any_of(out.begin(), out.end(), [&](const WorldContact& c) {
      return c.link == contact.link && c.object == contact.object && c.held == contact.held;
    });
    if (!seen) out.push_back(std::move(contact));
  }

  bool touch(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) const {
    result_.clear();
    return fcl::collide(&a, &b, request_, result_) != 0;
  }

  // The link a hand chain's joints hang from (its palm), or -1 for a chain without joints.
  int palm_of(ChainId hand) const {
    const auto& joints = model_->chains[hand].joints;
    if (joints.empty()) return -1;
    return model_->description
        .joints[static_cast<std::size_t>(model_->joint_of_index[static_cast<std::size_t>(joints.front())])]
        .parent_link;
  }

  double pair_distance(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) const {
    if (touch(a, b)) return 0.0;
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    return std::max(0.0, fcl::distance(&a, &b, request, result));
  }

  const WorldEntry& world_entry(std::string_view object) const {
    for (const auto& entry : world_)
      if (entry.name == object) return entry;
    throw ModelError("no world object '" + std::string(object) + "' (call set_world with it first)");
  }

  std::vector<int> close_over_fixed(std::vector<char>& member) const {
    const auto& description = model_->description;
    for (std::size_t l = 1; l < description.links.size(); ++l) {
      const auto& joint = description.joints[static_cast<std::size_t>(description.links[l].parent_joint)];
      if (joint.type == JointType::fixed && member[static_cast<std::size_t>(joint.parent_link)]) member[l] = 1;
    }
    std::vector<int> out;
    for (std::size_t l = 0; l < member.size(); ++l)
      if (member[l]) out.push_back(static_cast<int>(l));
    return out;
  }

  const RobotModel<R>* model_;
  robot_kinematics_data<R> data_;
  AllowedCollisions allowed_;
  std::vector<RobotEntry> robot_;
  std::vector<std::pair<int, int>> pairs_;  // object pairs a self check visits
  std::vector<WorldEntry> world_;
  std::unique_ptr<fcl::DynamicAABBTreeCollisionManagerd> manager_;
  fcl::CollisionRequestd request_;
  mutable fcl::CollisionResultd result_;
};

/// Samples `samples` random configurations (seeded, reproducible on every platform) and returns
/// the exclusions: adjacent pairs, pairs in collision at the zero configuration and in at least
/// 95% of the samples ("always"), and pairs never in collision ("never"). The zero configuration
/// is every joint at 0 clamped into its limits; joints without limits are sampled in [-pi, pi].
template <class R>
AllowedCollisions compute_allowed_pairs(const RobotModel<R>& model, int samples = 100000, std::uint64_t seed = 1) {
  if (samples <= 0) throw ModelError("compute_allowed_pairs needs a positive number of samples");
  CollisionModel<R> collision(model);  // adjacent pairs only: everything else is measured
  const int n = static_cast<int>(model.description.links.size());
  std::vector<int> count(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0);
  std::vector<std::pair<int, int>> colliding;

  JointVector<R> q = model.constant(0).cwiseMax(model.lower).cwiseMin(model.upper);
  collision.update(q);
  collision.self_collision(&colliding);
  std::vector<char> at_zero(count.size(), 0);
  for (const auto& [a, b] : colliding) at_zero[static_cast<std::size_t>(a * n + b)] = 1;

  constexpr double pi = 3.14159265358979323846;
  std::mt19937_64 rng(seed);
  for (int s = 0; s < samples; ++s) {
    for (int i = 0; i < model.dof(); ++i) {
      const double lo = std::isfinite(static_cast<double>(model.lower(i))) ? static_cast<double>(model.lower(i)) : -pi;
      const double hi = std::isfinite(static_cast<double>(model.upper(i))) ? static_cast<double>(model.upper(i)) : pi;
      q(i) = static_cast<robot_scalar<R>>(lo + detail::unit_interval(rng) * (hi - lo));
    }
    collision.update(q);
    collision.self_collision(&colliding);
    for (const auto& [a, b] : colliding) ++count[static_cast<std::size_t>(a * n + b)];
  }

  AllowedCollisions allowed = adjacent_link_pairs(model.description);
  allowed.samples = samples;
  allowed.seed = seed;
  std::vector<char> has_geometry(static_cast<std::size_t>(n), 0);
  for (int l = 0; l < n; ++l)
    has_geometry[static_cast<std::size_t>(l)] = !model.description.links[static_cast<std::size_t>(l)].collision.empty();
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      if (allowed.allowed(a, b) || !has_geometry[static_cast<std::size_t>(a)] ||
          !has_geometry[static_cast<std::size_t>(b)])
        continue;
      const int c = count[static_cast<std::size_t>(a * n + b)];
      if (at_zero[static_cast<std::size_t>(a * n + b)] && c >= (95 * samples + 99) / 100)
        allowed.allow(a, b, AllowedReason::always);
      else if (c == 0 && !at_zero[static_cast<std::size_t>(a * n + b)])
        allowed.allow(a, b, AllowedReason::never);
    }
  }
  return allowed;
}

}  // namespace taskmatrix::collision
