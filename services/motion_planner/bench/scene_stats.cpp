// scene_stats --scene NAME [--scenes-dir DIR] [--grid H] [--neck-ratio K] [--map FILE.ppm]
//             [--expect-fraction F --fraction-tolerance T] [--expect-surfaces N]
//             [--expect-less-relevant-surfaces M]
// Measures the quantities thesis Sec. 3.3.1 varies across the Fig. 3.7 problems for a 2-DOF
// (translating) robot scene: the free C-space area, the fraction of it that is less relevant
// to the task, the surfaces the robot can touch and how many of them are less relevant.
// Prints one JSON object; with --expect-* it exits 1 when a measured value is off (the
// bench-smoke tests hold the *-thesis scenes to the thesis' numbers this way).
//
// Definitions (C = the joint-limit box of the two joints, i.e. the configuration space of the
// robot's reference point):
// - Grid: C is cut into H x H cells; a cell is free iff the scene's own CollisionChecker
//   (the planners' validity: no penetration, only sensing links within contact_tolerance)
//   accepts the configuration at its centre. Free area = the free cells 4-connected to
//   q_start's cell (what a planner can reach), times H^2.
// - Rooms: clearance(c) = Euclidean distance from free cell c to the nearest non-free cell.
//   Flooding the free cells in decreasing clearance (each cell drains to its highest flooded
//   neighbour; equal clearances breadth-first) grows one region per clearance maximum; where
//   two regions meet at clearance d they stay separate rooms iff d <= K * (the larger region's
//   peak clearance) -- the passage between them, a neck, is at most K times as wide as the
//   wider room --, otherwise they are one room. K = 0.5 by default. So a hall behind an opening
//   as wide as the corridor it opens from is a room of its own, so is a pocket behind a mouth
//   half as wide as the pocket, and the junctions of equal corridors are not rooms.
//   Why rooms and not cells: in a grid, or in the plane, every cell of a pocket whose mouth is
//   wider than one cell lies on some simple path -- in through one half of the mouth, out
//   through the other -- so only a graph of rooms gives "on a simple path" a meaning.
// - Relevant: a room is relevant iff it lies on some simple path from q_start's room to
//   q_goal's room in the graph of rooms (edges: rooms with 4-adjacent cells); those are the
//   rooms of the biconnected block of that graph plus the edge (start room, goal room) that
//   holds this edge. Dead-end rooms -- pockets behind a neck, even one reached through two
//   openings from the same room -- are less relevant. Less-relevant fraction = their area /
//   free area.
// - Surfaces: a box face is a surface iff sensing links touch it from an 8-connected run of
//   free boundary cells spanning at least 0.25 m along x or z, by the CollisionChecker with
//   contact tolerance 1.5 H (so that the cell row next to a face finds it). Faces only the
//   non-sensing palm reaches are not surfaces (a palm contact is invalid); the span drops
//   slivers such as a finger's 5 cm beyond the palm grazing the underside of a shelf's end, a
//   touch no planner can exploit under 0.2 m of noise. A surface is less relevant iff no such
//   run lies in relevant rooms (the thesis' sense: every cell touching it is less relevant).
// The numbers are stable in H (0.025-0.1 m move them by < 0.2 percentage points on the
// shipped 2-DOF scenes) and in K (0.4-0.6: the same); 0.05 m is delta_step of Table 3.1.
#include "common/core/paths.hpp"
#include "common/planning/request.hpp"
#include "common/planning/scene.hpp"

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <queue>
#include <set>
#include <utility>
#include <vector>

