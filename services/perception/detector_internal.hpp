#pragma once
// Private to ece_perception: what the detector's phases share, and the phases themselves.
// detector.cpp runs the pipeline (input, gravity, then the phases in order); each phase
// lives in the file named after it:
//   detector_planes.cpp     plane fitting (RANSAC, refit, components), horizontal planes
//   detector_support.cpp    the support surface among the horizontal planes
//   detector_walls.cpp      walls, then corners and convex edges from them
//   detector_objects.cpp    clusters above the support -> object/pile boxes, cardinality
//   detector_known_bin.cpp  known-bin mode: the bin's pose from two walls, its pile
// The step numbers in comments are those of README.md "Algorithm". No PCL here: the
// phases that call PCL include it themselves.

#include "common/core/result.hpp"
#include "services/perception/detector.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

namespace ece::perception::detail {

constexpr double kPi = 3.14159265358979323846;
inline const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ();
// World-frame points after decimation and filtering; phases pass indices into them.
using Points = std::vector<Eigen::Vector3f>;

struct Plane {
  Eigen::Vector3d n = kUp;  // unit
  double d = 0;             // n . p = d
  std::vector<int> inliers;
  double dist(const Eigen::Vector3f& p) const { return n.dot(p.cast<double>()) - d; }
};

// ---- Small geometry helpers ----------------------------------------------------------

// The q-quantile (0..1) of v, nearest rank; 0 for none. Out of line (detector_planes.cpp):
// inlined into callers that copy v, GCC 12 warns falsely (-Wfree-nonheap-object).
double percentile(std::vector<double> v, double q);

inline Eigen::Vector3d horizontal(const Eigen::Vector3d& v) { return Eigen::Vector3d(v.x(), v.y(), 0).normalized(); }

// Signed distance of a point's xy outside the support rectangle (<= 0 inside).
struct RectTest {
  Eigen::Matrix3d R_SW;
  Eigen::Vector3d p_SW;
  double hx, hy;
  explicit RectTest(const SupportSurface& s)
      : R_SW(s.X_WS.linear().transpose()), p_SW(-R_SW * s.X_WS.translation()), hx(s.size.x() / 2), hy(s.size.y() / 2) {}
  double operator()(const Eigen::Vector3d& p_W) const {
    const Eigen::Vector3d p = R_SW * p_W + p_SW;
    const double dx = std::abs(p.x()) - hx, dy = std::abs(p.y()) - hy;
    if (dx <= 0 && dy <= 0) return std::max(dx, dy);
    return std::hypot(std::max(dx, 0.0), std::max(dy, 0.0));
  }
};

// Height of p above the support plane.
inline double heightAbove(const SupportSurface& s, const Eigen::Vector3f& p) {
  return s.normal().dot(p.cast<double>() - s.X_WS.translation());
}

// Key of the xy grid cell (side `cell`) that holds (x, y), for sparse occupancy maps.
inline std::int64_t gridKey(double x, double y, double cell) {
  return (std::int64_t(std::floor(x / cell)) << 32) ^ (std::int64_t(std::floor(y / cell)) & 0xffffffff);
}

// ---- Plane fitting (detector_planes.cpp) ---------------------------------------------

// The PCL plane models the detector uses: any plane; a plane perpendicular to the axis
// (normal within eps of it: horizontal planes for axis = up); a plane parallel to the axis
// (normal perpendicular to it: vertical planes for axis = up).
enum class PlaneModel { kAny, kPerpendicularToAxis, kParallelToAxis };

// PCL RANSAC on an evenly strided subsample (cfg.ransac_points) of `idx`; no inliers set.
std::optional<Plane> ransac(const Points& pts, const std::vector<int>& idx, PlaneModel model,
                            const Eigen::Vector3d& axis, double eps_deg, const DetectorConfig& cfg, double distance);
// Least-squares plane through the given points; keeps pl's normal direction.
bool refit(const Points& pts, const std::vector<int>& idx, Plane& pl);
// The indices of idx within `distance` of the plane, in idx order.
std::vector<int> within(const Points& pts, const std::vector<int>& idx, const Plane& pl, double distance);
// Largest 8-connected component of the points rasterised on a 2D grid (coords a, b).
std::vector<int> largestComponent(const Points& pts, const std::vector<int>& idx, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, double cell);

// ---- Phase 1: horizontal planes (step 2; detector_planes.cpp) --------------------------

struct HorizontalPlanes {
  std::vector<Plane> planes;    // inliers: the refitted largest component of each
  std::vector<int> off_planes;  // points left on none of them
  std::size_t min_support = 0;  // inliers a plane needed to count
};
HorizontalPlanes findHorizontalPlanes(const Points& pts, const DetectorConfig& cfg);

// ---- Phase 2: support surface (step 3; detector_support.cpp) ---------------------------

// The plane objects rest on, with its inliers (indices into pts), or why there is none
// ("no support surface: ...").
struct ChosenSupport {
  SupportSurface surface;
  std::vector<int> inliers;
};
ece::Result<ChosenSupport> chooseSupport(const Points& pts, std::vector<Plane> planes,
                                          const std::vector<int>& off_planes, const Eigen::Vector3d& sensor_W,
                                          const DetectorConfig& cfg);
// Points above the support (beyond the inlier band) and near its rectangle, in index
// order: where walls and objects are looked for.
std::vector<int> pointsAboveSupport(const Points& pts, const SupportSurface& S, const DetectorConfig& cfg);

// ---- Phase 3: walls, corners, edges (steps 4-6; detector_walls.cpp) --------------------

std::vector<WallPlane> findWalls(const Points& pts, const std::vector<int>& above, const ChosenSupport& support,
                                 const Eigen::Vector3d& sensor_W, const DetectorConfig& cfg);
// Corners and convex edges of g (support and walls set); an edge needs evidence of a drop.
void addCornersAndEdges(const Points& pts, const DetectorConfig& cfg, SceneGeometry& g);

// ---- Phase 4: objects and piles (step 7; detector_objects.cpp) -------------------------

struct Objects {
  std::vector<ObjectCluster> clusters;  // sorted by position (stable ids between frames)
  std::size_t points = 0;               // candidate points that were clustered
};
Objects findObjects(const Points& pts, const std::vector<int>& above, const SceneGeometry& g, const DetectorConfig& cfg,
                    const DetectOptions& opt);
// Box, height-map volume and cardinality of the points idx resting on s.
ObjectCluster makeCluster(const Points& pts, const std::vector<int>& idx, const SupportSurface& s,
                          const DetectorConfig& cfg, const DetectOptions& opt);

// ---- Known-bin mode (detector_known_bin.cpp) -----------------------------------------

// The bin floor (centre, x along the length) from two perpendicular walls in the wall
// band, or why not. X_WS: the sensor pose (the camera must look down into the bin).
ece::Result<SupportSurface> measureBinPose(const Points& pts, const Eigen::Isometry3d& X_WS, const DetectorConfig& cfg);
// The bin's four walls from its floor and the configured size.
std::vector<WallPlane> binWalls(const SupportSurface& floor, const KnownBinConfig& kb);
// Points inside the bin above its floor, clear of the walls.
Points pointsInBin(const Points& pts, const SupportSurface& floor, const DetectorConfig& cfg);

}  // namespace ece::perception::detail
