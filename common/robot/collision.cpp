#include "common/robot/collision.hpp"

#include "common/robot/fcl_mesh.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/AABB.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace ece::robot {
namespace {
const char* kFaceNames[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
// How far outside a box's extent along an axis a point may lie and still count as over
// the face (numerical slack of FCL's nearest points) [m].
constexpr double kEdgeSlack = 1e-6;

// Face of a box nearest to a point outside (or on) it: the axis along which the point
// lies farthest outside the box. Robust at edges because it uses the robot-side point.
// -1 when the point lies outside the box along two or more axes: the robot touches only an
// edge or a corner of the box (see CollisionChecker::check).
int boxFace(const Obstacle& o, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p_O = o.X_WO.inverse() * p_W;
  int best = 0, outside = 0;
  double best_out = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const double out = std::abs(p_O[i]) - 0.5 * o.size[i];
    if (out > kEdgeSlack) ++outside;
    if (out > best_out) {
      best_out = out;
      best = 2 * i + (p_O[i] < 0 ? 1 : 0);
    }
  }
  return outside >= 2 ? -1 : best;
}
}  // namespace

std::string Environment::surfaceName(int surface_id) const {
  const auto& o = obstacles.at(static_cast<size_t>(surface_id / 6));
  if (o.kind == Obstacle::Kind::kPlane) return o.name;
  return o.name + "/" + kFaceNames[surface_id % 6];
}

Eigen::Vector3d Environment::surfaceNormal(int surface_id) const {
  const auto& o = obstacles.at(static_cast<size_t>(surface_id / 6));
  const int face = surface_id % 6;
  Eigen::Vector3d n_O = Eigen::Vector3d::Zero();
  n_O[face / 2] = (face % 2 == 0) ? 1.0 : -1.0;
  return o.X_WO.linear() * n_O;
}

int Environment::surfaceCount() const {
  int n = 0;
  for (const auto& o : obstacles) n += o.kind == Obstacle::Kind::kPlane ? 1 : 6;
  return n;
}

bool ContactState::operator==(const ContactState& o) const {
  if (contacts.size() != o.contacts.size()) return false;
  for (size_t i = 0; i < contacts.size(); ++i)
    if (contacts[i].link != o.contacts[i].link || contacts[i].surface != o.contacts[i].surface) return false;
  return true;
}

std::string ContactState::toString(const RobotModel& model, const Environment& env) const {
  std::ostringstream os;
  os << "{";
  for (size_t i = 0; i < contacts.size(); ++i) {
    if (i) os << ", ";
    os << "(" << model.links()[static_cast<size_t>(contacts[i].link)].name << ", "
       << env.surfaceName(contacts[i].surface) << ")";
  }
  os << "}";
  return os.str();
}

const char* toString(Validity v) {
  switch (v) {
    case Validity::kValid: return "valid";
    case Validity::kNotFinite: return "configuration not finite";
    case Validity::kJointLimits: return "joint limits violated";
    case Validity::kPenetration: return "penetration";
    case Validity::kNonSensingContact: return "non-sensing link in contact";
    case Validity::kSelfCollision: return "self-collision";
  }
  return "unknown";
}

struct CollisionChecker::Impl {
  struct RobotShape {
    int link;
    Eigen::Isometry3d X_LS;
    std::unique_ptr<fcl::CollisionObjectd> object;
    std::shared_ptr<fcl::CollisionGeometryd> mesh;  // the SharedBvh of a mesh shape, else null
  };
  std::vector<RobotShape> robot;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> env_objects;
  std::vector<int> env_index;                          // user data targets (stable storage)
  std::vector<std::pair<int, int>> self_links;         // link pairs checked for self-collision
  std::vector<std::pair<size_t, size_t>> self_shapes;  // their shape pairs (indices into robot)