namespace {

struct Grid {
  int nx = 0, nz = 0;
  double h = 0.0;
  Eigen::Vector2d lo;
  std::vector<char> free;  // after reachability: only the cells 4-connected to the start
  int index(int i, int k) const { return k * nx + i; }
  Eigen::VectorXd centre(int cell) const {
    Eigen::VectorXd q(2);
    q << lo[0] + (cell % nx + 0.5) * h, lo[1] + (cell / nx + 0.5) * h;
    return q;
  }
  int cellOf(const Eigen::VectorXd& q) const {
    const int i = std::clamp(static_cast<int>(std::floor((q[0] - lo[0]) / h)), 0, nx - 1);
    const int k = std::clamp(static_cast<int>(std::floor((q[1] - lo[1]) / h)), 0, nz - 1);
    return index(i, k);
  }
  template <class F>
  void forNeighbours(int cell, F&& f) const {
    const int i = cell % nx, k = cell / nx;
    if (i > 0) f(cell - 1);
    if (i + 1 < nx) f(cell + 1);
    if (k > 0) f(cell - nx);
    if (k + 1 < nz) f(cell + nx);
  }
};

// The free cell nearest (in cells, Chebyshev rings) to q; -1 if none.
int nearestFree(const Grid& g, const Eigen::VectorXd& q) {
  const int c0 = g.cellOf(q), i0 = c0 % g.nx, k0 = c0 / g.nx;
  for (int r = 0; r < std::max(g.nx, g.nz); ++r) {
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int k = k0 - r; k <= k0 + r; ++k)
      for (int i = i0 - r; i <= i0 + r; ++i) {
        if (i < 0 || k < 0 || i >= g.nx || k >= g.nz) continue;
        if (std::max(std::abs(i - i0), std::abs(k - k0)) != r || !g.free[g.index(i, k)]) continue;
        const double d = (g.centre(g.index(i, k)) - q).norm();
        if (d < best_d) best_d = d, best = g.index(i, k);
      }
    if (best >= 0) return best;
  }
  return -1;
}

// 1-D squared distance transform (Felzenszwalb & Huttenlocher 2012) of f in place.
void distanceTransform1d(std::vector<double>& f) {
  const int n = static_cast<int>(f.size());
  std::vector<double> d(f.size()), z(f.size() + 1);
  std::vector<int> v(f.size());
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  const auto meet = [&](int q, int r) { return ((f[q] + q * q) - (f[r] + r * r)) / (2.0 * q - 2.0 * r); };
  for (int q = 1; q < n; ++q) {
    double s = meet(q, v[k]);
    while (s <= z[k]) s = meet(q, v[--k]);
    v[++k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    d[q] = (q - v[k]) * (q - v[k]) + f[v[k]];
  }
  f = d;
}

// Clearance [m] of every free cell: distance to the nearest non-free cell, the cells outside
// the grid counting as non-free (the joint limits bound C like a wall).
std::vector<double> clearance(const Grid& g) {
  const int px = g.nx + 2, pz = g.nz + 2;
  const double inf = 1e12;  // > any squared distance in cells, small enough to subtract exactly
  std::vector<double> d(static_cast<size_t>(px) * pz, 0.0);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) d[(k + 1) * px + i + 1] = g.free[g.index(i, k)] ? inf : 0.0;
  std::vector<double> line;
  for (int k = 0; k < pz; ++k) {
    line.assign(d.begin() + k * px, d.begin() + (k + 1) * px);
    distanceTransform1d(line);
    std::copy(line.begin(), line.end(), d.begin() + k * px);
  }
  line.resize(pz);
  for (int i = 0; i < px; ++i) {
    for (int k = 0; k < pz; ++k) line[k] = d[k * px + i];
    distanceTransform1d(line);
    for (int k = 0; k < pz; ++k) d[k * px + i] = line[k];
  }
  std::vector<double> out(g.free.size(), 0.0);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i)
      if (g.free[g.index(i, k)]) out[g.index(i, k)] = std::sqrt(d[(k + 1) * px + i + 1]) * g.h;
  return out;
}

struct Rooms {
  std::vector<int> of_cell;  // room id per cell, -1 for non-free cells
  int count = 0;
};

