#include "common/vis/grasp_picture.hpp"

#include "common/core/format.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <utility>

namespace ece::vis {

namespace {

// Points on a box face (a wall's face, the floor under the surface box) count as inside
// despite depth noise.
constexpr double kBoxTolerance_m = 0.005;
// Projections closer than this to the camera plane are not drawn (they blow up).
constexpr double kMinDepth_m = 0.01;

Status checkCloud(const PointCloud& cloud) {
  if (cloud.points.empty() || cloud.width == 0 || cloud.height == 0) {
    return Status::fail("cloud: empty (width " + std::to_string(cloud.width) + ", height " +
                        std::to_string(cloud.height) + ", " + std::to_string(cloud.points.size()) + " points)");
  }
  if (!cloud.organized()) {
    return Status::fail("cloud: not organized (height " + std::to_string(cloud.height) + ", width " +
                        std::to_string(cloud.width) + "); the picture needs an organized cloud (an image)");
  }
  if (cloud.points.size() != std::size_t(cloud.width) * cloud.height) {
    return Status::fail("cloud: " + std::to_string(cloud.points.size()) + " points for width " +
                        std::to_string(cloud.width) + " x height " + std::to_string(cloud.height));
  }
  return Status::ok();
}

// Line fit y = k x + c by least squares over the accumulated sums; false when x does not vary.
struct LineFit {
  double n = 0, sx = 0, sxx = 0, sy = 0, sxy = 0;
  void add(double x, double y) {
    n += 1, sx += x, sxx += x * x, sy += y, sxy += x * y;
  }
  bool solve(double* k, double* c) const {
    const double den = n * sxx - sx * sx;
    if (n < 2 || !(den > 1e-12 * n * n)) return false;
    *k = (n * sxy - sx * sy) / den;
    *c = (sy - *k * sx) / n;
    return true;
  }
};

// BGR colours.
const cv::Scalar kPathColour(0, 230, 255);  // yellow
const cv::Scalar kEdgeColour(190, 190, 190);
const cv::Scalar kStrategyEdgeColour(255, 255, 255);

cv::Vec3b kindColour(EcKind kind) {
  switch (kind) {
    case EcKind::kSurface: return {60, 200, 60};    // green
    case EcKind::kWall: return {235, 110, 30};      // blue
    case EcKind::kCorner: return {215, 40, 215};    // magenta
    case EcKind::kEdge: return {220, 220, 0};       // cyan
    case EcKind::kPile: return {40, 40, 235};       // red
    case EcKind::kObject: return {0, 140, 255};     // orange
  }
  return {255, 255, 255};
}

// Which tint wins where boxes overlap: the more specific EC (the pile in a corner is the pile).
int rank(EcKind kind) {
  switch (kind) {
    case EcKind::kSurface: return 0;
    case EcKind::kEdge: return 1;
    case EcKind::kWall: return 2;
    case EcKind::kCorner: return 3;
    case EcKind::kObject: return 4;
    case EcKind::kPile: return 5;
  }
  return 0;
}

cv::Vec3b mix(const cv::Vec3b& a, const cv::Vec3b& b, double alpha) {
  cv::Vec3b out;
  for (int k = 0; k < 3; ++k) out[k] = cv::saturate_cast<uchar>((1 - alpha) * a[k] + alpha * b[k]);
  return out;
}

cv::Scalar scalar(const cv::Vec3b& c) { return cv::Scalar(c[0], c[1], c[2]); }

// Far-off projections are clamped so that cv::Point's int coordinates cannot overflow
// (OpenCV clips the lines to the image).
cv::Point toPoint(const Eigen::Vector2d& uv) {
  const auto clamp = [](double x) { return static_cast<int>(std::lround(std::clamp(x, -1e5, 1e5))); };
  return {clamp(uv.x()), clamp(uv.y())};
}

class Painter {
 public:
  Painter(cv::Mat& img, const PinholeIntrinsics& K, const Eigen::Isometry3d& X_W_camera)
      : img_(img), K_(K), X_CW_(X_W_camera.inverse()), scale_(std::max(0.5, img.cols / 640.0)) {}

  std::optional<cv::Point> pixel(const Eigen::Vector3d& p_W) const {
    const Eigen::Vector3d p_C = X_CW_ * p_W;
    if (p_C.z() < kMinDepth_m) return std::nullopt;
    const auto uv = project(K_, p_C);
    if (!uv) return std::nullopt;
    return toPoint(*uv);
  }

