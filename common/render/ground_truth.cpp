#include "common/render/ground_truth.hpp"

#include <cmath>
#include <map>

namespace ece::render {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool inside(const Eigen::Isometry3d& X_WS, double half_l, double half_w, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p = X_WS.inverse() * p_W;
  return std::abs(p.x()) <= half_l && std::abs(p.y()) <= half_w && p.z() > -0.01;
}

double topZ(const Object& o) {
  const ObjectSpec& s = objectSpec(o.type);
  const Eigen::Matrix3d& R = o.X_WO.linear();
  const double c = o.X_WO.translation().z();
  switch (s.shape) {
    case ObjectShape::kSpheroid: {
      const Eigen::Vector3d a(s.radius_m, s.radius_m, s.half_height_m);
      return c + R.row(2).transpose().cwiseProduct(a).norm();
    }
    case ObjectShape::kBox:
      return c + std::abs(R(2, 0)) * s.radius_m + std::abs(R(2, 1)) * s.radius_m + std::abs(R(2, 2)) * s.half_height_m;
    case ObjectShape::kCylinder: {
      const double az = std::abs(R(2, 2));
      return c + az * s.half_height_m + std::sqrt(std::max(0.0, 1 - az * az)) * s.radius_m;
    }
  }
  return c;
}

void footprint(const Object& o, std::vector<Eigen::Vector2d>& out) {
  const ObjectSpec& s = objectSpec(o.type);
  auto add = [&](const Eigen::Vector3d& p_L) { out.push_back((o.X_WO * p_L).head<2>()); };
  switch (s.shape) {
    case ObjectShape::kSpheroid:  // the outline seen from above: the equator (upright spheroid)
      for (int i = 0; i < 64; ++i)
        add({s.radius_m * std::cos(2 * kPi * i / 64), s.radius_m * std::sin(2 * kPi * i / 64), 0});
      break;
    case ObjectShape::kCylinder:
      for (double z : {-s.half_height_m, s.half_height_m})
        for (int i = 0; i < 48; ++i)
          add({s.radius_m * std::cos(2 * kPi * i / 48), s.radius_m * std::sin(2 * kPi * i / 48), z});
      break;
    case ObjectShape::kBox:
      for (int i = 0; i < 8; ++i)
        add({(i & 1 ? 1 : -1) * s.radius_m, (i & 2 ? 1 : -1) * s.radius_m, (i & 4 ? 1 : -1) * s.half_height_m});
      break;
  }
}

}  // namespace