// Flooding in decreasing clearance with union-find (see the header comment).
Rooms segmentRooms(const Grid& g, const std::vector<double>& clear, double neck_ratio) {
  std::vector<int> order;
  for (int c = 0; c < static_cast<int>(g.free.size()); ++c)
    if (g.free[c]) order.push_back(c);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return clear[a] > clear[b]; });
  std::vector<int> parent(g.free.size(), -1);  // -1: not flooded yet
  std::vector<double> peak(g.free.size(), 0.0);
  const auto find = [&](int c) {
    while (parent[c] != c) c = parent[c] = parent[parent[c]];
    return c;
  };
  std::vector<int> roots;
  const auto flood = [&](int c) {
    roots.clear();
    int steepest = -1;  // the flooded neighbour of highest clearance: where c drains to
    g.forNeighbours(c, [&](int n) {
      if (parent[n] < 0) return;
      roots.push_back(find(n));
      if (steepest < 0 || clear[n] > clear[steepest]) steepest = n;
    });
    if (roots.empty()) {  // a clearance maximum: a region of its own
      parent[c] = c;
      peak[c] = clear[c];
      return;
    }
    parent[c] = find(steepest);
    // Regions meeting at c merge into the highest of them unless c is a neck.
    const int top = *std::max_element(roots.begin(), roots.end(), [&](int a, int b) { return peak[a] < peak[b]; });
    if (clear[c] > neck_ratio * peak[top])
      for (int r : roots) parent[r] = top;
  };
  // Cells of equal clearance (a plateau, or the diagonal of a corner) flood breadth-first from
  // the cells that touch a region already, so that raster order does not seed false maxima.
  std::vector<char> queued(g.free.size(), 0);
  std::queue<int> wave;
  for (size_t first = 0; first < order.size();) {
    size_t last = first;
    while (last < order.size() && clear[order[last]] == clear[order[first]]) ++last;
    const auto level = [&](int n) {
      return g.free[n] && parent[n] < 0 && !queued[n] && clear[n] == clear[order[first]];
    };
    for (size_t i = first; i < last; ++i) {
      bool touches = false;
      g.forNeighbours(order[i], [&](int n) { touches |= parent[n] >= 0; });
      if (touches) queued[order[i]] = 1, wave.push(order[i]);
    }
    for (size_t i = first; i < last || !wave.empty();) {
      if (wave.empty()) {  // the rest of the level touches no region: seed one
        if (parent[order[i]] < 0) queued[order[i]] = 1, wave.push(order[i]);
        ++i;
        continue;
      }
      const int c = wave.front();
      wave.pop();
      flood(c);
      g.forNeighbours(c, [&](int n) {
        if (level(n)) queued[n] = 1, wave.push(n);
      });
    }
    first = last;
  }
  Rooms out;
  out.of_cell.assign(g.free.size(), -1);
  std::map<int, int> id;
  for (int c : order) {
    const int r = find(c);
    auto [it, fresh] = id.emplace(r, out.count);
    if (fresh) ++out.count;
    out.of_cell[c] = it->second;
  }
  return out;
}