  void line(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, const cv::Scalar& colour, int thickness) {
    const auto a = pixel(a_W), b = pixel(b_W);
    if (a && b) cv::line(img_, *a, *b, colour, thickness, cv::LINE_AA);
  }

  void boxOutline(const OrientedBox& box, const cv::Scalar& colour, int thickness) {
    std::array<Eigen::Vector3d, 8> c;
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d s((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1);
      c[std::size_t(i)] = box.X_WB * Eigen::Vector3d(s.cwiseProduct(box.half_extents_m));
    }
    for (int i = 0; i < 8; ++i) {
      for (int bit : {1, 2, 4}) {
        if (!(i & bit)) line(c[std::size_t(i)], c[std::size_t(i | bit)], colour, thickness);
      }
    }
  }

  // Text with a dark outline, readable on any background.
  void text(const std::string& s, cv::Point at, double font_scale, const cv::Scalar& colour) {
    const int t = std::max(1, static_cast<int>(std::lround(scale_)));
    cv::putText(img_, s, at, cv::FONT_HERSHEY_SIMPLEX, font_scale, cv::Scalar(0, 0, 0), t + 2, cv::LINE_AA);
    cv::putText(img_, s, at, cv::FONT_HERSHEY_SIMPLEX, font_scale, colour, t, cv::LINE_AA);
  }

  double scale() const { return scale_; }
  cv::Mat& image() { return img_; }

 private:
  cv::Mat& img_;
  const PinholeIntrinsics K_;
  const Eigen::Isometry3d X_CW_;
  const double scale_;  // line widths and fonts grow with the image (640 px wide = 1)
};

// Grey depth with the hand regions tinted (the strategy's more strongly).
void paintPixels(cv::Mat& img, const PointCloud& cloud, const Eigen::Isometry3d& X_W_camera, const EceGraph& graph,
                 const std::vector<bool>& highlighted) {
  float zmin = std::numeric_limits<float>::infinity(), zmax = -zmin;
  for (const auto& p : cloud.points) {
    if (p.allFinite()) zmin = std::min(zmin, p.z()), zmax = std::max(zmax, p.z());
  }
  const float range = std::max(1e-6f, zmax - zmin);

  struct Region {
    Eigen::Isometry3d X_BW;
    Eigen::Vector3d half;
    cv::Vec3b colour;
    double alpha;
  };
  std::vector<std::size_t> order(graph.nodes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return rank(graph.nodes[a].kind) > rank(graph.nodes[b].kind);
  });
  std::vector<Region> regions;  // most specific first: the first that holds a point tints it
  for (std::size_t i : order) {
    const EceNode& n = graph.nodes[i];
    regions.push_back({n.hand_region.X_WB.inverse(), n.hand_region.half_extents_m.array() + kBoxTolerance_m,
                       kindColour(n.kind), highlighted[i] ? 0.75 : 0.45});
  }