GroundTruth groundTruth(const Scene& scene) {
  GroundTruth gt;
  const Eigen::Vector3d probe = scene.objects.empty() ? Eigen::Vector3d(Eigen::Vector3d::Constant(std::nan("")))
                                                      : Eigen::Vector3d(scene.objects.front().X_WO.translation());
  const Bin* bin = nullptr;
  const Table* table = nullptr;
  for (const Bin& b : scene.bins)
    if (!bin && inside(b.X_WB, b.inner_length / 2, b.inner_width / 2, probe)) bin = &b;
  for (const Table& t : scene.tables)
    if (!bin && !table && inside(t.X_WT, t.length / 2, t.width / 2, probe)) table = &t;
  if (!bin && !table && !scene.bins.empty()) bin = &scene.bins.front();
  if (!bin && !table && !scene.tables.empty()) table = &scene.tables.front();

  if (bin) {
    const Bin& b = *bin;
    gt.support = {"bin:" + b.name, b.X_WB, {b.inner_length, b.inner_width}};
    const double L = b.inner_length / 2, W = b.inner_width / 2, h = b.wall_height;
    // +x, -x, +y, -y inner faces, inward normals.
    const Eigen::Vector3d c[4] = {{L, 0, h / 2}, {-L, 0, h / 2}, {0, W, h / 2}, {0, -W, h / 2}};
    const Eigen::Vector3d n[4] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}};
    const char* names[4] = {"+x", "-x", "+y", "-y"};
    for (int k = 0; k < 4; ++k) {
      WallTruth w;
      w.name = b.name + names[k];
      w.inward_normal = b.X_WB.linear() * n[k];
      w.face_centre = b.X_WB * c[k];
      w.offset = w.inward_normal.dot(w.face_centre);
      w.length = k < 2 ? b.inner_width : b.inner_length;
      w.height = h;
      gt.walls.push_back(w);
    }
    for (int a = 0; a < 2; ++a)
      for (int bb = 2; bb < 4; ++bb)
        gt.corners.push_back({b.X_WB * Eigen::Vector3d(a == 0 ? L : -L, bb == 2 ? W : -W, 0), 90.0, a, bb});
  } else if (table) {
    const Table& t = *table;
    gt.support = {"table:" + t.name, t.X_WT, {t.length, t.width}};
    const double L = t.length / 2, W = t.width / 2, top = t.X_WT.translation().z();
    const Eigen::Vector3d mid[4] = {{L, 0, 0}, {-L, 0, 0}, {0, W, 0}, {0, -W, 0}};
    const Eigen::Vector3d out[4] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
    int wall_of_side[4] = {-1, -1, -1, -1};
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d n_W = t.X_WT.linear() * out[k];
      const Eigen::Vector3d m_W = t.X_WT * mid[k];
      for (const Wall& w : scene.walls) {
        const Eigen::Vector3d y_W = w.X_WW.linear().col(1);
        if (std::abs(y_W.dot(n_W)) < std::cos(5 * kPi / 180)) continue;
        const double wall_top = w.X_WW.translation().z() + w.height;
        if (wall_top < top + 0.05) continue;
        // The wall face towards the table.
        const double centre_dist = n_W.dot(w.X_WW.translation() - m_W);
        const double face_dist = centre_dist - w.thickness / 2;
        if (face_dist < -0.005 || face_dist > 0.03) continue;
        WallTruth wt;
        wt.name = w.name;
        wt.inward_normal = -n_W;
        const Eigen::Vector3d face = w.X_WW.translation() - n_W * (w.thickness / 2);
        wt.offset = wt.inward_normal.dot(face);
        wt.face_centre = face;
        wt.face_centre.z() = (top + wall_top) / 2;
        wt.length = w.length;
        wt.height = wall_top - top;
        wall_of_side[k] = int(gt.walls.size());
        gt.walls.push_back(wt);
        break;
      }
      if (wall_of_side[k] < 0) {
        const Eigen::Vector3d along = k < 2 ? Eigen::Vector3d(0, W, 0) : Eigen::Vector3d(L, 0, 0);
        gt.edges.push_back({t.X_WT * (mid[k] - along), t.X_WT * (mid[k] + along), n_W});
      }
    }
    for (int a = 0; a < 2; ++a)
      for (int bb = 2; bb < 4; ++bb)
        if (wall_of_side[a] >= 0 && wall_of_side[bb] >= 0)
          gt.corners.push_back({t.X_WT * Eigen::Vector3d(a == 0 ? L : -L, bb == 2 ? W : -W, 0), 90.0, wall_of_side[a],
                                wall_of_side[bb]});
  } else {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation().z() = scene.ground_z.value_or(0.0);
    gt.support = {"ground", X, {0, 0}};
  }

  std::map<std::string, std::size_t> by_name;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    const std::string name = o.pile.empty() ? "object_" + std::to_string(i) : o.pile;
    auto it = by_name.find(name);
    if (it == by_name.end()) {
      PileTruth p;
      p.name = name;
      p.type = o.type;
      p.bottom_z = gt.support.height();
      p.top_z = -1e9;
      it = by_name.emplace(name, gt.piles.size()).first;
      gt.piles.push_back(p);
    }
    PileTruth& p = gt.piles[it->second];
    ++p.count;
    p.top_z = std::max(p.top_z, topZ(o));
    footprint(o, p.footprint_xy);
  }
  return gt;
}

}  // namespace ece::render
