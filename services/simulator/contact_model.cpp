#include "services/simulator/contact_model.hpp"

#include "common/robot/fcl_mesh.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <limits>
#include <map>

namespace ece::simulator {

struct ContactModel::Impl {
  struct Shape {
    int link;
    bool sensed;
    Eigen::Isometry3d X_LS;
    std::shared_ptr<fcl::CollisionGeometryd> geometry;
  };
  struct Body {
    robot::Obstacle obstacle;
    Eigen::Vector3d half;  // box half extents (a plane is a thick slab below it)
    Eigen::Isometry3d X_WO;
    std::unique_ptr<fcl::CollisionObjectd> object;
  };
  std::vector<Shape> shapes;
  std::vector<Body> bodies;
};

ContactModel::ContactModel(const robot::RobotSetup& setup, const robot::Environment& env, const std::vector<int>& links,
                           const std::vector<int>& sensed, const ContactParams& params)
    : impl_(std::make_unique<Impl>()), params_(params) {
  for (int l : links) {
    const bool is_sensed = std::find(sensed.begin(), sensed.end(), l) != sensed.end();
    for (const robot::CollisionShape& s : setup.model.links()[static_cast<size_t>(l)].collision) {
      std::shared_ptr<fcl::CollisionGeometryd> g;
      switch (s.kind) {
        case robot::CollisionShape::Kind::kSphere: g = std::make_shared<fcl::Sphered>(s.size[0]); break;
        case robot::CollisionShape::Kind::kBox: g = std::make_shared<fcl::Boxd>(s.size[0], s.size[1], s.size[2]); break;
        case robot::CollisionShape::Kind::kCylinder: g = std::make_shared<fcl::Cylinderd>(s.size[0], s.size[1]); break;
        case robot::CollisionShape::Kind::kCapsule: g = std::make_shared<fcl::Capsuled>(s.size[0], s.size[1]); break;
        case robot::CollisionShape::Kind::kMesh:  // FCL's triangle-vs-box contacts (a surface, not a solid)
          g = std::make_shared<robot::SharedBvh>(*s.mesh);
          break;
      }
      impl_->shapes.push_back({l, is_sensed, s.X_LS, g});
    }
  }
  for (const robot::Obstacle& o : env.obstacles) {
    Impl::Body b;
    b.obstacle = o;
    if (o.kind == robot::Obstacle::Kind::kBox) {
      b.half = 0.5 * o.size;
      b.X_WO = o.X_WO;
    } else {
      b.half = Eigen::Vector3d(0.5 * o.size.x(), 0.5 * o.size.y(), 0.5 * robot::kPlaneThickness);
      b.X_WO = o.X_WO * Eigen::Translation3d(0, 0, -0.5 * robot::kPlaneThickness);
    }
    auto g = std::make_shared<fcl::Boxd>(2 * b.half.x(), 2 * b.half.y(), 2 * b.half.z());
    b.object = std::make_unique<fcl::CollisionObjectd>(g, b.X_WO.linear(), b.X_WO.translation());
    b.object->computeAABB();
    impl_->bodies.push_back(std::move(b));
  }
}

ContactModel::~ContactModel() = default;
ContactModel::ContactModel(ContactModel&&) noexcept = default;
ContactModel& ContactModel::operator=(ContactModel&&) noexcept = default;

namespace {

// The face of the box the point pushes on: the axis along which it lies farthest out of
// (or least deep inside) the box, measured in box half-extents.
Eigen::Vector3d faceNormal(const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& half, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p_O = X_WO.inverse() * p_W;
  int best = 0;
  double best_out = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const double out = std::abs(p_O[i]) - half[i];
    if (out > best_out) {
      best_out = out;
      best = i;
    }
  }
  Eigen::Vector3d n_O = Eigen::Vector3d::Zero();
  n_O[best] = p_O[best] < 0 ? -1.0 : 1.0;
  return X_WO.linear() * n_O;
}

}  // namespace