  for (std::uint32_t v = 0; v < cloud.height; ++v) {
    auto* row = img.ptr<cv::Vec3b>(static_cast<int>(v));
    for (std::uint32_t u = 0; u < cloud.width; ++u) {
      const Eigen::Vector3f& p = cloud.at(u, v);
      if (!p.allFinite()) continue;  // stays black
      const auto g = cv::saturate_cast<uchar>(255.0f - 200.0f * (p.z() - zmin) / range);
      cv::Vec3b c(g, g, g);
      const Eigen::Vector3d p_W = X_W_camera * p.cast<double>();
      for (const Region& r : regions) {
        if (((r.X_BW * p_W).cwiseAbs().array() <= r.half.array()).all()) {
          c = mix(c, r.colour, r.alpha);
          break;
        }
      }
      row[u] = c;
    }
  }
}

// Edges as thin lines between node origins, each unordered pair once; the strategy's
// consecutive nodes joined by a thicker white line.
void paintGraph(Painter& pen, const EceGraph& graph, const std::vector<std::size_t>& strategy_nodes) {
  std::set<std::pair<std::size_t, std::size_t>> drawn;
  for (const EceEdge& e : graph.edges) {
    if (e.from >= graph.nodes.size() || e.to >= graph.nodes.size()) continue;
    const auto key = std::minmax<std::size_t>(e.from, e.to);
    if (!drawn.insert(key).second) continue;
    pen.line(graph.nodes[e.from].X_WN.translation(), graph.nodes[e.to].X_WN.translation(), kEdgeColour, 1);
  }
  const int thick = std::max(2, static_cast<int>(std::lround(2 * pen.scale())));
  for (std::size_t k = 0; k + 1 < strategy_nodes.size(); ++k) {
    pen.line(graph.nodes[strategy_nodes[k]].X_WN.translation(), graph.nodes[strategy_nodes[k + 1]].X_WN.translation(),
             kStrategyEdgeColour, thick);
  }
  for (std::size_t i : strategy_nodes) {
    const EceNode& n = graph.nodes[i];
    pen.boxOutline(n.hand_region, scalar(mix(kindColour(n.kind), cv::Vec3b(255, 255, 255), 0.3)), thick);
  }
}

void paintLabels(Painter& pen, const EceGraph& graph, const std::vector<bool>& highlighted) {
  for (std::size_t i = 0; i < graph.nodes.size(); ++i) {
    const EceNode& n = graph.nodes[i];
    const auto at = pen.pixel(n.X_WN.translation());
    if (!at) continue;
    const int r = std::max(3, static_cast<int>(std::lround(3 * pen.scale())));
    cv::circle(pen.image(), *at, r + 1, cv::Scalar(0, 0, 0), cv::FILLED, cv::LINE_AA);
    cv::circle(pen.image(), *at, r, scalar(kindColour(n.kind)), cv::FILLED, cv::LINE_AA);
    std::string label = n.id;
    if (n.kind == EcKind::kPile || n.kind == EcKind::kObject) label += " (" + std::to_string(n.pile_cardinality) + ")";
    const cv::Scalar colour = highlighted[i] ? cv::Scalar(255, 255, 255) : cv::Scalar(215, 215, 215);
    pen.text(label, *at + cv::Point(r + 3, -(r + 2)), 0.42 * pen.scale(), colour);
  }
}

// The hand path: a yellow polyline over a dark underlay, a dot per position, an arrow head
// on each segment long enough to show one (segments along the view ray are short).
void paintPath(Painter& pen, const std::vector<Eigen::Vector3d>& path_W) {
  std::vector<std::optional<cv::Point>> px;
  for (const Eigen::Vector3d& p : path_W) px.push_back(pen.pixel(p));
  const int t = std::max(3, static_cast<int>(std::lround(3 * pen.scale())));
  cv::Mat& img = pen.image();
  for (int pass = 0; pass < 2; ++pass) {
    const cv::Scalar colour = pass == 0 ? cv::Scalar(0, 0, 0) : kPathColour;
    const int thickness = pass == 0 ? t + 2 : t;
    for (std::size_t k = 0; k + 1 < px.size(); ++k) {
      if (!px[k] || !px[k + 1]) continue;
      const double len = cv::norm(*px[k + 1] - *px[k]);
      if (len > 4.0 * t) {
        const double tip = std::min(0.5, 4.0 * t / len);  // OpenCV's tip length is a fraction of the segment
        cv::arrowedLine(img, *px[k], *px[k + 1], colour, thickness, cv::LINE_AA, 0, tip);
      } else {
        cv::line(img, *px[k], *px[k + 1], colour, thickness, cv::LINE_AA);
      }
    }
    for (const auto& p : px) {
      if (p) cv::circle(img, *p, t + (pass == 0 ? 2 : 1), colour, cv::FILLED, cv::LINE_AA);
    }
  }
}

// The caption in a darkened bar over the top rows (the picture keeps the cloud's size),
// wrapped at spaces to the width.
void paintCaption(cv::Mat& img, const std::string& caption, double scale) {
  if (caption.empty()) return;
  const double font_scale = 0.5 * scale;
  const int thickness = std::max(1, static_cast<int>(std::lround(scale)));
  const int margin = static_cast<int>(std::lround(6 * scale));
  const auto width = [&](const std::string& s) {
    int baseline = 0;
    return cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, font_scale, thickness, &baseline).width;
  };
  std::vector<std::string> lines;
  std::istringstream paragraphs(caption);
  for (std::string paragraph; std::getline(paragraphs, paragraph);) {
    std::istringstream words(paragraph);
    std::string line;
    for (std::string word; words >> word;) {
      const std::string longer = line.empty() ? word : line + " " + word;
      if (!line.empty() && width(longer) > img.cols - 2 * margin) {
        lines.push_back(line);
        line = word;
      } else {
        line = longer;
      }
    }
    if (!line.empty()) lines.push_back(line);
  }
  if (lines.empty()) return;
  int baseline = 0;
  const int text_h = cv::getTextSize("Ag", cv::FONT_HERSHEY_SIMPLEX, font_scale, thickness, &baseline).height;
  const int step = text_h + baseline + margin / 2;
  // At most half the picture: the scene matters more than the end of a long caption.
  const auto fit = static_cast<std::size_t>(std::max(1, (img.rows / 2 - margin) / step));
  if (lines.size() > fit) lines.resize(fit);
  const int bar_h = std::min(img.rows, margin + static_cast<int>(lines.size()) * step);
  cv::Mat bar = img(cv::Rect(0, 0, img.cols, bar_h));
  bar *= 0.25;  // darkened, the scene still shows through
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const int y = margin / 2 + static_cast<int>(k + 1) * step - baseline;
    cv::putText(img, lines[k], cv::Point(margin, y), cv::FONT_HERSHEY_SIMPLEX, font_scale, cv::Scalar(255, 255, 255),
                thickness, cv::LINE_AA);
  }
}

}  // namespace