  // True if any of the shape pairs overlaps (after place()).
  bool anyOverlap(const std::vector<std::pair<size_t, size_t>>& pairs) const {
    for (const auto& [i, j] : pairs) {
      const auto* a = robot[i].object.get();
      const auto* b = robot[j].object.get();
      if (!a->getAABB().overlap(b->getAABB())) continue;
      fcl::CollisionRequestd req;
      fcl::CollisionResultd res;
      if (fcl::collide(a, b, req, res) > 0) return true;
    }
    return false;
  }

  struct Query {
    const CollisionChecker* self;
    int link;        // reported under (the body's)
    int shape_link;  // the shape's own
    double tolerance;
    std::map<std::pair<int, int>, Contact>* hits;  // (link, obstacle) -> closest
  };

  // The narrow phase of one robot shape against one obstacle; true: penetration (stop).
  static bool pairDistance(fcl::CollisionObjectd* rob_obj, fcl::CollisionObjectd* env_obj, Query* q) {
    const int obstacle = *static_cast<int*>(env_obj->getUserData());
    fcl::DistanceRequestd req;
    req.enable_nearest_points = true;
    fcl::DistanceResultd res;
    // A mesh's distance is the least over its triangles: starting from just above the
    // tolerance lets FCL skip every bounding volume farther than that (5 instead of 13 us for
    // a 12-triangle cube 3 cm from a box); beyond the tolerance the result keeps that start
    // value. Intersecting triangles still give -1.
    if (rob_obj->getObjectType() == fcl::OT_BVH)
      res.min_distance = std::nextafter(q->tolerance, std::numeric_limits<double>::infinity());
    fcl::distance(rob_obj, env_obj, req, res);
    if (res.min_distance <= 0.0) return true;  // stop: the configuration is invalid
    if (res.min_distance <= q->tolerance) {
      const auto key = std::make_pair(q->link, obstacle);
      auto it = q->hits->find(key);
      if (it == q->hits->end() || it->second.distance > res.min_distance) {
        const Obstacle& o = q->self->env_.obstacles[static_cast<size_t>(obstacle)];
        const int face = o.kind == Obstacle::Kind::kPlane ? 4 : boxFace(o, res.nearest_points[0]);
        if (face < 0) return false;  // edge or corner touch: not a contact (see check())
        Contact c;
        c.link = q->link;
        if (q->shape_link != q->link) c.point_link = q->shape_link;
        c.p_robot_W = res.nearest_points[0];
        c.surface = obstacle * 6 + face;
        c.normal_W = q->self->env_.surfaceNormal(c.surface);
        c.distance = res.min_distance;
        (*q->hits)[key] = c;
      }
    }
    return false;
  }

  // The robot's shapes at q. The last q is kept: callers ask one configuration about many
  // link / surface pairs (linkSurfaceDistance), and the forward kinematics dominated.
  Eigen::VectorXd placed_q;
  void place(const RobotModel& model, const Eigen::VectorXd& q) {
    if (placed_q.size() == q.size() && placed_q == q) return;
    placed_q = q;
    const auto X_WL = model.forwardKinematics(q);
    for (auto& s : robot) {
      const Eigen::Isometry3d X_WS = X_WL[static_cast<size_t>(s.link)] * s.X_LS;
      s.object->setTransform(X_WS.linear(), X_WS.translation());
      s.object->computeAABB();
    }
  }
};

CollisionChecker::CollisionChecker(std::shared_ptr<const RobotModel> model, Environment env,
                                   const std::vector<std::string>& sensing_links, double contact_tolerance,
                                   const std::map<std::string, std::string>& bodies)
    : CollisionChecker(std::move(model), std::move(env), sensing_links, contact_tolerance, bodies, nullptr) {}

