#include "services/simulator/sim_scene.hpp"

#include "common/core/yaml.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>

namespace ece::simulator {

namespace {

constexpr double kPi = 3.14159265358979323846;
const char* kWallSides[4] = {"+x", "-x", "+y", "-y"};
const std::vector<std::string> kRenderKeys = {"camera", "noise", "ground_z", "bins", "tables", "walls", "objects"};
const std::vector<std::string> kOwnKeys = {"file", "bin_tilt_deg", "bin_tilt_toward", "seed", "piles", "tote"};

int wallIndex(const YAML::Node& n, const std::string& where) {
  const std::string s = yaml::text(n, where);
  for (int k = 0; k < 4; ++k)
    if (s == kWallSides[k]) return k;
  yaml::fail(where, "expected one of +x, -x, +y, -y, got '" + s + "'");
}

PileSpec parsePile(const YAML::Node& n, const std::string& where) {
  if (!n.IsMap()) yaml::fail(where, "expected a map {type, count, at, side}");
  yaml::onlyKeys(n, where, {"type", "count", "at", "side"});
  PileSpec p;
  const std::string type = yaml::text(yaml::required(n, where, "type"), yaml::child(where, "type"));
  const auto t = objectTypeFromString(type);
  if (!t)
    yaml::fail(yaml::child(where, "type"), "unknown object type '" + type + "' (known: " + objectTypeNames() + ")");
  p.type = *t;
  const long count = yaml::integer(yaml::required(n, where, "count"), yaml::child(where, "count"));
  if (count < 1 || count > 500) yaml::fail(yaml::child(where, "count"), "must be in [1, 500]");
  p.count = static_cast<int>(count);
  yaml::read(n, where, "at", &p.at);
  const std::string side_where = yaml::child(where, "side");
  if (p.at == "wall") {
    p.wall_a = n["side"] ? wallIndex(n["side"], side_where) : 1;
  } else if (p.at == "corner") {
    if (n["side"]) {
      if (!n["side"].IsSequence() || n["side"].size() != 2) yaml::fail(side_where, "expected two walls, e.g. [-x, -y]");
      p.wall_a = wallIndex(n["side"][0], yaml::item(side_where, 0));
      p.wall_b = wallIndex(n["side"][1], yaml::item(side_where, 1));
      if (p.wall_a / 2 == p.wall_b / 2) yaml::fail(side_where, "the two walls of a corner must be adjacent");
      if (p.wall_a > p.wall_b) std::swap(p.wall_a, p.wall_b);
    }
  } else if (p.at != "centre") {
    yaml::fail(yaml::child(where, "at"), "expected wall, corner or centre, got '" + p.at + "'");
  }
  return p;
}

}  // namespace

const char* toString(DropOutcome o) {
  switch (o) {
    case DropOutcome::kReturned: return "returned";
    case DropOutcome::kDelivered: return "delivered";
    case DropOutcome::kLost: return "lost";
  }
  return "?";
}

Result<SceneSpec> parseSceneSpec(const YAML::Node& node, const std::string& base_dir, const std::string& where) {
  using R = Result<SceneSpec>;
  try {
    SceneSpec spec;
    if (!node) {
      spec.base = render::defaultBinScene();
      return R::ok(spec);
    }
    if (!node.IsMap()) yaml::fail(where, "expected a map");
    YAML::Node render_node(YAML::NodeType::Map);
    std::string file;
    if (yaml::read(node, where, "file", &file) && !file.empty()) {
      std::filesystem::path path(file);
      if (path.is_relative()) path = std::filesystem::path(base_dir) / path;
      try {
        render_node = yaml::loadFile(path.string());
      } catch (const Error& e) {
        yaml::fail(yaml::child(where, "file"), e.what());
      }
    }
    std::vector<std::string> known(kRenderKeys.begin(), kRenderKeys.end());
    known.insert(known.end(), kOwnKeys.begin(), kOwnKeys.end());
    yaml::onlyKeys(node, where, known);
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      if (std::find(kRenderKeys.begin(), kRenderKeys.end(), key) != kRenderKeys.end()) render_node[key] = kv.second;
    }
    auto base = render::parseScene(YAML::Dump(render_node));
    if (!base) yaml::fail(where, base.error());
    spec.base = std::move(*base);
    yaml::read(node, where, "bin_tilt_deg", &spec.bin_tilt_deg);
    if (!(std::abs(spec.bin_tilt_deg) <= 30)) yaml::fail(yaml::child(where, "bin_tilt_deg"), "must be in [-30, 30]");
    if (node["bin_tilt_toward"])
      spec.bin_tilt_toward = wallIndex(node["bin_tilt_toward"], yaml::child(where, "bin_tilt_toward"));
    if (node["seed"]) spec.seed = static_cast<std::uint64_t>(yaml::integer(node["seed"], yaml::child(where, "seed")));
    if (const YAML::Node piles = node["piles"]) {
      const std::string pw = yaml::child(where, "piles");
      if (!piles.IsSequence()) yaml::fail(pw, "expected a list");
      for (std::size_t i = 0; i < piles.size(); ++i) spec.piles.push_back(parsePile(piles[i], yaml::item(pw, i)));
      if (!spec.piles.empty() && spec.base.bins.empty()) yaml::fail(pw, "piles need a bin (scene.bins is empty)");
    }
    if (const YAML::Node tote = node["tote"]) {
      const std::string tw = yaml::child(where, "tote");
      if (!tote.IsMap()) yaml::fail(tw, "expected a map {xyz, size}");
      Tote t;
      t.centre_W = yaml::vector3(yaml::required(tote, tw, "xyz"), yaml::child(tw, "xyz"));
      t.size = yaml::vector3(yaml::required(tote, tw, "size"), yaml::child(tw, "size"));
      if (!(t.size.minCoeff() > 0)) yaml::fail(yaml::child(tw, "size"), "must be positive");
      spec.tote = t;
    }
    return R::ok(std::move(spec));
  } catch (const Error& e) {
    return R::fail(e.what());
  }
}