Result<PinholeIntrinsics> fitIntrinsics(const PointCloud& cloud) {
  using R = Result<PinholeIntrinsics>;
  if (Status s = checkCloud(cloud); !s) return R::fail(s);
  // Decision: the intrinsics are fitted, not configured. ece::msg::PointCloud (PointCloud2)
  // carries none, and every point of an organized cloud lies on its pixel's ray, so
  // u = fx x/z + cx and v = fy y/z + cy are two straight-line fits (exact for a pinhole
  // camera: depth noise moves a point along its ray). The picture then needs nothing but
  // the cloud and the camera pose, whatever camera produced it.
  LineFit fu, fv;
  for (std::uint32_t v = 0; v < cloud.height; ++v) {
    for (std::uint32_t u = 0; u < cloud.width; ++u) {
      const Eigen::Vector3f& p = cloud.at(u, v);
      if (!p.allFinite() || !(p.z() > 0)) continue;
      fu.add(double(p.x()) / p.z(), u);
      fv.add(double(p.y()) / p.z(), v);
    }
  }
  PinholeIntrinsics K;
  if (!fu.solve(&K.fx, &K.cx) || !fv.solve(&K.fy, &K.cy)) {
    return R::fail("cloud: " + std::to_string(std::size_t(fu.n)) +
                   " valid points in front of the camera do not span two image rows and columns; cannot fit the "
                   "camera intrinsics");
  }
  if (!(K.fx > 0) || !(K.fy > 0) || !std::isfinite(K.fx) || !std::isfinite(K.fy) || !std::isfinite(K.cx) ||
      !std::isfinite(K.cy)) {
    return R::fail("cloud: fitted focal lengths fx = " + formatNumber(K.fx) + ", fy = " + formatNumber(K.fy) +
                   " px are not positive: not an image in an optical frame (z forward, x right, y down)");
  }
  return R::ok(K);
}

std::optional<Eigen::Vector2d> project(const PinholeIntrinsics& K, const Eigen::Vector3d& p_C) {
  if (!(p_C.z() > 0)) return std::nullopt;
  return Eigen::Vector2d(K.fx * p_C.x() / p_C.z() + K.cx, K.fy * p_C.y() / p_C.z() + K.cy);
}

