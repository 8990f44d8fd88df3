#pragma once
// A TriangleMesh as an FCL bounding-volume hierarchy: for the .cpp files that talk to FCL
// (the collision checker, the simulator's contact model); no other header includes it.
#include "common/robot/mesh.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>

#include <stdexcept>
#include <vector>

namespace ece::robot {

// Shareable between threads: FCL's CollisionObject constructor recomputes its geometry's
// local AABB, a write that would race with another thread's queries on a shared geometry
// (and briefly zero the bounding radius they read); it is computed here, once, and never again.
class SharedBvh final : public fcl::BVHModel<fcl::OBBRSSd> {
 public:
  explicit SharedBvh(const TriangleMesh& mesh) {
    std::vector<fcl::Vector3d> vertices(mesh.vertices.begin(), mesh.vertices.end());
    std::vector<fcl::Triangle> triangles;
    triangles.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
    if (beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size())) != fcl::BVH_OK ||
        addSubModel(vertices, triangles) != fcl::BVH_OK || endModel() != fcl::BVH_OK) {
      throw std::runtime_error("FCL could not build the BVH of mesh '" + mesh.file + "'");
    }
    fcl::BVHModel<fcl::OBBRSSd>::computeLocalAABB();
  }
  void computeLocalAABB() override {}
};

}  // namespace ece::robot
