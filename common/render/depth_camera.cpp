#include "common/render/depth_camera.hpp"

#include <cmath>
#include <limits>
#include <random>

namespace ece::render {
namespace {

// A primitive in its own frame L; rays are transformed into L once per pixel.
struct Primitive {
  enum Kind { kBox, kSpheroid, kCylinder } kind;
  Eigen::Matrix3d R_LW;        // rotation world -> local
  Eigen::Vector3d p_L_origin;  // the camera centre in L (rays all start there)
  Eigen::Vector3d size;        // Box: half extents; Spheroid: semi-axes; Cylinder: (r, r, half h)
  Eigen::Vector3d bound_centre_W;
  double bound_radius;
};

Primitive make(Primitive::Kind kind, const Eigen::Isometry3d& X_WL, const Eigen::Vector3d& size,
               const Eigen::Vector3d& eye) {
  Primitive p;
  p.kind = kind;
  p.R_LW = X_WL.linear().transpose();
  p.p_L_origin = p.R_LW * (eye - X_WL.translation());
  p.size = size;
  p.bound_centre_W = X_WL.translation();
  p.bound_radius = size.norm();
  return p;
}

// Smallest t > eps of origin o + t d hitting the primitive, or +inf.
double intersect(const Primitive& p, const Eigen::Vector3d& d_W) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  constexpr double eps = 1e-9;
  const Eigen::Vector3d d = p.R_LW * d_W;
  const Eigen::Vector3d& o = p.p_L_origin;
  const Eigen::Vector3d& s = p.size;
  switch (p.kind) {
    case Primitive::kBox: {
      double t0 = -inf, t1 = inf;
      for (int k = 0; k < 3; ++k) {
        if (std::abs(d[k]) < 1e-15) {
          if (std::abs(o[k]) > s[k]) return inf;
          continue;
        }
        double a = (-s[k] - o[k]) / d[k], b = (s[k] - o[k]) / d[k];
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
        if (t0 > t1) return inf;
      }
      if (t0 > eps) return t0;
      return t1 > eps ? t1 : inf;
    }
    case Primitive::kSpheroid: {
      const Eigen::Vector3d os = o.cwiseQuotient(s), ds = d.cwiseQuotient(s);
      const double A = ds.squaredNorm(), B = 2 * os.dot(ds), C = os.squaredNorm() - 1;
      const double disc = B * B - 4 * A * C;
      if (disc < 0) return inf;
      const double q = std::sqrt(disc);
      const double ta = (-B - q) / (2 * A), tb = (-B + q) / (2 * A);
      if (ta > eps) return ta;
      return tb > eps ? tb : inf;
    }
    case Primitive::kCylinder: {
      double best = inf;
      const double r = s.x(), h = s.z();
      const double A = d.x() * d.x() + d.y() * d.y();
      if (A > 1e-15) {
        const double B = 2 * (o.x() * d.x() + o.y() * d.y()), C = o.x() * o.x() + o.y() * o.y() - r * r;
        const double disc = B * B - 4 * A * C;
        if (disc >= 0) {
          const double q = std::sqrt(disc);
          for (double t : {(-B - q) / (2 * A), (-B + q) / (2 * A)}) {
            if (t > eps && std::abs(o.z() + t * d.z()) <= h) {
              best = std::min(best, t);
              break;
            }
          }
        }
      }
      if (std::abs(d.z()) > 1e-15) {
        for (double zc : {-h, h}) {
          const double t = (zc - o.z()) / d.z();
          if (t > eps && t < best) {
            const double x = o.x() + t * d.x(), y = o.y() + t * d.y();
            if (x * x + y * y <= r * r) best = t;
          }
        }
      }
      return best;
    }
  }
  return inf;
}

std::vector<Primitive> compile(const Scene& scene, const Eigen::Vector3d& eye) {
  std::vector<Primitive> out;
  auto box = [&](const Eigen::Isometry3d& X_WL, const Eigen::Vector3d& half) {
    out.push_back(make(Primitive::kBox, X_WL, half, eye));
  };
  for (const Bin& b : scene.bins) {
    const double L = b.inner_length / 2, W = b.inner_width / 2, t = b.wall_thickness, h = b.wall_height;
    box(b.X_WB * Eigen::Translation3d(0, 0, -b.floor_thickness / 2), {L + t, W + t, b.floor_thickness / 2});
    box(b.X_WB * Eigen::Translation3d(L + t / 2, 0, h / 2), {t / 2, W + t, h / 2});
    box(b.X_WB * Eigen::Translation3d(-L - t / 2, 0, h / 2), {t / 2, W + t, h / 2});
    box(b.X_WB * Eigen::Translation3d(0, W + t / 2, h / 2), {L, t / 2, h / 2});
    box(b.X_WB * Eigen::Translation3d(0, -W - t / 2, h / 2), {L, t / 2, h / 2});
  }
  for (const Table& t : scene.tables)
    box(t.X_WT * Eigen::Translation3d(0, 0, -t.thickness / 2), {t.length / 2, t.width / 2, t.thickness / 2});
  for (const Wall& w : scene.walls)
    box(w.X_WW * Eigen::Translation3d(0, 0, w.height / 2), {w.length / 2, w.thickness / 2, w.height / 2});
  for (const Object& o : scene.objects) {
    const ObjectSpec& spec = objectSpec(o.type);
    const Eigen::Vector3d size(spec.radius_m, spec.radius_m, spec.half_height_m);
    const Primitive::Kind k = spec.shape == ObjectShape::kBox        ? Primitive::kBox
                              : spec.shape == ObjectShape::kCylinder ? Primitive::kCylinder
                                                                     : Primitive::kSpheroid;
    out.push_back(make(k, o.X_WO, size, eye));
  }
  return out;
}

}  // namespace

