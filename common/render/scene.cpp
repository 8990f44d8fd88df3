#include "common/render/scene.hpp"

#include "common/core/file.hpp"
#include "common/core/pose.hpp"
#include "common/core/yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

namespace ece::render {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

// ---- camera helpers ------------------------------------------------------------------

Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(up);
  // Looking along `up` (straight down for up = +z) leaves the roll free: pick image "up"
  // = world +y so that the image is not mirrored arbitrarily.
  if (x.norm() < 1e-6) x = z.cross(Eigen::Vector3d::UnitY());
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  X.translation() = eye;
  return X;
}

// ---- YAML ------------------------------------------------------------------------

namespace {

[[noreturn]] void bad(const std::string& where, const std::string& what) { ece::yaml::fail(where, what); }

double num(const YAML::Node& n, const std::string& where) { return ece::yaml::number(n, where); }

double numOr(const YAML::Node& parent, const char* key, double def, const std::string& where, bool positive = false) {
  const YAML::Node n = parent[key];
  if (!n) return def;
  const double v = num(n, where + "." + key);
  if (positive && !(v > 0)) bad(where + "." + key, "must be > 0");
  return v;
}

Eigen::VectorXd vec(const YAML::Node& n, int size, const std::string& where) {
  return ece::yaml::vector(n, where, size);
}

Eigen::Isometry3d pose(const YAML::Node& n, const std::string& where) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (!n) return X;
  if (!n.IsMap()) bad(where, "expected a map {xyz, rpy_deg | yaw_deg}");
  if (n["xyz"]) X.translation() = vec(n["xyz"], 3, where + ".xyz");
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  if (n["rpy_deg"]) rpy = vec(n["rpy_deg"], 3, where + ".rpy_deg");
  if (n["yaw_deg"]) rpy.z() = num(n["yaw_deg"], where + ".yaw_deg");
  rpy *= kPi / 180.0;
  X.linear() = rotationFromRpy(rpy);
  return X;
}

void emitPose(YAML::Emitter& out, const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.linear();
  // ZYX Euler, matching pose() above.
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  out << YAML::Key << "pose" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "xyz" << YAML::Value << YAML::Flow << YAML::BeginSeq << X.translation().x() << X.translation().y()
      << X.translation().z() << YAML::EndSeq;
  out << YAML::Key << "rpy_deg" << YAML::Value << YAML::Flow << YAML::BeginSeq << roll * 180 / kPi << pitch * 180 / kPi
      << yaw * 180 / kPi << YAML::EndSeq;
  out << YAML::EndMap;
}

template <typename F>
void forEach(const YAML::Node& root, const char* key, F f) {
  const YAML::Node n = root[key];
  if (!n) return;
  if (!n.IsSequence()) bad(key, "expected a sequence");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string where = std::string(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) bad(where, "expected a map");
    f(n[i], where, i);
  }
}

std::string str(const YAML::Node& n, const char* key, const std::string& def) {
  return n[key] ? n[key].as<std::string>() : def;
}

}  // namespace