// Vertices on some simple s-t path: the biconnected block of graph + edge (s, t) that holds
// that edge (Tarjan's edge-stack algorithm). s == t: {s}.
std::vector<char> onSimplePath(int n, std::set<std::pair<int, int>> edges, int s, int t) {
  std::vector<char> out(n, 0);
  out[s] = out[t] = 1;
  if (s == t) return out;
  edges.insert({std::min(s, t), std::max(s, t)});
  std::vector<std::vector<int>> adj(n);
  for (auto [a, b] : edges) adj[a].push_back(b), adj[b].push_back(a);
  std::vector<int> disc(n, -1), low(n, 0);
  std::vector<std::pair<int, int>> stack;
  int time = 0;
  const std::pair<int, int> target{std::min(s, t), std::max(s, t)};
  std::function<void(int, int)> dfs = [&](int u, int from) {
    disc[u] = low[u] = time++;
    for (int v : adj[u]) {
      if (v == from) continue;
      if (disc[v] < 0) {
        stack.push_back({u, v});
        dfs(v, u);
        low[u] = std::min(low[u], low[v]);
        if (low[v] >= disc[u]) {  // u separates the block below v: pop it
          std::vector<std::pair<int, int>> block;
          while (true) {
            const auto e = stack.back();
            stack.pop_back();
            block.push_back(e);
            if (e == std::make_pair(u, v)) break;
          }
          const bool has_target = std::any_of(block.begin(), block.end(), [&](const auto& e) {
            return std::make_pair(std::min(e.first, e.second), std::max(e.first, e.second)) == target;
          });
          if (has_target)
            for (const auto& e : block) out[e.first] = out[e.second] = 1;
        }
      } else if (disc[v] < disc[u]) {
        stack.push_back({u, v});
        low[u] = std::min(low[u], disc[v]);
      }
    }
  };
  dfs(s, -1);
  return out;
}