CollisionChecker::CollisionChecker(std::shared_ptr<const RobotModel> model, Environment env,
                                   const std::vector<std::string>& sensing_links, double contact_tolerance,
                                   const std::map<std::string, std::string>& bodies, const Impl* share)
    : model_(std::move(model)),
      env_(std::move(env)),
      sensing_names_(sensing_links),
      bodies_(bodies),
      tolerance_(contact_tolerance),
      impl_(std::make_unique<Impl>()) {
  if (!model_) throw std::invalid_argument("CollisionChecker: null robot model");
  if (!(contact_tolerance > 0.0)) throw std::invalid_argument("CollisionChecker: contact_tolerance must be > 0");
  sensing_.assign(model_->links().size(), false);
  for (const auto& name : sensing_links) {
    const int l = model_->linkIndex(name);
    if (l < 0)
      throw std::invalid_argument("sensing link '" + name + "' is not a link of robot '" + model_->name() + "'");
    sensing_[static_cast<size_t>(l)] = true;
  }
  reporting_.resize(model_->links().size());
  for (size_t l = 0; l < reporting_.size(); ++l) reporting_[l] = static_cast<int>(l);
  std::map<std::string, int> first_of_body;
  for (const auto& name : sensing_links) {  // in sensing_links order: the body's first link reports
    const auto b = bodies_.find(name);
    if (b == bodies_.end()) continue;
    const int l = model_->linkIndex(name);
    reporting_[static_cast<size_t>(l)] = first_of_body.emplace(b->second, l).first->second;
  }
  for (const auto& [link, body] : bodies_)
    if (!first_of_body.count(body) ||
        std::find(sensing_links.begin(), sensing_links.end(), link) == sensing_links.end())
      throw std::invalid_argument("body '" + body + "': link '" + link + "' is not a sensing link");
  std::map<const TriangleMesh*, std::shared_ptr<fcl::CollisionGeometryd>> bvh_of;  // links sharing a mesh
  for (size_t l = 0; l < model_->links().size(); ++l) {
    for (const auto& s : model_->links()[l].collision) {
      // Primitives are cheap and per checker (their CollisionObject writes their local AABB).
      std::shared_ptr<fcl::CollisionGeometryd> g, mesh;
      switch (s.kind) {
        case CollisionShape::Kind::kSphere: g = std::make_shared<fcl::Sphered>(s.size[0]); break;
        case CollisionShape::Kind::kBox: g = std::make_shared<fcl::Boxd>(s.size[0], s.size[1], s.size[2]); break;
        case CollisionShape::Kind::kCylinder: g = std::make_shared<fcl::Cylinderd>(s.size[0], s.size[1]); break;
        case CollisionShape::Kind::kCapsule: g = std::make_shared<fcl::Capsuled>(s.size[0], s.size[1]); break;
        case CollisionShape::Kind::kMesh: {
          if (!s.mesh) throw std::invalid_argument("link '" + model_->links()[l].name + "': mesh shape without mesh");
          if (share) {
            mesh = share->robot[impl_->robot.size()].mesh;
          } else {
            auto& bvh = bvh_of[s.mesh.get()];
            if (!bvh) bvh = std::make_shared<SharedBvh>(*s.mesh);
            mesh = bvh;
          }
          g = mesh;
          break;
        }
      }
      impl_->robot.push_back({static_cast<int>(l), s.X_LS, std::make_unique<fcl::CollisionObjectd>(g), mesh});
    }
  }
  if (share) {
    impl_->self_links = share->self_links;
    impl_->self_shapes = share->self_shapes;
  } else {
    initSelfCollisionPairs();
  }
  impl_->env_index.resize(env_.obstacles.size());
  for (size_t i = 0; i < env_.obstacles.size(); ++i) {
    const Obstacle& o = env_.obstacles[i];
    if (!(o.size.head<2>().minCoeff() > 0) || (o.kind == Obstacle::Kind::kBox && !(o.size[2] > 0)))
      throw std::invalid_argument("obstacle '" + o.name + "': size must be positive");
    impl_->env_index[i] = static_cast<int>(i);
    std::shared_ptr<fcl::CollisionGeometryd> g;
    Eigen::Isometry3d X = o.X_WO;
    if (o.kind == Obstacle::Kind::kBox) {
      g = std::make_shared<fcl::Boxd>(o.size[0], o.size[1], o.size[2]);
    } else {
      g = std::make_shared<fcl::Boxd>(o.size[0], o.size[1], kPlaneThickness);
      X = o.X_WO * Eigen::Translation3d(0, 0, -0.5 * kPlaneThickness);
    }
    auto obj = std::make_unique<fcl::CollisionObjectd>(g, X.linear(), X.translation());
    obj->setUserData(&impl_->env_index[i]);
    obj->computeAABB();
    impl_->env_objects.push_back(std::move(obj));
  }
}