Result<SimScene> SimScene::create(const SceneSpec& spec) {
  SimScene s;
  s.scene_ = spec.base;
  s.tote_ = spec.tote;
  s.rng_.seed(spec.seed);
  if (!s.scene_.bins.empty() && spec.bin_tilt_deg != 0) {
    render::Bin& b = s.scene_.bins.front();
    const double a = spec.bin_tilt_deg * kPi / 180.0;
    const int k = spec.bin_tilt_toward;
    // The low wall's end goes down: about y for the x walls, about x for the y walls.
    const Eigen::AngleAxisd R = k < 2 ? Eigen::AngleAxisd(k == 0 ? a : -a, Eigen::Vector3d::UnitY())
                                      : Eigen::AngleAxisd(k == 2 ? -a : a, Eigen::Vector3d::UnitX());
    const double half = (k < 2 ? b.inner_length / 2 + b.wall_thickness : b.inner_width / 2 + b.wall_thickness);
    b.X_WB = b.X_WB * R;
    // Lifted so that the low end stays where the floor was.
    b.X_WB.translation().z() += half * std::sin(std::abs(a)) + b.floor_thickness * (1 - std::cos(a));
    s.tilt_toward_ = k;
  }
  // Obstacles: the bins as the renderer draws them, tables, walls, the ground.
  auto box = [&](const std::string& name, const Eigen::Isometry3d& X, const Eigen::Vector3d& size, bool wall) {
    robot::Obstacle o;
    o.name = name;
    o.kind = robot::Obstacle::Kind::kBox;
    o.X_WO = X;
    o.size = size;
    s.env_.obstacles.push_back(o);
    s.wall_obstacle_.push_back(wall);
  };
  for (const render::Bin& b : s.scene_.bins) {
    const double L = b.inner_length / 2, W = b.inner_width / 2, t = b.wall_thickness, h = b.wall_height;
    box(b.name + "_floor", b.X_WB * Eigen::Translation3d(0, 0, -b.floor_thickness / 2),
        {2 * (L + t), 2 * (W + t), b.floor_thickness}, false);
    box(b.name + "_wall_0", b.X_WB * Eigen::Translation3d(L + t / 2, 0, h / 2), {t, 2 * (W + t), h}, true);
    box(b.name + "_wall_1", b.X_WB * Eigen::Translation3d(-L - t / 2, 0, h / 2), {t, 2 * (W + t), h}, true);
    box(b.name + "_wall_2", b.X_WB * Eigen::Translation3d(0, W + t / 2, h / 2), {2 * L, t, h}, true);
    box(b.name + "_wall_3", b.X_WB * Eigen::Translation3d(0, -W - t / 2, h / 2), {2 * L, t, h}, true);
  }
  for (const render::Table& t : s.scene_.tables)
    box(t.name, t.X_WT * Eigen::Translation3d(0, 0, -t.thickness / 2), {t.length, t.width, t.thickness}, false);
  for (const render::Wall& w : s.scene_.walls)
    box(w.name, w.X_WW * Eigen::Translation3d(0, 0, w.height / 2), {w.length, w.thickness, w.height}, true);
  if (s.scene_.ground_z) {
    robot::Obstacle g;
    g.name = "ground";
    g.kind = robot::Obstacle::Kind::kPlane;
    g.X_WO = Eigen::Isometry3d(Eigen::Translation3d(0, 0, *s.scene_.ground_z));
    g.size = Eigen::Vector3d(20, 20, 1);
    s.env_.obstacles.push_back(g);
    s.wall_obstacle_.push_back(false);
  }
  // Piles in the first bin, each packed from its anchor outwards.
  for (std::size_t i = 0; i < spec.piles.size(); ++i) {
    const PileSpec& p = spec.piles[i];
    const render::Bin& b = s.scene_.bins.front();
    const double r = objectSpec(p.type).radius_m, L = b.inner_length / 2 - r - 0.003, W = b.inner_width / 2 - r - 0.003;
    auto along = [&](int wall) {
      return wall == 0   ? Eigen::Vector2d(L, 0)
             : wall == 1 ? Eigen::Vector2d(-L, 0)
             : wall == 2 ? Eigen::Vector2d(0, W)
                         : Eigen::Vector2d(0, -W);
    };
    Eigen::Vector2d anchor = Eigen::Vector2d::Zero();
    if (p.at == "wall") anchor = along(p.wall_a);
    if (p.at == "corner") anchor = along(p.wall_a) + along(p.wall_b);
    const std::string name = "pile_" + std::to_string(i);
    for (int k = 0; k < p.count; ++k)
      if (!s.place(p.type, anchor, 0.0, name))
        return Result<SimScene>::fail("scene.piles[" + std::to_string(i) + "]: " + std::to_string(p.count) + " " +
                                      objectSpec(p.type).name + " do not fit into bin '" + b.name + "'");
  }
  return Result<SimScene>::ok(std::move(s));
}