namespace {

Scene sceneFromYaml(const std::string& yaml_text) {
  const YAML::Node root = ece::yaml::load(yaml_text, "scene YAML");
  if (!root.IsMap()) bad("scene", "expected a YAML map at the top level");
  Scene s;
  if (const YAML::Node c = root["camera"]) {
    Intrinsics& k = s.camera.intrinsics;
    k.width = std::uint32_t(numOr(c, "width", k.width, "camera", true));
    k.height = std::uint32_t(numOr(c, "height", k.height, "camera", true));
    k.fx = numOr(c, "fx", k.fx, "camera", true);
    k.fy = numOr(c, "fy", k.fy, "camera", true);
    k.cx = numOr(c, "cx", (k.width - 1) / 2.0, "camera");
    k.cy = numOr(c, "cy", (k.height - 1) / 2.0, "camera");
    if (k.width > 10000 || k.height > 10000) bad("camera.width/height", "larger than 10000 pixels");
    s.camera.frame_id = str(c, "frame_id", s.camera.frame_id);
    if (c["look_at"]) {
      const YAML::Node la = c["look_at"];
      const Eigen::Vector3d up =
          la["up"] ? Eigen::Vector3d(vec(la["up"], 3, "camera.look_at.up")) : Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d eye = vec(la["eye"], 3, "camera.look_at.eye");
      const Eigen::Vector3d target = vec(la["target"], 3, "camera.look_at.target");
      if ((eye - target).norm() < 1e-6) bad("camera.look_at", "eye == target");
      s.camera.X_WC = lookAt(eye, target, up);
    } else {
      s.camera.X_WC = pose(c["pose"], "camera.pose");
    }
  }
  if (const YAML::Node n = root["noise"]) {
    s.noise.sigma_m = numOr(n, "sigma_m", 0, "noise");
    s.noise.sigma_quadratic = numOr(n, "sigma_quadratic", 0, "noise");
    s.noise.dropout = numOr(n, "dropout", 0, "noise");
    if (s.noise.sigma_m < 0 || s.noise.sigma_quadratic < 0) bad("noise", "sigmas must be >= 0");
    if (s.noise.dropout < 0 || s.noise.dropout > 1) bad("noise.dropout", "must be in [0, 1]");
    s.noise.seed = std::uint64_t(numOr(n, "seed", 1, "noise"));
  }
  if (root["ground_z"]) s.ground_z = num(root["ground_z"], "ground_z");
  forEach(root, "bins", [&](const YAML::Node& n, const std::string& w, std::size_t i) {
    Bin b;
    b.name = str(n, "name", "bin_" + std::to_string(i));
    b.X_WB = pose(n["pose"], w + ".pose");
    if (n["inner_size"]) {
      const Eigen::VectorXd v = vec(n["inner_size"], 2, w + ".inner_size");
      b.inner_length = v[0];
      b.inner_width = v[1];
      if (!(v[0] > 0 && v[1] > 0)) bad(w + ".inner_size", "must be > 0");
    }
    b.wall_height = numOr(n, "wall_height", b.wall_height, w, true);
    b.wall_thickness = numOr(n, "wall_thickness", b.wall_thickness, w, true);
    b.floor_thickness = numOr(n, "floor_thickness", b.floor_thickness, w, true);
    s.bins.push_back(b);
  });
  forEach(root, "tables", [&](const YAML::Node& n, const std::string& w, std::size_t i) {
    Table t;
    t.name = str(n, "name", "table_" + std::to_string(i));
    t.X_WT = pose(n["pose"], w + ".pose");
    if (n["size"]) {
      const Eigen::VectorXd v = vec(n["size"], 2, w + ".size");
      if (!(v[0] > 0 && v[1] > 0)) bad(w + ".size", "must be > 0");
      t.length = v[0];
      t.width = v[1];
    }
    t.thickness = numOr(n, "thickness", t.thickness, w, true);
    s.tables.push_back(t);
  });
  forEach(root, "walls", [&](const YAML::Node& n, const std::string& w, std::size_t i) {
    Wall x;
    x.name = str(n, "name", "wall_" + std::to_string(i));
    x.X_WW = pose(n["pose"], w + ".pose");
    if (n["size"]) {
      const Eigen::VectorXd v = vec(n["size"], 2, w + ".size");
      if (!(v[0] > 0 && v[1] > 0)) bad(w + ".size", "must be > 0");
      x.length = v[0];
      x.height = v[1];
    }
    x.thickness = numOr(n, "thickness", x.thickness, w, true);
    s.walls.push_back(x);
  });
  forEach(root, "objects", [&](const YAML::Node& n, const std::string& w, std::size_t) {
    Object o;
    const std::string type = str(n, "type", "");
    const auto t = objectTypeFromString(type);
    if (!t) bad(w + ".type", "'" + type + "' is not one of " + objectTypeNames());
    o.type = *t;
    o.X_WO = pose(n["pose"], w + ".pose");
    o.pile = str(n, "pile", "");
    s.objects.push_back(o);
  });
  return s;
}

}  // namespace