void CollisionChecker::initSelfCollisionPairs() {
  const auto& links = model_->links();
  const auto& joints = model_->joints();
  auto hasGeometry = [&](int l) { return !links[static_cast<size_t>(l)].collision.empty(); };
  // Nearest ancestor with collision geometry (-1: none).
  auto geometricParent = [&](int l) {
    for (int j = links[static_cast<size_t>(l)].parent_joint; j >= 0;) {
      const int p = joints[static_cast<size_t>(j)].parent_link;
      if (hasGeometry(p)) return p;
      j = links[static_cast<size_t>(p)].parent_joint;
    }
    return -1;
  };
  std::vector<std::vector<size_t>> shapes_of(links.size());  // indices into impl_->robot
  for (size_t i = 0; i < impl_->robot.size(); ++i) shapes_of[static_cast<size_t>(impl_->robot[i].link)].push_back(i);
  Eigen::VectorXd q0 =
      Eigen::VectorXd::Zero(model_->dof()).cwiseMax(model_->lowerLimits()).cwiseMin(model_->upperLimits());
  impl_->place(*model_, q0);
  for (int a = 0; a < static_cast<int>(links.size()); ++a) {
    for (int b = a + 1; b < static_cast<int>(links.size()); ++b) {
      if (!hasGeometry(a) || !hasGeometry(b) || geometricParent(a) == b || geometricParent(b) == a) continue;
      std::vector<std::pair<size_t, size_t>> shapes;
      for (size_t i : shapes_of[static_cast<size_t>(a)])
        for (size_t k : shapes_of[static_cast<size_t>(b)]) shapes.emplace_back(i, k);
      if (impl_->anyOverlap(shapes)) continue;  // touching at the reference configuration
      impl_->self_links.emplace_back(a, b);
      impl_->self_shapes.insert(impl_->self_shapes.end(), shapes.begin(), shapes.end());
    }
  }
}

const std::vector<std::pair<int, int>>& CollisionChecker::selfCollisionPairs() const { return impl_->self_links; }

std::pair<int, int> CollisionChecker::selfCollidingLinks(const Eigen::VectorXd& q) {
  impl_->place(*model_, q);
  for (const auto& [a, b] : impl_->self_links) {
    std::vector<std::pair<size_t, size_t>> shapes;
    for (size_t i = 0; i < impl_->robot.size(); ++i)
      for (size_t k = 0; k < impl_->robot.size(); ++k)
        if (impl_->robot[i].link == a && impl_->robot[k].link == b) shapes.emplace_back(i, k);
    if (impl_->anyOverlap(shapes)) return {a, b};
  }
  return {-1, -1};
}

CollisionChecker::~CollisionChecker() = default;
CollisionChecker::CollisionChecker(CollisionChecker&&) noexcept = default;
CollisionChecker& CollisionChecker::operator=(CollisionChecker&&) noexcept = default;

CollisionChecker CollisionChecker::clone() const {
  return CollisionChecker(model_, env_, sensing_names_, tolerance_, bodies_, impl_.get());
}