void writeMap(const std::string& path, const Grid& g, const std::vector<char>& relevant_cell, int start, int goal) {
  std::ofstream f(path, std::ios::binary);
  f << "P6\n" << g.nx << " " << g.nz << "\n255\n";
  for (int k = g.nz - 1; k >= 0; --k)  // z up
    for (int i = 0; i < g.nx; ++i) {
      const int c = g.index(i, k);
      unsigned char rgb[3] = {30, 30, 30};
      if (c == start || c == goal) {
        rgb[0] = 255, rgb[1] = rgb[2] = 0;
      } else if (g.free[c]) {
        const unsigned char v = relevant_cell[c] ? 255 : 150;
        rgb[0] = rgb[1] = v;
        rgb[2] = relevant_cell[c] ? 255 : 200;
      }
      f.write(reinterpret_cast<const char*>(rgb), 3);
    }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Free area, less-relevant area and surfaces of a 2-DOF scene (thesis Sec. 3.3.1)"};
  std::string scene_name, scenes_dir = ece::dataPath("scenes"), map_path;
  double h = 0.05, neck_ratio = 0.5, expect_fraction = -1.0, fraction_tolerance = 0.02;
  int expect_surfaces = -1, expect_less_relevant_surfaces = -1;
  app.add_option("--scene", scene_name, "scene folder name under --scenes-dir")->required();
  app.add_option("--scenes-dir", scenes_dir, "folder holding the scenes");
  app.add_option("--grid", h, "grid cell size H in joint units [m]")->check(CLI::PositiveNumber);
  app.add_option("--neck-ratio", neck_ratio, "K: a passage at most K times as wide as a room separates it")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--map", map_path, "write the classified grid as a PPM image (white relevant, grey less relevant)");
  app.add_option("--expect-fraction", expect_fraction, "exit 1 unless the less-relevant fraction is this")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--fraction-tolerance", fraction_tolerance, "absolute tolerance of --expect-fraction")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--expect-surfaces", expect_surfaces, "exit 1 unless this many surfaces");
  app.add_option("--expect-less-relevant-surfaces", expect_less_relevant_surfaces,
                 "exit 1 unless this many less-relevant surfaces");
  CLI11_PARSE(app, argc, argv);

  auto scene = ece::planning::loadScene(scenes_dir + "/" + scene_name);
  if (!scene) {
    std::cerr << "scene_stats: " << scene.error() << "\n";
    return 2;
  }
  auto problem = ece::planning::makePlanningProblem(scene->request);
  if (!problem) {
    std::cerr << "scene_stats: " << scene->name << ": " << problem.error() << "\n";
    return 2;
  }
  const auto& model = *problem->model;
  if (model.dof() != 2) {
    std::cerr << "scene_stats: " << scene->name << ": the robot has " << model.dof() << " joints, expected 2\n";
    return 2;
  }
  ece::robot::CollisionChecker checker(problem->model, problem->environment, problem->sensing_links,
                                       problem->params.contact_tolerance);
  // Every link senses in this one, so that a palm near a face does not hide a finger's contact.
  std::vector<std::string> all_links;
  for (const auto& l : model.links()) all_links.push_back(l.name);
  ece::robot::CollisionChecker toucher(problem->model, problem->environment, all_links, 1.5 * h);

  Grid g;
  g.h = h;
  g.lo = model.lowerLimits().head<2>();
  const Eigen::Vector2d extent = model.upperLimits().head<2>() - g.lo;
  g.nx = std::max(1, static_cast<int>(std::floor(extent[0] / h + 1e-9)));
  g.nz = std::max(1, static_cast<int>(std::floor(extent[1] / h + 1e-9)));
  if (static_cast<double>(g.nx) * g.nz > 2e7) {  // ~30 s of collision checks; a typo in --grid, not a scene
    std::cerr << "scene_stats: --grid " << h << " makes " << g.nx << " x " << g.nz << " cells (at most 2e7)\n";
    return 2;
  }
  g.free.assign(static_cast<size_t>(g.nx) * g.nz, 0);
  for (int c = 0; c < static_cast<int>(g.free.size()); ++c) g.free[c] = checker.isValid(g.centre(c));
  const long free_cells = std::count(g.free.begin(), g.free.end(), 1);

  const int start = nearestFree(g, problem->q_start), goal = nearestFree(g, problem->q_goal);
  if (start < 0 || goal < 0) {
    std::cerr << "scene_stats: " << scene->name << ": no free cell at H = " << h << "\n";
    return 2;
  }
  std::vector<char> reach(g.free.size(), 0);
  std::queue<int> open;
  reach[start] = 1;
  open.push(start);
  while (!open.empty()) {
    const int c = open.front();
    open.pop();
    g.forNeighbours(c, [&](int n) {
      if (g.free[n] && !reach[n]) reach[n] = 1, open.push(n);
    });
  }
  g.free = reach;
  if (!g.free[goal]) {
    std::cerr << "scene_stats: " << scene->name << ": q_goal's cell is not connected to q_start's at H = " << h << "\n";
    return 2;
  }
  const long reachable = std::count(g.free.begin(), g.free.end(), 1);

  const Rooms rooms = segmentRooms(g, clearance(g), neck_ratio);
  std::set<std::pair<int, int>> edges;
  std::vector<double> room_area(rooms.count, 0.0);
  for (int c = 0; c < static_cast<int>(g.free.size()); ++c) {
    if (!g.free[c]) continue;
    room_area[rooms.of_cell[c]] += h * h;
    g.forNeighbours(c, [&](int n) {
      const int a = rooms.of_cell[c], b = rooms.of_cell[n];
      if (g.free[n] && a != b) edges.insert({std::min(a, b), std::max(a, b)});
    });
  }
  const std::vector<char> relevant_room = onSimplePath(rooms.count, edges, rooms.of_cell[start], rooms.of_cell[goal]);
  std::vector<char> relevant_cell(g.free.size(), 0);
  double less_relevant_area = 0.0;
  for (int c = 0; c < static_cast<int>(g.free.size()); ++c) {
    if (!g.free[c]) continue;
    relevant_cell[c] = relevant_room[rooms.of_cell[c]];
    if (!relevant_cell[c]) less_relevant_area += h * h;
  }

  std::set<int> sensing;
  for (const auto& name : problem->sensing_links) sensing.insert(model.linkIndex(name));
  std::map<int, std::vector<int>> touching;  // surface id -> the boundary cells touching it
  for (int c = 0; c < static_cast<int>(g.free.size()); ++c) {
    if (!g.free[c]) continue;
    int boundary = (c % g.nx == 0 || c % g.nx == g.nx - 1 || c / g.nx == 0 || c / g.nx == g.nz - 1) ? 1 : 0;
    g.forNeighbours(c, [&](int n) { boundary |= !g.free[n]; });
    if (!boundary) continue;
    for (const auto& k : toucher.check(g.centre(c)).contact.contacts)
      if (sensing.count(k.link)) touching[k.surface].push_back(c);
  }
  // Whether some 8-connected run of `cells` (relevant ones only, if asked) spans kMinSpan.
  constexpr double kMinSpan = 0.25;  // [m], see the header comment
  const auto spans = [&](const std::vector<int>& cells, bool relevant_only) {
    std::set<int> left;
    for (int c : cells)
      if (!relevant_only || relevant_cell[c]) left.insert(c);
    while (!left.empty()) {
      std::vector<int> run{*left.begin()};
      left.erase(left.begin());
      Eigen::AlignedBox2i box;
      for (size_t r = 0; r < run.size(); ++r) {
        const int i = run[r] % g.nx, k = run[r] / g.nx;
        box.extend(Eigen::Vector2i(i, k));
        for (int dk = -1; dk <= 1; ++dk)
          for (int di = -1; di <= 1; ++di) {
            if (i + di < 0 || i + di >= g.nx || k + dk < 0 || k + dk >= g.nz) continue;
            if (left.erase(g.index(i + di, k + dk))) run.push_back(g.index(i + di, k + dk));
          }
      }
      if ((box.sizes().array() + 1).maxCoeff() * h >= kMinSpan - 1e-9) return true;
    }
    return false;
  };
  nlohmann::json relevant_names = nlohmann::json::array(), less_names = nlohmann::json::array();
  for (const auto& [id, cells] : touching)
    if (spans(cells, false))
      (spans(cells, true) ? relevant_names : less_names).push_back(problem->environment.surfaceName(id));
  const int surface_count = static_cast<int>(relevant_names.size() + less_names.size());

  const double free_area = static_cast<double>(reachable) * h * h;
  const double fraction = less_relevant_area / free_area;
  const int less_surfaces = static_cast<int>(less_names.size());
  nlohmann::json j;
  j["scene"] = scene->name;
  j["grid_m"] = h;
  j["neck_ratio"] = neck_ratio;
  j["free_area_m2"] = free_area;
  j["unreachable_free_area_m2"] = static_cast<double>(free_cells - reachable) * h * h;
  j["less_relevant_area_m2"] = less_relevant_area;
  j["less_relevant_fraction"] = fraction;
  j["rooms"] = rooms.count;
  j["relevant_rooms"] = std::count(relevant_room.begin(), relevant_room.end(), 1);
  j["surfaces"] = surface_count;
  j["less_relevant_surfaces"] = less_surfaces;
  j["relevant_surface_names"] = relevant_names;
  j["less_relevant_surface_names"] = less_names;
  std::cout << j.dump() << "\n";
  if (!map_path.empty()) writeMap(map_path, g, relevant_cell, start, goal);

  int rc = 0;
  if (expect_fraction >= 0.0 && std::abs(fraction - expect_fraction) > fraction_tolerance) {
    std::cerr << "scene_stats: " << scene->name << ": less-relevant fraction " << fraction << ", expected "
              << expect_fraction << " +- " << fraction_tolerance << "\n";
    rc = 1;
  }
  if (expect_surfaces >= 0 && surface_count != expect_surfaces) {
    std::cerr << "scene_stats: " << scene->name << ": " << surface_count << " surfaces, expected " << expect_surfaces
              << "\n";
    rc = 1;
  }
  if (expect_less_relevant_surfaces >= 0 && less_surfaces != expect_less_relevant_surfaces) {
    std::cerr << "scene_stats: " << scene->name << ": " << less_surfaces << " less-relevant surfaces, expected "
              << expect_less_relevant_surfaces << "\n";
    rc = 1;
  }
  return rc;
}