std::vector<Eigen::Vector3d> handPath(const HybridAutomaton& ha) {
  const auto attribute = [](const HaController& c, const char* name) {
    const auto it = c.attributes.find(name);
    return it == c.attributes.end() ? std::string() : it->second;
  };
  const auto isPose = [](const Eigen::MatrixXd& m) { return m.rows() == 4 && m.cols() == 4 && m.allFinite(); };
  const auto toIsometry = [](const Eigen::MatrixXd& m) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = m.topLeftCorner<3, 3>();
    X.translation() = m.topRightCorner<3, 1>();
    return X;
  };

  std::vector<Eigen::Vector3d> path;
  std::optional<Eigen::Isometry3d> X_WH;  // the hand's pose where it is known
  const auto reach = [&](const Eigen::Isometry3d& X) {
    X_WH = X;
    if (path.empty() || (path.back() - X.translation()).norm() > 1e-9) path.push_back(X.translation());
  };
  std::set<std::string> visited;
  const HaControlMode* mode = ha.findMode(ha.initial_mode);
  while (mode && !mode->is_safe && visited.insert(mode->name).second) {
    for (const HaController& c : mode->controllers) {
      const std::string role = attribute(c, "role");
      if (role == "joint_move") {
        X_WH.reset();  // where the hand ends is the arm's forward kinematics: unknown here
      } else if ((role == "cartesian_move" || role == "guarded_move") && isPose(c.goal)) {
        const Eigen::Isometry3d G = toIsometry(c.goal);
        if (!c.goal_is_relative) {
          reach(G);
        } else if (X_WH) {
          // Relative goals: X_goal = G X_entry in reference_frame world, X_entry G in the hand's frame.
          reach(attribute(c, "reference_frame") == "world" ? G * *X_WH : *X_WH * G);
        }
      } else if (role == "slide" && X_WH) {
        // desired_displacement: the translation per second in the hand frame; desired_distance: how far.
        const auto d = c.matrices.find("desired_displacement");
        const auto dist = c.parameters.find("desired_distance");
        if (d == c.matrices.end() || dist == c.parameters.end() || !isPose(d->second) ||
            !std::isfinite(dist->second))
          continue;
        const Eigen::Vector3d v_H = d->second.topRightCorner<3, 1>();
        if (v_H.norm() < 1e-12) continue;
        Eigen::Isometry3d X = *X_WH;
        X.translation() += X_WH->linear() * v_H.normalized() * dist->second;
        reach(X);
      } else if (role == "wrist_rotation" && X_WH && isPose(c.goal) && c.goal_is_relative &&
                 attribute(c, "reference_frame") != "world") {
        X_WH = *X_WH * toIsometry(c.goal);  // turns the hand in place; later hand-frame moves follow it
      }
    }
    const HaControlMode* next = nullptr;
    for (const HaControlSwitch* sw : ha.switchesFrom(mode->name)) {
      if (sw->is_safety) continue;
      next = ha.findMode(sw->target);
      break;
    }
    mode = next;
  }
  return path;
}

Status writeGraspPicture(const std::string& png_path, const PointCloud& cloud, const Eigen::Isometry3d& X_W_camera,
                         const EceGraph& graph, const GraspPictureStrategy& strategy, const std::string& caption) {
  if (png_path.size() < 4 || png_path.compare(png_path.size() - 4, 4, ".png") != 0) {
    return Status::fail("png_path '" + png_path + "': must end in .png");
  }
  namespace fs = std::filesystem;
  const fs::path parent = fs::path(png_path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    return Status::fail("png_path '" + png_path + "': folder '" + parent.string() + "' does not exist");
  }
  if (!X_W_camera.matrix().allFinite()) return Status::fail("X_W_camera is not finite");
  const Result<PinholeIntrinsics> K = fitIntrinsics(cloud);
  if (!K) return Status::fail(K.error());

  std::vector<bool> highlighted(graph.nodes.size(), false);
  std::vector<std::size_t> strategy_nodes;
  for (const std::string& id : strategy.node_ids) {
    const auto i = graph.find(id);
    if (!i) continue;
    highlighted[*i] = true;
    if (strategy_nodes.empty() || strategy_nodes.back() != *i) strategy_nodes.push_back(*i);
  }

  cv::Mat img(static_cast<int>(cloud.height), static_cast<int>(cloud.width), CV_8UC3, cv::Scalar(0, 0, 0));
  try {
    paintPixels(img, cloud, X_W_camera, graph, highlighted);
    Painter pen(img, *K, X_W_camera);
    paintGraph(pen, graph, strategy_nodes);
    paintLabels(pen, graph, highlighted);
    paintPath(pen, strategy.hand_path_W);
    paintCaption(img, caption, pen.scale());
  } catch (const cv::Exception& e) {
    return Status::fail(std::string("drawing the picture: ") + e.what());
  }

  std::vector<uchar> png;
  try {
    if (!cv::imencode(".png", img, png)) return Status::fail("encoding the picture as PNG failed");
  } catch (const cv::Exception& e) {
    return Status::fail(std::string("encoding the picture as PNG: ") + e.what());
  }
  std::ofstream out(png_path, std::ios::binary | std::ios::trunc);
  if (!out) return Status::fail("png_path '" + png_path + "': cannot write (" + std::strerror(errno) + ")");
  out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  out.close();
  if (!out) return Status::fail("png_path '" + png_path + "': write failed (" + std::strerror(errno) + ")");
  return Status::ok();
}

}  // namespace ece::vis