std::vector<SimContact> ContactModel::evaluate(const std::vector<Eigen::Isometry3d>& X_WL,
                                               const std::vector<Eigen::Isometry3d>* X_WL_prev, double dt,
                                               const std::set<std::pair<int, int>>& previous,
                                               const Eigen::Vector3d& p_WT) const {
  std::map<std::pair<int, int>, SimContact> pairs;
  for (const Impl::Shape& s : impl_->shapes) {
    const Eigen::Isometry3d& X_WLi = X_WL[static_cast<size_t>(s.link)];
    const Eigen::Isometry3d X_WS = X_WLi * s.X_LS;
    fcl::CollisionObjectd robot_obj(s.geometry, X_WS.linear(), X_WS.translation());
    robot_obj.computeAABB();
    for (std::size_t o = 0; o < impl_->bodies.size(); ++o) {
      const Impl::Body& b = impl_->bodies[o];
      const auto key = std::make_pair(s.link, static_cast<int>(o));
      const double tol = previous.count(key) ? 2 * params_.tolerance_m : params_.tolerance_m;
      fcl::AABBd grown = robot_obj.getAABB();
      grown.expand(fcl::Vector3d::Constant(tol));
      if (!grown.overlap(b.object->getAABB())) continue;
      fcl::CollisionRequestd creq(1, true);
      fcl::CollisionResultd cres;
      double depth = 0;
      Eigen::Vector3d point = X_WS.translation();
      if (fcl::collide(&robot_obj, b.object.get(), creq, cres) > 0 && cres.numContacts() > 0) {
        depth = std::max(0.0, cres.getContact(0).penetration_depth);
        point = cres.getContact(0).pos;
      } else {
        fcl::DistanceRequestd dreq(true);
        fcl::DistanceResultd dres;
        fcl::distance(&robot_obj, b.object.get(), dreq, dres);
        if (dres.min_distance > tol) continue;
        point = dres.nearest_points[0];
      }
      const Eigen::Vector3d n = faceNormal(b.X_WO, b.half, X_WS.translation());
      Eigen::Vector3d f = Eigen::Vector3d::Zero();
      if (depth > 0) {
        const double fn = params_.stiffness_n_per_m * depth;
        f = fn * n;
        if (X_WL_prev && dt > 0) {
          const Eigen::Vector3d p_prev = (*X_WL_prev)[static_cast<size_t>(s.link)] * (X_WLi.inverse() * point);
          const Eigen::Vector3d v = (point - p_prev) / dt;
          const Eigen::Vector3d vt = v - n * n.dot(v);
          f -= params_.friction * fn * vt / std::max(vt.norm(), params_.slip_velocity_m_s);
        }
      }
      auto it = pairs.find(key);
      if (it == pairs.end()) {
        SimContact c;
        c.link = s.link;
        c.obstacle = static_cast<int>(o);
        c.sensed = s.sensed;
        c.normal_W = n;
        c.point_W = point;
        c.penetration_m = depth;
        it = pairs.emplace(key, c).first;
      } else if (depth > it->second.penetration_m) {
        it->second.normal_W = n;
        it->second.point_W = point;
        it->second.penetration_m = depth;
      }
      it->second.force_W += f;
      it->second.torque_T += (point - p_WT).cross(f);
    }
  }
  std::vector<SimContact> out;
  for (auto& [key, c] : pairs) out.push_back(c);
  return out;
}

Wrench6 ContactModel::wrench(const std::vector<SimContact>& contacts, const Eigen::Isometry3d& X_WT) {
  Wrench6 w;
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero(), t_W = Eigen::Vector3d::Zero();
  for (const SimContact& c : contacts) {
    if (!c.sensed) continue;
    f_W += c.force_W;
    t_W += c.torque_T;
  }
  const Eigen::Matrix3d R_TW = X_WT.linear().transpose();
  w.force = R_TW * f_W;
  w.torque = R_TW * t_W;
  return w;
}

}  // namespace ece::simulator