DepthImage renderDepth(const Camera& camera, const Scene& scene, const NoiseModel& noise, double max_range_m) {
  const Intrinsics& K = camera.intrinsics;
  DepthImage img;
  img.width = K.width;
  img.height = K.height;
  img.depth_m.assign(std::size_t(K.width) * K.height, std::numeric_limits<float>::quiet_NaN());
  const Eigen::Vector3d eye = camera.X_WC.translation();
  const Eigen::Matrix3d R_WC = camera.X_WC.linear();
  const std::vector<Primitive> prims = compile(scene, eye);
  std::mt19937_64 rng(noise.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (std::uint32_t v = 0; v < K.height; ++v) {
    for (std::uint32_t u = 0; u < K.width; ++u) {
      const Eigen::Vector3d ray_C((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);  // z = 1: t is depth
      const Eigen::Vector3d d_W = R_WC * ray_C;
      const double dn = d_W.norm();
      double t = std::numeric_limits<double>::infinity();
      if (scene.ground_z && d_W.z() < 0) t = (*scene.ground_z - eye.z()) / d_W.z();
      if (t <= 0) t = std::numeric_limits<double>::infinity();
      for (const Primitive& p : prims) {
        // Bounding-sphere rejection: cheap and removes most object tests.
        const Eigen::Vector3d oc = p.bound_centre_W - eye;
        const double along = oc.dot(d_W) / dn;
        if (along < -p.bound_radius) continue;
        if (oc.squaredNorm() - along * along > p.bound_radius * p.bound_radius) continue;
        if (along - p.bound_radius > t * dn) continue;
        t = std::min(t, intersect(p, d_W));
      }
      // Draw the random numbers for every pixel so that one pixel's outcome does not
      // shift the noise of all later pixels (stable images under small scene edits).
      const double g = gauss(rng), drop = uni(rng);
      if (!std::isfinite(t) || t * dn > max_range_m) continue;
      if (drop < noise.dropout) continue;
      const double z = t + g * (noise.sigma_m + noise.sigma_quadratic * t * t);
      if (z > 0) img.depth_m[std::size_t(v) * K.width + u] = float(z);
    }
  }
  return img;
}

ece::PointCloud toPointCloud(const DepthImage& depth, const Camera& camera, std::int64_t stamp_ns) {
  const Intrinsics& K = camera.intrinsics;
  ece::PointCloud c;
  c.width = depth.width;
  c.height = depth.height;
  c.frame_id = camera.frame_id;
  c.stamp_ns = stamp_ns;
  c.points.resize(depth.depth_m.size());
  for (std::uint32_t v = 0; v < depth.height; ++v)
    for (std::uint32_t u = 0; u < depth.width; ++u) {
      const float z = depth.at(u, v);  // NaN propagates: invalid stays invalid
      c.points[std::size_t(v) * depth.width + u] =
          Eigen::Vector3f(float((u - K.cx) / K.fx) * z, float((v - K.cy) / K.fy) * z, z);
    }
  return c;
}

ece::PointCloud renderCloud(const Scene& scene) {
  return toPointCloud(renderDepth(scene.camera, scene, scene.noise), scene.camera);
}

}  // namespace ece::render