StateCheck CollisionChecker::check(const Eigen::VectorXd& q) {
  ++queries_;
  StateCheck out;
  if (q.size() != model_->dof() || !q.allFinite()) {
    out.reason = Validity::kNotFinite;
    return out;
  }
  if (!model_->withinLimits(q)) {
    out.reason = Validity::kJointLimits;
    return out;
  }
  impl_->place(*model_, q);
  std::map<std::pair<int, int>, Contact> hits;
  // Only pairs whose bounding boxes, one grown by the tolerance, overlap can touch or
  // penetrate; the narrow phase (GJK) runs for those alone. (FCL's broadphase distance query
  // ran at least one narrow-phase distance per robot shape even in free space: 20 % more
  // iterations of a contingent planner in the same time without it, bench/RESULTS.md.)
  const Eigen::Vector3d grow = Eigen::Vector3d::Constant(tolerance_);
  for (auto& s : impl_->robot) {
    const fcl::AABBd& box = s.object->getAABB();
    const fcl::AABBd reach(box.min_ - grow, box.max_ + grow);
    Impl::Query query{this, reporting_[static_cast<size_t>(s.link)], s.link, tolerance_, &hits};
    for (auto& e : impl_->env_objects) {
      if (!reach.overlap(e->getAABB())) continue;
      if (Impl::pairDistance(s.object.get(), e.get(), &query)) {
        out.reason = Validity::kPenetration;
        return out;
      }
    }
  }
  for (auto& [key, c] : hits) {
    if (!sensing_[static_cast<size_t>(c.link)]) {
      out.reason = Validity::kNonSensingContact;
      out.contact.contacts.clear();
      return out;
    }
    out.contact.contacts.push_back(c);
  }
  if (impl_->anyOverlap(impl_->self_shapes)) {
    out.reason = Validity::kSelfCollision;
    out.contact.contacts.clear();
    return out;
  }
  std::sort(out.contact.contacts.begin(), out.contact.contacts.end());
  // Two faces of one box touched by one link collapse to the nearer face (one entry per pair).
  return out;
}

double CollisionChecker::linkSurfaceDistance(const Eigen::VectorXd& q, int link, int surface_id,
                                             Eigen::Vector3d* p_robot_W, Eigen::Vector3d* p_env_W, bool* penetrating) {
  return surfaceDistance(q, link, false, surface_id, p_robot_W, p_env_W, penetrating, nullptr);
}

double CollisionChecker::bodySurfaceDistance(const Eigen::VectorXd& q, int link, int surface_id,
                                             Eigen::Vector3d* p_robot_W, Eigen::Vector3d* p_env_W, bool* penetrating,
                                             int* point_link) {
  return surfaceDistance(q, link, true, surface_id, p_robot_W, p_env_W, penetrating, point_link);
}

double CollisionChecker::surfaceDistance(const Eigen::VectorXd& q, int link, bool whole_body, int surface_id,
                                         Eigen::Vector3d* p_robot_W, Eigen::Vector3d* p_env_W, bool* penetrating,
                                         int* point_link) {
  const int body = reporting_.at(static_cast<size_t>(link));
  ++queries_;
  impl_->place(*model_, q);
  const auto& env_obj = impl_->env_objects.at(static_cast<size_t>(surface_id / 6));
  double best = std::numeric_limits<double>::infinity();
  *penetrating = false;
  for (auto& s : impl_->robot) {
    if (whole_body ? reporting_[static_cast<size_t>(s.link)] != body : s.link != link) continue;
    fcl::DistanceRequestd req;
    req.enable_nearest_points = true;
    fcl::DistanceResultd res;
    fcl::distance(s.object.get(), env_obj.get(), req, res);
    if (res.min_distance <= 0.0) {
      *penetrating = true;
      if (point_link) *point_link = s.link;
      return 0.0;
    }
    if (res.min_distance < best) {
      best = res.min_distance;
      if (point_link) *point_link = s.link;
      if (p_robot_W) *p_robot_W = res.nearest_points[0];
      if (p_env_W) *p_env_W = res.nearest_points[1];
    }
  }
  return best;
}

}  // namespace ece::robot