bool SimScene::place(ObjectType type, const Eigen::Vector2d& near_B, double spread, const std::string& pile) {
  if (scene_.bins.empty()) return false;
  const render::Bin& b = scene_.bins.front();
  const ObjectSpec& spec = objectSpec(type);
  const double r = spec.radius_m, h = spec.half_height_m;
  const double L = b.inner_length / 2 - r - 0.002, W = b.inner_width / 2 - r - 0.002;
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::Vector2d anchor = near_B + spread * Eigen::Vector2d(N(rng_), N(rng_));
  // A tilted bin: the object rolls down to the low wall.
  if (tilt_toward_ == 0) anchor.x() = L;
  if (tilt_toward_ == 1) anchor.x() = -L;
  if (tilt_toward_ == 2) anchor.y() = W;
  if (tilt_toward_ == 3) anchor.y() = -W;
  anchor = anchor.cwiseMax(Eigen::Vector2d(-L, -W)).cwiseMin(Eigen::Vector2d(L, W));
  const Eigen::Isometry3d B_inv = b.X_WB.inverse();
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  // Layers: on the floor, then resting in the hollows of the layer below.
  for (int layer = 0; layer < 4; ++layer) {
    const double z = h + layer * 1.6 * h + 0.0005;
    for (double radius = 2 * r; radius < 2 * (L + W) + 4 * r; radius += 2 * r) {
      bool found = false;
      Eigen::Vector2d best;
      double best_d = 1e9;
      for (int c = 0; c < 60; ++c) {
        const Eigen::Vector2d cand = anchor + radius * Eigen::Vector2d(U(rng_), U(rng_));
        if (std::abs(cand.x()) > L || std::abs(cand.y()) > W) continue;
        bool free = true;
        for (const render::Object& o : scene_.objects) {
          const Eigen::Vector3d p_B = B_inv * o.X_WO.translation();
          const ObjectSpec& os = objectSpec(o.type);
          if (std::abs(p_B.z() - z) > 0.8 * (h + os.half_height_m)) continue;  // another layer
          if ((p_B.head<2>() - cand).norm() < r + os.radius_m + 0.001) {
            free = false;
            break;
          }
        }
        const double d = (cand - anchor).norm();
        if (free && d < best_d) {
          best_d = d;
          best = cand;
          found = true;
        }
      }
      if (found) {
        render::Object o;
        o.type = type;
        o.pile = pile;
        o.X_WO = b.X_WB * Eigen::Translation3d(best.x(), best.y(), z);
        scene_.objects.push_back(o);
        return true;
      }
    }
  }
  return false;
}