Result<Scene> parseScene(const std::string& yaml_text) {
  try {
    return Result<Scene>::ok(sceneFromYaml(yaml_text));
  } catch (const Error& e) {
    return Result<Scene>::fail(e.what());
  }
}

Result<Scene> loadSceneFile(const std::string& path) {
  auto text = readFile(path);
  if (!text) return Result<Scene>::fail("cannot open scene file: " + text.error());
  auto s = parseScene(*text);
  if (!s) return Result<Scene>::fail(path + ": " + s.error());
  return s;
}

std::string toYaml(const Scene& s) {
  YAML::Emitter out;
  out.SetDoublePrecision(9);
  out << YAML::BeginMap;
  const Intrinsics& k = s.camera.intrinsics;
  out << YAML::Key << "camera" << YAML::Value << YAML::BeginMap << YAML::Key << "width" << YAML::Value << k.width
      << YAML::Key << "height" << YAML::Value << k.height << YAML::Key << "fx" << YAML::Value << k.fx << YAML::Key
      << "fy" << YAML::Value << k.fy << YAML::Key << "cx" << YAML::Value << k.cx << YAML::Key << "cy" << YAML::Value
      << k.cy << YAML::Key << "frame_id" << YAML::Value << s.camera.frame_id;
  emitPose(out, s.camera.X_WC);
  out << YAML::EndMap;
  out << YAML::Key << "noise" << YAML::Value << YAML::BeginMap << YAML::Key << "sigma_m" << YAML::Value
      << s.noise.sigma_m << YAML::Key << "sigma_quadratic" << YAML::Value << s.noise.sigma_quadratic << YAML::Key
      << "dropout" << YAML::Value << s.noise.dropout << YAML::Key << "seed" << YAML::Value << s.noise.seed
      << YAML::EndMap;
  if (s.ground_z) out << YAML::Key << "ground_z" << YAML::Value << *s.ground_z;
  out << YAML::Key << "bins" << YAML::Value << YAML::BeginSeq;
  for (const Bin& b : s.bins) {
    out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << b.name;
    emitPose(out, b.X_WB);
    out << YAML::Key << "inner_size" << YAML::Value << YAML::Flow << YAML::BeginSeq << b.inner_length << b.inner_width
        << YAML::EndSeq << YAML::Key << "wall_height" << YAML::Value << b.wall_height << YAML::Key << "wall_thickness"
        << YAML::Value << b.wall_thickness << YAML::Key << "floor_thickness" << YAML::Value << b.floor_thickness
        << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::Key << "tables" << YAML::Value << YAML::BeginSeq;
  for (const Table& t : s.tables) {
    out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << t.name;
    emitPose(out, t.X_WT);
    out << YAML::Key << "size" << YAML::Value << YAML::Flow << YAML::BeginSeq << t.length << t.width << YAML::EndSeq
        << YAML::Key << "thickness" << YAML::Value << t.thickness << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::Key << "walls" << YAML::Value << YAML::BeginSeq;
  for (const Wall& w : s.walls) {
    out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << w.name;
    emitPose(out, w.X_WW);
    out << YAML::Key << "size" << YAML::Value << YAML::Flow << YAML::BeginSeq << w.length << w.height << YAML::EndSeq
        << YAML::Key << "thickness" << YAML::Value << w.thickness << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::Key << "objects" << YAML::Value << YAML::BeginSeq;
  for (const Object& o : s.objects) {
    out << YAML::BeginMap << YAML::Key << "type" << YAML::Value << objectSpec(o.type).name;
    emitPose(out, o.X_WO);
    if (!o.pile.empty()) out << YAML::Key << "pile" << YAML::Value << o.pile;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return out.c_str();
}

// ---- random scenes ----------------------------------------------------------------

namespace {

Eigen::Isometry3d planar(double x, double y, double z, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

// `count` object centres (support-frame xy) packed around the origin: the nearest points of a
// hexagonal lattice (square for cubes so that faces meet), 2 mm apart.
std::vector<Eigen::Vector2d> packedFootprint(const ObjectSpec& spec, int count) {
  const double pitch = 2.0 * spec.radius_m + 0.002;
  std::vector<Eigen::Vector2d> lattice;
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j) {
      if (spec.shape == ObjectShape::kBox)
        lattice.emplace_back(i * pitch, j * pitch);
      else
        lattice.emplace_back((i + 0.5 * (j & 1)) * pitch, j * pitch * std::sqrt(3.0) / 2.0);
    }
  std::sort(lattice.begin(), lattice.end(), [](const auto& a, const auto& b) {
    return a.squaredNorm() < b.squaredNorm() ||
           (a.squaredNorm() == b.squaredNorm() && (a.x() < b.x() || (a.x() == b.x() && a.y() < b.y())));
  });
  lattice.resize(std::size_t(count));
  return lattice;
}

}  // namespace

Scene randomScene(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto U = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  auto I = [&](int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); };
  Scene s;
  s.ground_z = 0.0;
  s.noise.sigma_m = U(0.0003, 0.0015);
  s.noise.sigma_quadratic = U(0.0, 0.0015);
  s.noise.dropout = U(0.0, 0.05);
  s.noise.seed = seed * 7919 + 1;
  const double yaw = U(-kPi, kPi);
  const Eigen::Vector2d centre(U(-0.1, 0.1), U(-0.1, 0.1));
  Eigen::Isometry3d X_WS;  // support frame: centre of the support rectangle
  double half_l = 0, half_w = 0;
  // Sides with a vertical wall: +x, -x, +y, -y of the support frame.
  bool walled[4] = {false, false, false, false};
  double cam_height = 0;
  if (I(0, 9) < 6) {
    Bin b;
    b.name = "bin";
    b.inner_length = U(0.55, 0.70);
    b.inner_width = U(0.38, 0.50);
    b.wall_height = U(0.12, 0.20);
    b.X_WB = planar(centre.x(), centre.y(), b.floor_thickness, yaw);
    s.bins.push_back(b);
    X_WS = b.X_WB;
    half_l = b.inner_length / 2;
    half_w = b.inner_width / 2;
    for (bool& w : walled) w = true;
    cam_height = U(1.1, 1.3);
  } else {
    Table t;
    t.name = "table";
    t.length = U(0.6, 0.8);
    t.width = U(0.45, 0.6);
    t.X_WT = planar(centre.x(), centre.y(), 0.72, yaw);
    s.tables.push_back(t);
    X_WS = t.X_WT;
    half_l = t.length / 2;
    half_w = t.width / 2;
    if (I(0, 1) == 1) {  // a wall behind the +y side, standing on the ground
      Wall w;
      w.name = "back_wall";
      w.length = t.length + 0.3;
      w.height = 1.1;
      w.thickness = 0.02;
      const Eigen::Vector3d p = X_WS * Eigen::Vector3d(0, half_w + w.thickness / 2, 0);
      w.X_WW = planar(p.x(), p.y(), 0.0, yaw);
      s.walls.push_back(w);
      walled[2] = true;
    }
    cam_height = U(1.3, 1.5);
  }
  const ObjectType type = static_cast<ObjectType>(I(0, 4));
  const ObjectSpec& spec = objectSpec(type);
  const int n_clusters = I(1, 2);
  std::vector<Eigen::Vector2d> placed;  // cluster centres, support frame
  for (int c = 0; c < n_clusters; ++c) {
    const int count = I(0, 2) == 0 ? 1 : I(3, 7);
    const std::vector<Eigen::Vector2d> fp = packedFootprint(spec, count);
    double rx = 0, ry = 0;  // cluster half extents around its centre (lattice unrotated)
    for (const auto& p : fp) {
      rx = std::max(rx, std::abs(p.x()) + spec.radius_m);
      ry = std::max(ry, std::abs(p.y()) + spec.radius_m);
    }
    Eigen::Vector2d at;
    bool ok = false;
    for (int attempt = 0; attempt < 20 && !ok; ++attempt) {
      const int mode = I(0, 2);  // 0: free, 1: against a wall, 2: in a corner
      const double gap = 0.004;
      at = Eigen::Vector2d(U(-0.05, 0.05), U(-0.05, 0.05));
      if (mode >= 1) {
        std::vector<int> sides;
        for (int k = 0; k < 4; ++k)
          if (walled[k]) sides.push_back(k);
        if (sides.empty()) continue;
        const int side = sides[std::size_t(I(0, int(sides.size()) - 1))];
        const double sx = half_l - rx - gap, sy = half_w - ry - gap;
        if (side == 0) at.x() = sx;
        if (side == 1) at.x() = -sx;
        if (side == 2) at.y() = sy;
        if (side == 3) at.y() = -sy;
        if (mode == 2) {  // slide along the wall into a walled corner
          if (side <= 1 && (walled[2] || walled[3])) at.y() = walled[2] ? sy : -sy;
          if (side >= 2 && (walled[0] || walled[1])) at.x() = walled[0] ? sx : -sx;
        }
      }
      if (std::abs(at.x()) + rx > half_l - 0.002 || std::abs(at.y()) + ry > half_w - 0.002) continue;
      ok = true;
      for (const auto& q : placed)
        if ((q - at).norm() < 0.12 + 2 * std::max(rx, ry)) ok = false;
    }
    if (!ok) continue;
    placed.push_back(at);
    const std::string pile = count > 1 ? "pile_" + std::to_string(c) : "";
    for (const auto& p : fp) {
      Object o;
      o.type = type;
      o.pile = pile;
      const Eigen::Vector3d local(at.x() + p.x(), at.y() + p.y(), spec.half_height_m);
      o.X_WO = X_WS * Eigen::Translation3d(local);
      o.X_WO.translation() += Eigen::Vector3d(0, 0, 0.0005);  // resting, not intersecting
      s.objects.push_back(o);
    }
  }
  // Camera above the support centre, tilted by a random horizontal offset.
  const Eigen::Vector3d target = X_WS.translation();
  const double r = U(0.0, 0.1), phi = U(-kPi, kPi);
  const Eigen::Vector3d eye = target + Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), cam_height);
  s.camera.X_WC = lookAt(eye, target);
  return s;
}

Scene defaultBinScene() {
  Scene s;
  s.ground_z = 0.0;
  s.noise = {0.0008, 0.0012, 0.01, 7};
  Bin b;
  b.name = "bin";
  b.X_WB = planar(0, 0, b.floor_thickness, 0);
  s.bins.push_back(b);
  const ObjectSpec& spec = objectSpec(ObjectType::kTennisBall);
  const std::vector<Eigen::Vector2d> fp = packedFootprint(spec, 7);
  double rx = 0, ry = 0;
  for (const auto& p : fp) {
    rx = std::max(rx, std::abs(p.x()) + spec.radius_m);
    ry = std::max(ry, std::abs(p.y()) + spec.radius_m);
  }
  // In the (-x, -y) corner, 4 mm from both walls.
  const Eigen::Vector2d at(-b.inner_length / 2 + 0.004 + rx, -b.inner_width / 2 + 0.004 + ry);
  for (const auto& p : fp) {
    Object o;
    o.type = ObjectType::kTennisBall;
    o.pile = "pile";
    o.X_WO = planar(at.x() + p.x(), at.y() + p.y(), b.floor_thickness + spec.half_height_m + 0.0005, 0);
    s.objects.push_back(o);
  }
  s.camera.X_WC = lookAt(Eigen::Vector3d(0.05, -0.08, 1.15), Eigen::Vector3d(0, 0, 0.0));
  return s;
}

}  // namespace ece::render