int SimScene::binAt(const Eigen::Vector3d& p_W) const {
  for (std::size_t i = 0; i < scene_.bins.size(); ++i) {
    const render::Bin& b = scene_.bins[i];
    const Eigen::Vector3d p_B = b.X_WB.inverse() * p_W;
    if (std::abs(p_B.x()) <= b.inner_length / 2 && std::abs(p_B.y()) <= b.inner_width / 2 && p_B.z() > -0.02 &&
        p_B.z() < b.wall_height + 0.5)
      return static_cast<int>(i);
  }
  return -1;
}

std::vector<int> SimScene::pileAt(const Eigen::Vector3d& p_W, double radius) const {
  const auto& objs = scene_.objects;
  std::vector<int> out;
  std::vector<bool> in(objs.size(), false);
  std::deque<int> queue;
  for (std::size_t i = 0; i < objs.size(); ++i)
    if ((objs[i].X_WO.translation() - p_W).norm() <= radius) {
      in[i] = true;
      queue.push_back(static_cast<int>(i));
    }
  std::vector<std::string> names;  // a scene's named piles are piles as a whole
  while (!queue.empty()) {
    const int i = queue.front();
    queue.pop_front();
    out.push_back(i);
    const std::string& pile = objs[static_cast<size_t>(i)].pile;
    if (!pile.empty() && std::find(names.begin(), names.end(), pile) == names.end()) {
      names.push_back(pile);
      for (std::size_t j = 0; j < objs.size(); ++j)
        if (!in[j] && objs[j].pile == pile && objs[j].type == objs[static_cast<size_t>(i)].type) {
          in[j] = true;
          queue.push_back(static_cast<int>(j));
        }
    }
    const ObjectSpec& si = objectSpec(objs[static_cast<size_t>(i)].type);
    for (std::size_t j = 0; j < objs.size(); ++j) {
      if (in[j] || objs[j].type != objs[static_cast<size_t>(i)].type) continue;
      const double touch = si.radius_m + objectSpec(objs[j].type).radius_m + 0.01;
      if ((objs[j].X_WO.translation() - objs[static_cast<size_t>(i)].X_WO.translation()).norm() <= touch) {
        in[j] = true;
        queue.push_back(static_cast<int>(j));
      }
    }
  }
  return out;
}

std::vector<render::Object> SimScene::take(std::vector<int> indices) {
  std::sort(indices.rbegin(), indices.rend());
  indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
  std::vector<render::Object> out;
  for (int i : indices) {
    if (i < 0 || i >= static_cast<int>(scene_.objects.size())) continue;
    out.push_back(scene_.objects[static_cast<size_t>(i)]);
    scene_.objects.erase(scene_.objects.begin() + i);
  }
  return out;
}

// Pushing, our model (the objects are not rigid bodies here): the thesis' wall and corner
// grasps slide the hand along the floor until the objects in front of it meet the wall
// (Sec. 6.1.3), and ConnectPile moves a pile that way. An object is in the hand's way when,
// after the step, its centre is within hand_width_m / 2 (plus its radius) of the TCP's line
// of motion, less than its radius ahead of the TCP (the fingertips) and not behind the
// hand (kHandLengthM), at the hand's height (the TCP below the object's top). It moves
// with the step, and stays inside its bin, kept its radius from the walls: pressed against a
// wall, it ends on the fingers, where the closing hand finds it. Objects do not push each
// other; each one in the way moves on its own.
int SimScene::push(const Eigen::Vector3d& tcp_from, const Eigen::Vector3d& tcp_to, double hand_width_m) {
  constexpr double kHandLengthM = 0.12;  // fingers and palm behind the TCP, where objects ride
  int moved = 0;
  for (render::Object& o : scene_.objects) {
    const int bi = binAt(o.X_WO.translation());
    if (bi < 0) continue;
    const render::Bin& b = scene_.bins[static_cast<size_t>(bi)];
    const Eigen::Isometry3d X_BW = b.X_WB.inverse();
    const Eigen::Vector3d from_B = X_BW * tcp_from, to_B = X_BW * tcp_to;
    Eigen::Vector3d o_B = X_BW * o.X_WO.translation();
    Eigen::Vector2d u = (to_B - from_B).head<2>();
    const double step = u.norm();
    const double r = objectSpec(o.type).radius_m;
    // Not while it moves more up or down than along the floor (a world-vertical lift in the
    // tilted bin has a small component along it), nor above the object's top.
    if (step < 1e-9 || step < std::abs(to_B.z() - from_B.z()) || to_B.z() > o_B.z() + r) continue;
    u /= step;
    const Eigen::Vector2d d = o_B.head<2>() - to_B.head<2>();
    const double ahead = d.dot(u);
    const double lateral = std::abs(d.x() * u.y() - d.y() * u.x());
    if (ahead >= r || ahead < -kHandLengthM || lateral > hand_width_m / 2 + r) continue;
    o_B.head<2>() += u * step;
    o_B.x() = std::clamp(o_B.x(), -b.inner_length / 2 + r, b.inner_length / 2 - r);
    o_B.y() = std::clamp(o_B.y(), -b.inner_width / 2 + r, b.inner_width / 2 - r);
    o.X_WO.translation() = b.X_WB * o_B;
    ++moved;
  }
  return moved;
}

DropOutcome SimScene::drop(std::vector<render::Object> objects, const Eigen::Vector3d& p_W) {
  if (tote_ && tote_->contains(p_W)) return DropOutcome::kDelivered;
  // Only the first bin takes objects back (piles live there); others count as lost.
  if (binAt(p_W) != 0) return DropOutcome::kLost;
  const render::Bin& b = scene_.bins.front();
  const Eigen::Vector3d p_B = b.X_WB.inverse() * p_W;
  bool all = true;
  for (const render::Object& o : objects)
    all = place(o.type, p_B.head<2>(), objectSpec(o.type).radius_m, o.pile.empty() ? "pile_returned" : o.pile) && all;
  return all ? DropOutcome::kReturned : DropOutcome::kLost;
}

}  // namespace ece::simulator
