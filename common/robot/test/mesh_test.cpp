// Collision meshes: STL loading, mesh paths, the load report, and meshes in the collision
// checker against the same geometry as primitives.
#include "common/robot/mesh.hpp"
#include "common/robot/collision.hpp"
#include "common/robot/robot_model.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using namespace ece::robot;
namespace fs = std::filesystem;

namespace {

const std::string kPanda = std::string(ECE_SHARED_DIR) + "/data/robots/panda/";

using Tri = std::array<Eigen::Vector3d, 3>;

// The 12 triangles of the cube [-h, h]^3.
std::vector<Tri> cube(double h) {
  auto corner = [h](int i) { return Eigen::Vector3d(i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h); };
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  std::vector<Tri> out;
  for (const auto& f : faces) out.push_back({corner(f[0]), corner(f[1]), corner(f[2])});
  return out;
}

// Binary STL; `count` overrides the header's triangle count. The comment begins with
// "solid", as some exporters write it.
std::string binaryStl(const std::vector<Tri>& tris, std::optional<std::uint32_t> count = std::nullopt) {
  std::string out = "solid exported";
  out.resize(80, ' ');
  auto u32 = [&out](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xff);
  };
  auto f32 = [&u32](double x) { u32(std::bit_cast<std::uint32_t>(static_cast<float>(x))); };
  u32(count ? *count : static_cast<std::uint32_t>(tris.size()));
  for (const Tri& t : tris) {
    for (int k = 0; k < 3; ++k) f32(0.0);
    for (const auto& v : t)
      for (int k = 0; k < 3; ++k) f32(v[k]);
    out += std::string(2, '\0');
  }
  return out;
}

std::string asciiStl(const std::vector<Tri>& tris) {
  std::ostringstream os;
  os.precision(17);
  os << "solid cube\n";
  for (const Tri& t : tris) {
    os << "  facet normal 0 0 0\n    outer loop\n";
    for (const auto& v : t) os << "      vertex " << v.x() << " " << v.y() << " " << v.z() << "\n";
    os << "    endloop\n  endfacet\n";
  }
  os << "endsolid cube\n";
  return os.str();
}

void writeFile(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) / ("mesh_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Sets (or, with nullopt, unsets) an environment variable for the scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, std::optional<std::string> value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value)
      setenv(name, value->c_str(), 1);
    else
      unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_)
      setenv(name_, old_->c_str(), 1);
    else
      unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

// A point gantry (x, y, z prismatic) whose link "tip" carries `geometry`, rotated so that
// a vertex of a box-like shape, not a face, is nearest to an axis-aligned obstacle.
std::string gantryUrdf(const std::string& geometry, const std::string& rpy = "0.3 0.5 0.7") {
  const std::string limit = "<limit lower='-1' upper='1' effort='1' velocity='1'/>";
  return "<robot name='gantry'><link name='world'/><link name='px'/><link name='py'/>"
         "<link name='tip'><visual><geometry><mesh filename='package://nowhere/visual.dae'/></geometry></visual>"
         "<collision><origin rpy='" +
         rpy + "'/><geometry>" + geometry +
         "</geometry></collision></link>"
         "<joint name='x' type='prismatic'><parent link='world'/><child link='px'/><axis xyz='1 0 0'/>" +
         limit +
         "</joint>"
         "<joint name='y' type='prismatic'><parent link='px'/><child link='py'/><axis xyz='0 1 0'/>" +
         limit +
         "</joint>"
         "<joint name='z' type='prismatic'><parent link='py'/><child link='tip'/><axis xyz='0 0 1'/>" +
         limit + "</joint></robot>";
}

std::string meshGeometry(const std::string& filename, const std::string& scale = "") {
  return "<mesh filename='" + filename + "'" + (scale.empty() ? "" : " scale='" + scale + "'") + "/>";
}

std::string loadError(const std::string& urdf, const UrdfOptions& options = {}) {
  try {
    RobotModel::fromUrdfString(urdf, options);
  } catch (const ece::Error& e) {
    return e.what();
  }
  return "<loaded>";
}

// Table (top face at z = 0) and wall (-x face at x = 0.5), as in collision_test.cpp.
Environment tableAndWall() {
  Environment env;
  Obstacle table;
  table.name = "table";
  table.X_WO.translation() = Eigen::Vector3d(0, 0, -0.5);
  table.size = Eigen::Vector3d(2, 2, 1);
  env.obstacles.push_back(table);
  Obstacle wall;
  wall.name = "wall";
  wall.X_WO.translation() = Eigen::Vector3d(0.6, 0, 0.1);
  wall.size = Eigen::Vector3d(0.2, 2, 0.2);
  env.obstacles.push_back(wall);
  return env;
}

// ---- STL ---------------------------------------------------------------------------------

TEST(Stl, BinaryAndAsciiGiveTheSameIndexedMesh) {
  const auto binary = parseStl(binaryStl(cube(0.5)), Eigen::Vector3d::Ones(), "cube.stl");
  const auto ascii = parseStl(asciiStl(cube(0.5)), Eigen::Vector3d::Ones(), "cube.stl");
  ASSERT_TRUE(binary) << binary.error();
  ASSERT_TRUE(ascii) << ascii.error();
  for (const auto* m : {&*binary, &*ascii}) {
    EXPECT_EQ(m->triangles.size(), 12u);
    EXPECT_EQ(m->vertices.size(), 8u);  // shared corners stored once
    EXPECT_EQ(m->degenerate_triangles, 0u);
  }
  EXPECT_EQ(binary->vertices, ascii->vertices);
  EXPECT_EQ(binary->triangles, ascii->triangles);
  // Keywords in capitals, several solids, '+' signs.
  std::string caps = asciiStl(cube(0.5));
  for (char& c : caps) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  const auto two = parseStl(caps +
                                "solid second\nfacet normal 0 0 1 outer loop vertex +1 0 0 vertex 0 1 0 vertex 0 0 1 "
                                "endloop endfacet endsolid",
                            Eigen::Vector3d::Ones(), "two.stl");
  ASSERT_TRUE(two) << two.error();
  EXPECT_EQ(two->triangles.size(), 13u);
}

TEST(Stl, ScaleIsAppliedPerAxisAndMayMirror) {
  const auto m = parseStl(binaryStl(cube(0.5)), Eigen::Vector3d(2, 1, 0.5), "cube.stl");
  ASSERT_TRUE(m) << m.error();
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e9);
  for (const auto& v : m->vertices) hi = hi.cwiseMax(v);
  EXPECT_TRUE(hi.isApprox(Eigen::Vector3d(1, 0.5, 0.25))) << hi.transpose();
  EXPECT_TRUE(parseStl(binaryStl(cube(0.5)), Eigen::Vector3d(-1, 1, 1), "cube.stl"));
}

TEST(Stl, ZeroAreaTrianglesAreSkippedAndCounted) {
  std::vector<Tri> tris = cube(0.5);
  tris.push_back({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(2, 2, 2)});  // collinear
  const auto m = parseStl(binaryStl(tris), Eigen::Vector3d::Ones(), "cube.stl");
  ASSERT_TRUE(m) << m.error();
  EXPECT_EQ(m->triangles.size(), 12u);
  EXPECT_EQ(m->degenerate_triangles, 1u);
  EXPECT_EQ(m->vertices.size(), 8u);
}

TEST(Stl, BadFilesNameTheProblem) {
  const std::vector<Tri> one = {cube(0.5)[0]};
  std::vector<Tri> nan_vertex = one;
  nan_vertex[0][1].x() = std::nan("");
  std::string ascii_inf = asciiStl(one);
  ascii_inf.replace(ascii_inf.find("vertex ") + 7, 4, "inf ");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {binaryStl(cube(0.5), 12).substr(0, 84 + 50 * 5),
       "binary STL header says 12 triangles (684 bytes) but the file has 334 bytes (truncated)"},
      {binaryStl(cube(0.5), 11), "binary STL header says 11 triangles (634 bytes) but the file has 684 bytes"},
      {std::string(60, '\x01'), "truncated binary STL: 60 bytes, less than its 84-byte header"},
      // A binary file whose comment begins with "solid", cut before its first NUL, reads as ASCII.
      {binaryStl(cube(0.5)).substr(0, 60), "ASCII STL line 1: the file ends without 'endsolid'"},
      {"", "truncated binary STL: 0 bytes, less than its 84-byte header"},
      {"not an STL file at all", "truncated binary STL: 22 bytes"},
      {binaryStl({}), "no triangles"},
      {"solid empty\nendsolid empty\n", "no triangles"},
      {binaryStl(nan_vertex), "triangle 0 vertex 1 is not finite (nan"},
      {ascii_inf, "triangle 0 vertex 0 is not finite (inf"},
      {binaryStl({{Eigen::Vector3d(2e6, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1)}}),
       "triangle 0 vertex 0 (2e+06 0 0, scaled) is beyond 1e+06 m"},
      {binaryStl({{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()}}),
       "its one triangle has zero area"},
      {"solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 zero\n",
       "ASCII STL line 4: expected a number, got 'zero'"},
      {"solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n", "expected 'vertex', got the end of the file"},
      {asciiStl(one).substr(0, asciiStl(one).find("endsolid")), "the file ends without 'endsolid'"},
      {"solid x\n fact normal 0 0 1\n", "ASCII STL line 2: expected 'facet' or 'endsolid', got 'fact'"},
      {asciiStl(one) + "garbage", "expected 'solid' or the end of the file, got 'garbage'"},
  };
  for (const auto& [bytes, expected] : cases) {
    const auto m = parseStl(bytes, Eigen::Vector3d::Ones(), "bad.stl");
    ASSERT_FALSE(m) << expected;
    EXPECT_NE(m.error().find(expected), std::string::npos) << "got:      " << m.error() << "\nexpected: " << expected;
  }
}

// 1-4 random edits (a byte overwritten, the rest cut off, a byte inserted).
std::string mutated(std::string b, std::mt19937_64& rng) {
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits && !b.empty(); ++e) {
    const std::size_t at = rng() % b.size();
    switch (rng() % 3) {
      case 0: b[at] = static_cast<char>(rng()); break;
      case 1: b.resize(at); break;
      default: b.insert(at, 1, static_cast<char>(rng())); break;
    }
  }
  return b;
}

// A mutant loads as a well-formed mesh or fails with a reason; counts the loaded ones.
void expectMeshOrReason(const ece::Result<TriangleMesh>& m, int* loaded) {
  if (m) {
    ++*loaded;
    for (const auto& t : m->triangles)
      for (std::uint32_t v : t) ASSERT_LT(v, m->vertices.size());
  } else {
    EXPECT_FALSE(m.error().empty());
  }
}

TEST(Stl, MutatedFilesNeverCrash) {
  const std::string binary = binaryStl(cube(0.5)), ascii = asciiStl(cube(0.5));
  std::mt19937_64 rng(3);
  int loaded = 0;
  for (int i = 0; i < 3000; ++i)
    expectMeshOrReason(parseStl(mutated(i % 2 ? binary : ascii, rng), Eigen::Vector3d::Ones(), "mutated.stl"), &loaded);
  EXPECT_GT(loaded, 0);
}

// ---- COLLADA, OBJ, PLY (assimp) -------------------------------------------------------------

namespace {
// A cube of half-edge h centred at the origin as OBJ quads (assimp triangulates them).
std::string objCube(double h) {
  std::ostringstream os;
  os << "# cube\no cube\n";
  for (int i = 0; i < 8; ++i) os << "v " << (i & 1 ? h : -h) << " " << (i & 2 ? h : -h) << " " << (i & 4 ? h : -h) << "\n";
  // 1-based; each face counter-clockwise seen from outside.
  os << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  return os.str();
}

// One triangle authored in millimetres (<unit meter="0.001">), Z_UP, placed by its node 100 mm
// up: in metres and with z kept as z, its vertices are (0,0,0.1), (0.05,0,0.1), (0,0.02,0.13).
std::string colladaTriangle(const std::string& up_axis) {
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="millimeter" meter="0.001"/><up_axis>)" +
         up_axis + R"(</up_axis></asset>
  <library_geometries>
    <geometry id="tri" name="tri"><mesh>
      <source id="tri-pos">
        <float_array id="tri-pos-array" count="9">0 0 0  50 0 0  0 20 30</float_array>
        <technique_common><accessor source="#tri-pos-array" count="3" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common>
      </source>
      <vertices id="tri-vtx"><input semantic="POSITION" source="#tri-pos"/></vertices>
      <triangles count="1"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>0 1 2</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene"><node id="n" name="n"><translate>0 0 100</translate>
      <instance_geometry url="#tri"/></node></visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";
}

Eigen::AlignedBox3d bounds(const TriangleMesh& m) {
  Eigen::AlignedBox3d b;
  for (const auto& v : m.vertices) b.extend(v);
  return b;
}
}  // namespace

TEST(AssimpMesh, ObjQuadsAreTriangulatedAndScaled) {
  const fs::path dir = freshDir("obj");
  writeFile(dir / "cube.obj", objCube(0.05));
  const auto m = loadMesh((dir / "cube.obj").string(), Eigen::Vector3d(2, 1, 1), 0);
  ASSERT_TRUE(m) << m.error();
  EXPECT_EQ(m->triangles.size(), 12u);
  EXPECT_EQ(m->vertices.size(), 8u);
  EXPECT_TRUE(bounds(*m).min().isApprox(Eigen::Vector3d(-0.1, -0.05, -0.05), 1e-6));
  EXPECT_TRUE(bounds(*m).max().isApprox(Eigen::Vector3d(0.1, 0.05, 0.05), 1e-6));
  // The same cube as STL, through our parser: the same vertex set.
  writeFile(dir / "cube.stl", binaryStl(cube(0.05)));
  const auto stl = loadMesh((dir / "cube.stl").string(), Eigen::Vector3d(2, 1, 1), 0);
  ASSERT_TRUE(stl);
  EXPECT_TRUE(bounds(*stl).isApprox(bounds(*m), 1e-6));
  // Through a URDF, as a link's collision geometry.
  EXPECT_EQ(RobotModel::fromUrdfString(gantryUrdf(meshGeometry("cube.obj")), {.base_dir = dir.string()}).loadSummary(),
            "gantry: 1 link with collision geometry, 1 mesh (12 triangles), 0 dropped");
}

// COLLADA's documented semantics: <unit meter> converts to metres, a node's transform places
// its geometry. Robot descriptions are Z-up whatever up_axis says (ROS tools keep the
// authored axes), so Y_UP and Z_UP files give the same triangle.
TEST(AssimpMesh, ColladaUnitsAndNodeTransformsApplyAndTheAuthoredAxesStay) {
  const fs::path dir = freshDir("dae");
  for (const std::string up : {"Z_UP", "Y_UP"}) {
    writeFile(dir / ("tri_" + up + ".dae"), colladaTriangle(up));
    const auto m = loadMesh((dir / ("tri_" + up + ".dae")).string(), Eigen::Vector3d::Ones(), 0);
    ASSERT_TRUE(m) << m.error();
    ASSERT_EQ(m->triangles.size(), 1u) << up;
    std::vector<Eigen::Vector3d> got;
    for (std::uint32_t v : m->triangles[0]) got.push_back(m->vertices[v]);
    const std::vector<Eigen::Vector3d> want{{0, 0, 0.1}, {0.05, 0, 0.1}, {0, 0.02, 0.13}};
    for (const auto& w : want) {
      bool found = false;
      for (const auto& g : got) found = found || (g - w).norm() < 1e-6;
      EXPECT_TRUE(found) << up << ": no vertex at " << w.transpose();
    }
  }
}

TEST(AssimpMesh, PlyLoadsAndBadFilesNameTheProblem) {
  const fs::path dir = freshDir("ply");
  writeFile(dir / "tet.ply",
            "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
            "0 0 0\n0.1 0 0\n0 0.1 0\n0 0 0.1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  const auto tet = loadMesh((dir / "tet.ply").string(), Eigen::Vector3d::Ones(), 0);
  ASSERT_TRUE(tet) << tet.error();
  EXPECT_EQ(tet->triangles.size(), 4u);

  writeFile(dir / "empty.obj", "# nothing\n");
  writeFile(dir / "lines.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n");
  writeFile(dir / "nan.obj", "v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n");
  writeFile(dir / "garbage.dae", "<COLLADA/>");
  // One corrupted character in the index list: assimp 5.2.5 allocates until std::bad_alloc.
  // It reads in a child process with a memory limit, so the error comes back, not the failure.
  std::string runaway = colladaTriangle("Z_UP");
  runaway.replace(runaway.find("<p>0 1 2</p>"), 12, "<p>0)1 2</p>");
  writeFile(dir / "runaway.dae", runaway);
  const std::string d = dir.string();
  for (const auto& [file, expected] : std::vector<std::pair<std::string, std::string>>{
           {"empty.obj", d + "/empty.obj: "},
           {"lines.obj", d + "/lines.obj: "},
           {"nan.obj", d + "/nan.obj: "},
           {"garbage.dae", d + "/garbage.dae: "},
           {"runaway.dae", d + "/runaway.dae: assimp ran out of memory reading it (malformed?)"},
           {"missing.dae", d + "/missing.dae: cannot read (no such file)"},
           {"arm.3ds", "unsupported mesh format '.3ds' (STL, COLLADA .dae, OBJ, PLY)"}}) {
    const auto m = loadMesh(d + "/" + file, Eigen::Vector3d::Ones(), 0);
    ASSERT_FALSE(m) << file;
    EXPECT_EQ(m.error().rfind(expected, 0), 0u) << file << ": " << m.error();
    if (expected.back() == ' ') {
      EXPECT_GT(m.error().size(), expected.size()) << file << ": no reason given";
    }
  }
  writeFile(dir / "big.obj", objCube(0.05));
  EXPECT_EQ(loadMesh(d + "/big.obj", Eigen::Vector3d::Ones(), 10).error(),
            d + "/big.obj: " + std::to_string(fs::file_size(dir / "big.obj")) + " bytes, more than max_mesh_bytes = 10");
}

TEST(AssimpMesh, MutatedFilesNeverCrash) {
  const fs::path dir = freshDir("mutated");
  const std::vector<std::pair<std::string, std::string>> seeds{{"m.obj", objCube(0.05)},
                                                               {"m.dae", colladaTriangle("Z_UP")}};
  std::mt19937_64 rng(5);
  int loaded = 0;
  for (int i = 0; i < 400; ++i) {
    const auto& [name, text] = seeds[static_cast<std::size_t>(i % 2)];
    writeFile(dir / name, mutated(text, rng));
    expectMeshOrReason(loadMesh((dir / name).string(), Eigen::Vector3d::Ones(), 0), &loaded);
  }
  EXPECT_GT(loaded, 0);
}

// ---- mesh paths ----------------------------------------------------------------------------

TEST(MeshPath, AbsoluteRelativeFileAndPackage) {
  const fs::path root = freshDir("paths");
  writeFile(root / "share" / "mypkg" / "meshes" / "cube.stl", binaryStl(cube(0.5)));
  const std::string share = (root / "share").string(), file = (root / "share/mypkg/meshes/cube.stl").string();
  EXPECT_EQ(resolveMeshPath(file, "", {}).value(), file);
  EXPECT_EQ(resolveMeshPath("file://" + file, "", {}).value(), file);
  EXPECT_EQ(resolveMeshPath("meshes/cube.stl", share + "/mypkg", {}).value(), file);
  EXPECT_EQ(resolveMeshPath("../meshes/./cube.stl", share + "/mypkg/meshes", {}).value(), file);
  EXPECT_EQ(resolveMeshPath("package://mypkg/meshes/cube.stl", "", {"/nonexistent", share}).value(), file);
  // A search directory that is the package itself.
  EXPECT_EQ(resolveMeshPath("package://mypkg/meshes/cube.stl", "", {share + "/mypkg/"}).value(), file);

  const auto missing = resolveMeshPath("package://otherpkg/cube.stl", "", {"/nonexistent", share});
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error(), "package 'otherpkg' has no 'cube.stl': tried /nonexistent/otherpkg/cube.stl, " + share +
                                 "/otherpkg/cube.stl");
  EXPECT_NE(resolveMeshPath("package://mypkg/x.stl", "", {}).error().find("no package search path"), std::string::npos);
  EXPECT_EQ(resolveMeshPath("package://mypkg", "", {share}).error(), "'package://mypkg' is not package://PACKAGE/PATH");
  EXPECT_EQ(resolveMeshPath("http://example.com/x.stl", "", {}).error(),
            "unsupported URI scheme 'http://' (only file://, package:// and file paths)");
  EXPECT_NE(
      resolveMeshPath("meshes/cube.stl", "", {}).error().find("relative path 'meshes/cube.stl' and no base directory"),
      std::string::npos);
}

TEST(MeshPath, SearchPathsFromOptionsThenEnvironment) {
  ScopedEnv ece("ECE_PACKAGE_PATH", "/a::/b");
  ScopedEnv ros("ROS_PACKAGE_PATH", "/opt/ros/share");
  EXPECT_EQ(packageSearchPaths({"/first", ""}), (std::vector<std::string>{"/first", "/a", "/b", "/opt/ros/share"}));
  ScopedEnv no_ece("ECE_PACKAGE_PATH", std::nullopt);
  ScopedEnv no_ros("ROS_PACKAGE_PATH", std::nullopt);
  EXPECT_TRUE(packageSearchPaths({}).empty());
}

// ---- URDF loading --------------------------------------------------------------------------

TEST(MeshUrdf, PandaLoadsItsMeshesWithAReportLinePerLink) {
  const auto m = RobotModel::fromUrdfFile(kPanda + "panda_arm_meshes.urdf");
  EXPECT_EQ(m.loadSummary(), "panda: 8 links with collision geometry, 8 meshes (2100 triangles), 0 dropped");
  const auto lines = m.loadReport().lines();
  ASSERT_EQ(lines.size(), m.links().size());
  ASSERT_EQ(m.loadReport().links.size(), m.links().size());
  int mesh_links = 0;
  for (std::size_t i = 0; i < m.links().size(); ++i) {
    const Link& l = m.links()[i];
    EXPECT_EQ(lines[i].rfind(l.name + ": ", 0), 0u) << lines[i];
    if (l.collision.empty()) {
      EXPECT_EQ(lines[i], l.name + ": no collision geometry");
      continue;
    }
    ++mesh_links;
    ASSERT_EQ(l.collision.size(), 1u) << l.name;
    const CollisionShape& s = l.collision[0];
    EXPECT_EQ(s.kind, CollisionShape::Kind::kMesh);
    ASSERT_TRUE(s.mesh);
    EXPECT_GT(s.mesh->triangles.size(), 100u) << l.name;
    EXPECT_TRUE(fs::path(s.mesh->file).is_absolute()) << s.mesh->file;
    EXPECT_EQ(s.mesh_filename, "meshes/collision/" + l.name.substr(std::string("panda_").size()) + ".stl");
    EXPECT_EQ(lines[i], l.name + ": 1 mesh (" + std::to_string(s.mesh->triangles.size()) +
                            " triangles: " + s.mesh_filename + ")");
  }
  EXPECT_EQ(mesh_links, 8);
  EXPECT_EQ(lines.back(), "panda_link8: no collision geometry");
  EXPECT_EQ(RobotModel::fromUrdfFile(kPanda + "panda_arm.urdf").loadSummary(),
            "panda: 9 links with collision geometry, 58 spheres, 0 dropped");
}

TEST(MeshUrdf, PackageUrisResolveThroughOptionsAndEnvironment) {
  std::ifstream in(kPanda + "panda_arm_meshes.urdf");
  std::string urdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (std::size_t at; (at = urdf.find("\"meshes/collision/")) != std::string::npos;)
    urdf.replace(at, 1, "\"package://panda/");
  ScopedEnv no_ece("ECE_PACKAGE_PATH", std::nullopt);
  ScopedEnv no_ros("ROS_PACKAGE_PATH", std::nullopt);
  const std::string robots = std::string(ECE_SHARED_DIR) + "/data/robots";
  const std::string summary = "panda: 8 links with collision geometry, 8 meshes (2100 triangles), 0 dropped";
  EXPECT_EQ(RobotModel::fromUrdfString(urdf, {.package_paths = {robots}}).loadSummary(), summary);  // D/PKG/rest
  EXPECT_EQ(RobotModel::fromUrdfString(urdf, {.package_paths = {kPanda}}).loadSummary(), summary);  // D == PKG
  const std::string none = loadError(urdf);
  EXPECT_EQ(none.rfind("link 'panda_link0' collision 0: mesh 'package://panda/meshes/collision/link0.stl': package "
                       "'panda': no package search path",
                       0),
            0u)
      << none;
  {
    ScopedEnv ece("ECE_PACKAGE_PATH", "/nonexistent:" + robots);
    EXPECT_EQ(RobotModel::fromUrdfString(urdf).loadSummary(), summary);
  }
  {
    ScopedEnv ros("ROS_PACKAGE_PATH", robots);
    EXPECT_EQ(RobotModel::fromUrdfString(urdf).loadSummary(), summary);
  }
  const std::string wrong = loadError(urdf, {.package_paths = {"/nonexistent"}});
  EXPECT_NE(wrong.find("tried /nonexistent/panda/meshes/collision/link0.stl"), std::string::npos) << wrong;
}

TEST(MeshUrdf, RelativePathsNeedABaseDirectory) {
  const fs::path dir = freshDir("relative");
  writeFile(dir / "meshes" / "cube.stl", binaryStl(cube(0.05)));
  const std::string urdf = gantryUrdf(meshGeometry("meshes/cube.stl"));
  writeFile(dir / "gantry.urdf", urdf);
  EXPECT_EQ(RobotModel::fromUrdfFile((dir / "gantry.urdf").string()).loadSummary(),
            "gantry: 1 link with collision geometry, 1 mesh (12 triangles), 0 dropped");
  EXPECT_EQ(RobotModel::fromUrdfString(urdf, {.base_dir = dir.string()}).loadSummary(),
            "gantry: 1 link with collision geometry, 1 mesh (12 triangles), 0 dropped");
  EXPECT_EQ(loadError(urdf),
            "link 'tip' collision 0: mesh 'meshes/cube.stl': relative path 'meshes/cube.stl' and no "
            "base directory (UrdfOptions::base_dir; fromUrdfFile uses the URDF's folder)");
  EXPECT_EQ(loadError(gantryUrdf(meshGeometry("file://" + (dir / "meshes/cube.stl").string()))), "<loaded>");
}

TEST(MeshUrdf, MeshesThatCannotBeLoadedAreErrorsNamingLinkIndexAndFile) {
  const fs::path dir = freshDir("bad");
  const std::string d = dir.string();
  writeFile(dir / "truncated.stl", binaryStl(cube(0.05)).substr(0, 300));
  writeFile(dir / "mismatch.stl", binaryStl(cube(0.05), 13));
  std::vector<Tri> nan = cube(0.05);
  nan[3][2].z() = std::numeric_limits<double>::quiet_NaN();
  writeFile(dir / "nan.stl", binaryStl(nan));
  writeFile(dir / "garbage.stl", "solid x\nthis is not an STL file\n");
  writeFile(dir / "empty.stl", binaryStl({}));
  writeFile(dir / "big.stl", binaryStl(cube(0.05)));
  writeFile(dir / "arm.dae", "<COLLADA/>");
  writeFile(dir / "good.stl", binaryStl(cube(0.05)));
  fs::create_directories(dir / "folder.stl");
  // The mesh is the link's second <collision>: the index names it.
  auto urdf = [](const std::string& geometry) {
    return "<robot name='r'><link name='base'/><link name='l1'>"
           "<collision><geometry><sphere radius='0.1'/></geometry></collision>"
           "<collision><geometry>" +
           geometry +
           "</geometry></collision></link>"
           "<joint name='j' type='revolute'><parent link='base'/><child link='l1'/><axis xyz='0 0 1'/>"
           "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>";
  };
  const std::string at = "link 'l1' collision 1: mesh '";
  const std::vector<std::tuple<std::string, std::string, UrdfOptions>> cases = {
      {"truncated.stl",
       "truncated.stl': " + d +
           "/truncated.stl: binary STL header says 12 triangles (684 bytes) but the file has 300 bytes (truncated)",
       {}},
      {"mismatch.stl", "mismatch.stl': " + d + "/mismatch.stl: binary STL header says 13 triangles", {}},
      {"nan.stl", "nan.stl': " + d + "/nan.stl: triangle 3 vertex 2 is not finite (", {}},
      {"garbage.stl",
       "garbage.stl': " + d + "/garbage.stl: ASCII STL line 2: expected 'facet' or 'endsolid', got 'this'",
       {}},
      {"empty.stl", "empty.stl': " + d + "/empty.stl: no triangles", {}},
      {"missing.stl", "missing.stl': " + d + "/missing.stl: cannot read (no such file)", {}},
      {"folder.stl", "folder.stl': " + d + "/folder.stl: cannot read (a directory, not a file)", {}},
      {"big.stl", "big.stl': " + d + "/big.stl: 684 bytes, more than max_mesh_bytes = 100", {.max_mesh_bytes = 100}},
      {"arm.dae", "arm.dae': " + d + "/arm.dae: ", {}},
      {"arm.3ds", "arm.3ds': unsupported mesh format '.3ds' (STL, COLLADA .dae, OBJ, PLY)", {}},
      {"noextension", "noextension': unsupported mesh format (no extension) (STL, COLLADA .dae, OBJ, PLY)", {}},
  };
  for (auto [file, expected, options] : cases) {
    options.base_dir = d;
    const std::string error = loadError(urdf(meshGeometry(file)), options);
    EXPECT_EQ(error.rfind(at + expected, 0), 0u) << "got:      " << error << "\nexpected: " << at << expected;
  }
  UrdfOptions in_dir;
  in_dir.base_dir = d;
  EXPECT_EQ(loadError(urdf(meshGeometry("good.stl")), in_dir), "<loaded>");
  EXPECT_EQ(loadError(urdf(meshGeometry("good.stl", "0 1 1")), in_dir),
            "link 'l1' collision 1: mesh scale 0 1 1 has a zero entry");
  EXPECT_EQ(loadError(urdf(meshGeometry("good.stl", "1 nan 1")), in_dir),
            "link 'l1' collision 1: mesh scale is not finite (1 nan 1)");
  EXPECT_EQ(loadError(urdf(meshGeometry("good.stl", "1e7 1 1")), in_dir),
            "link 'l1' collision 1: mesh scale 1e+07 1 1 is beyond 1e+06");
  // Visual meshes are not loaded: a missing or unsupported one is no error.
  EXPECT_EQ(loadError(gantryUrdf("<sphere radius='0.1'/>")), "<loaded>");
}

TEST(MeshUrdf, LinksNamingOneFileAndScaleShareItsTriangles) {
  const fs::path dir = freshDir("shared");
  std::vector<Tri> tris = cube(0.5);
  tris.push_back({Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()});
  writeFile(dir / "cube.stl", binaryStl(tris));
  const std::string limit = "<limit lower='-1' upper='1' effort='1' velocity='1'/>";
  const std::string urdf =
      "<robot name='two'><link name='a'><collision><geometry>" + meshGeometry("cube.stl", "0.1 0.1 0.1") +
      "</geometry></collision></link><link name='b'><collision><geometry>" + meshGeometry("cube.stl", "0.1 0.1 0.1") +
      "</geometry></collision><collision><geometry>" + meshGeometry("cube.stl", "0.2 0.1 0.1") +
      "</geometry></collision></link><joint name='j' type='revolute'><parent link='a'/><child link='b'/>"
      "<axis xyz='0 0 1'/>" +
      limit + "</joint></robot>";
  const auto m = RobotModel::fromUrdfString(urdf, {.base_dir = dir.string()});
  EXPECT_EQ(m.links()[0].collision[0].mesh, m.links()[1].collision[0].mesh);
  EXPECT_NE(m.links()[1].collision[0].mesh, m.links()[1].collision[1].mesh);
  EXPECT_EQ(m.loadReport().lines()[1], "b: 2 meshes (24 triangles, 2 of zero area skipped: cube.stl, cube.stl)");
  EXPECT_EQ(m.loadSummary(),
            "two: 2 links with collision geometry, 3 meshes (36 triangles, 3 of zero area skipped), 0 dropped");
}

// ---- meshes in the collision checker -------------------------------------------------------

class MeshCube : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = freshDir("cube");
    writeFile(dir_ / "unit_cube.stl", binaryStl(cube(0.5)));
    mesh_ = std::make_shared<const RobotModel>(RobotModel::fromUrdfString(
        gantryUrdf(meshGeometry("unit_cube.stl", "0.1 0.1 0.1")), {.base_dir = dir_.string()}));
    box_ = std::make_shared<const RobotModel>(RobotModel::fromUrdfString(gantryUrdf("<box size='0.1 0.1 0.1'/>")));
    ASSERT_EQ(mesh_->links()[3].collision.at(0).kind, CollisionShape::Kind::kMesh);
  }
  fs::path dir_;
  std::shared_ptr<const RobotModel> mesh_, box_;
};

// The same cube as a mesh and as a box: FCL gives the same distances and nearest points
// (world frame) for both, and so the checker the same validity and contact state.
TEST_F(MeshCube, MeshAndBoxOfTheSameCubeAgree) {
  CollisionChecker cm(mesh_, tableAndWall(), {"tip"}, 0.01), cb(box_, tableAndWall(), {"tip"}, 0.01);
  const int tip = box_->linkIndex("tip");
  const int table_top = 4, wall_side = 6 + 1;
  Eigen::Vector3d pr, pe;
  bool pen = false;
  // Heights 5 mm above the table and beside the wall, from the box's distances.
  const double dz = cb.linkSurfaceDistance(Eigen::Vector3d(0, 0, 0.3), tip, table_top, &pr, &pe, &pen);
  const double dx = cb.linkSurfaceDistance(Eigen::Vector3d(0, 0, 0.1), tip, wall_side, &pr, &pe, &pen);
  const double z_touch = 0.3 - dz + 0.005, x_touch = 0.0 + dx - 0.005;
  std::vector<Eigen::Vector3d> qs = {{0, 0, 0.3},           {0, 0, z_touch},        {x_touch, 0, 0.1},
                                     {x_touch, 0, z_touch}, {0, 0, z_touch - 0.01}, {x_touch + 0.01, 0, 0.1}};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (int i = 0; i < 300; ++i) qs.emplace_back(0.3 + u(rng), u(rng), 0.15 + u(rng));
  int contacts = 0, penetrations = 0;
  for (const Eigen::Vector3d& q : qs) {
    const StateCheck sm = cm.check(q), sb = cb.check(q);
    ASSERT_EQ(sm.reason, sb.reason) << q.transpose();
    ASSERT_EQ(sm.contact, sb.contact) << q.transpose();
    penetrations += sb.reason == Validity::kPenetration;
    for (std::size_t k = 0; k < sb.contact.contacts.size(); ++k) {
      ++contacts;
      EXPECT_LT((sm.contact.contacts[k].p_robot_W - sb.contact.contacts[k].p_robot_W).norm(), 1e-6) << q.transpose();
      EXPECT_NEAR(sm.contact.contacts[k].distance, sb.contact.contacts[k].distance, 1e-6);
      EXPECT_EQ(sm.contact.contacts[k].normal_W, sb.contact.contacts[k].normal_W);
    }
    for (int surface : {table_top, wall_side}) {
      Eigen::Vector3d prm, pem, prb, peb;
      bool penm = false, penb = false;
      const double dm = cm.linkSurfaceDistance(q, tip, surface, &prm, &pem, &penm);
      const double db = cb.linkSurfaceDistance(q, tip, surface, &prb, &peb, &penb);
      ASSERT_EQ(penm, penb) << q.transpose();
      EXPECT_NEAR(dm, db, 1e-6) << q.transpose();
      if (!penb) {
        EXPECT_LT((prm - prb).norm(), 1e-6) << q.transpose();
        EXPECT_LT((pem - peb).norm(), 1e-6) << q.transpose();
      }
    }
  }
  EXPECT_GT(contacts, 3);
  EXPECT_GT(penetrations, 3);
  // The hand-picked ones: one contact on the table top, one beside the wall, both at a corner.
  EXPECT_EQ(cm.check(qs[1]).contact.toString(*mesh_, cm.environment()), "{(tip, table/+z)}");
  EXPECT_EQ(cm.check(qs[2]).contact.toString(*mesh_, cm.environment()), "{(tip, wall/-x)}");
  EXPECT_TRUE(cm.check(qs[2]).contact.contacts[0].normal_W.isApprox(-Eigen::Vector3d::UnitX()));
  EXPECT_EQ(cm.check(qs[3]).contact.toString(*mesh_, cm.environment()), "{(tip, table/+z), (tip, wall/-x)}");
  EXPECT_EQ(cm.check(qs[4]).reason, Validity::kPenetration);
  CollisionChecker not_sensing(mesh_, tableAndWall(), {}, 0.01);
  EXPECT_EQ(not_sensing.check(qs[1]).reason, Validity::kNonSensingContact);
}

// The decision in collision.hpp, pinned: a mesh is a surface. An obstacle inside the closed
// mesh, touching no triangle, is as far as the nearest triangle; the box primitive of the
// same cube contains it.
TEST_F(MeshCube, AnObstacleInsideTheMeshIsNotAPenetration) {
  Environment pebble;
  Obstacle o;
  o.name = "pebble";
  o.X_WO.translation() = Eigen::Vector3d(0.2, 0.1, 0.3);
  o.size = Eigen::Vector3d::Constant(0.01);
  pebble.obstacles.push_back(o);
  CollisionChecker cm(mesh_, pebble, {"tip"}, 0.005), cb(box_, pebble, {"tip"}, 0.005);
  const Eigen::Vector3d q(0.2, 0.1, 0.3);
  EXPECT_EQ(cb.check(q).reason, Validity::kPenetration);
  EXPECT_TRUE(cm.check(q).valid());
  Eigen::Vector3d pr, pe;
  bool pen = true;
  EXPECT_GT(cm.linkSurfaceDistance(q, mesh_->linkIndex("tip"), 0, &pr, &pe, &pen), 0.03);
  EXPECT_FALSE(pen);
  // Moved (along -x) to where the box first touches the pebble, and 2 mm back in: the
  // pebble, 10 mm wide, cannot lie inside, so the cube's surface cuts it.
  double free_x = 0.0, hit_x = 0.2;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (free_x + hit_x);
    (cb.check(Eigen::Vector3d(mid, 0.1, 0.3)).reason == Validity::kPenetration ? hit_x : free_x) = mid;
  }
  EXPECT_EQ(cm.check(Eigen::Vector3d(hit_x + 0.002, 0.1, 0.3)).reason, Validity::kPenetration);
  EXPECT_NE(cm.check(Eigen::Vector3d(free_x - 0.02, 0.1, 0.3)).reason, Validity::kPenetration);
}

TEST_F(MeshCube, ClonesShareTheMeshAndAgreeAcrossThreads) {
  const CollisionChecker prototype(mesh_, tableAndWall(), {"tip"}, 0.01);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  std::vector<Eigen::Vector3d> qs;
  for (int i = 0; i < 400; ++i) qs.emplace_back(0.3 + u(rng), u(rng), 0.15 + u(rng));
  std::vector<Validity> expected;
  CollisionChecker serial = prototype.clone();
  for (const auto& q : qs) expected.push_back(serial.check(q).reason);
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      CollisionChecker mine = prototype.clone();  // clones made while others check
      for (std::size_t i = 0; i < qs.size(); ++i) mismatches[t] += mine.check(qs[i]).reason != expected[i];
    });
  }
  for (auto& th : threads) th.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
}

// Planar arm of collision_test.cpp's FoldedArmIsASelfCollision with its last link a mesh bar:
// mesh-vs-capsule self-collision and the adjacency / reference exemptions work as for
// primitives.
TEST(MeshSelfCollision, FoldedArmWithAMeshLink) {
  const fs::path dir = freshDir("folder");
  writeFile(dir / "bar.stl", asciiStl(cube(0.5)));
  const std::string limit = "<limit lower='-2.8' upper='2.8' effort='1' velocity='1'/>";
  const std::string urdf =
      "<robot name='folder'>"
      "<link name='base'><collision><origin xyz='0 0 -0.3'/><geometry><box size='0.1 0.1 0.1'/></geometry></collision>"
      "</link>"
      "<link name='l1'><collision name='l1_capsule'><origin xyz='0.25 0 0' rpy='0 1.5708 0'/><geometry>"
      "<cylinder radius='0.05' length='0.4'/></geometry></collision></link>"
      "<link name='l2'><collision name='l2_capsule'><origin xyz='0.25 0 0' rpy='0 1.5708 0'/><geometry>"
      "<cylinder radius='0.05' length='0.4'/></geometry></collision></link>"
      "<link name='l3'><collision><origin xyz='0.25 0 0'/><geometry>" +
      meshGeometry("bar.stl", "0.5 0.1 0.1") +
      "</geometry></collision></link>"
      "<joint name='j1' type='revolute'><parent link='base'/><child link='l1'/><axis xyz='0 1 0'/>" +
      limit +
      "</joint>"
      "<joint name='j2' type='revolute'><parent link='l1'/><child link='l2'/><origin xyz='0.5 0 0'/><axis xyz='0 1 "
      "0'/>" +
      limit +
      "</joint>"
      "<joint name='j3' type='revolute'><parent link='l2'/><child link='l3'/><origin xyz='0.5 0 0'/><axis xyz='0 1 "
      "0'/>" +
      limit + "</joint></robot>";
  auto model = std::make_shared<const RobotModel>(RobotModel::fromUrdfString(urdf, {.base_dir = dir.string()}));
  CollisionChecker c(model, Environment{}, {}, 0.01);
  std::set<std::pair<std::string, std::string>> pairs;
  for (const auto& [a, b] : c.selfCollisionPairs()) pairs.insert({model->links()[a].name, model->links()[b].name});
  EXPECT_EQ(pairs, (std::set<std::pair<std::string, std::string>>{{"base", "l2"}, {"base", "l3"}, {"l1", "l3"}}));
  EXPECT_TRUE(c.check(Eigen::Vector3d(0, 0, 0)).valid());
  EXPECT_TRUE(c.check(Eigen::Vector3d(0, 1.2, 0)).valid());
  EXPECT_EQ(c.check(Eigen::Vector3d(0, -2.5, -2.5)).reason, Validity::kSelfCollision);
  EXPECT_EQ(c.clone().check(Eigen::Vector3d(0, -2.5, -2.5)).reason, Validity::kSelfCollision);
}

// ---- the Panda with meshes -----------------------------------------------------------------

class PandaMeshes : public ::testing::Test {
 protected:
  void SetUp() override {
    mesh_ = std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(kPanda + "panda_arm_meshes.urdf"));
    spheres_ = std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(kPanda + "panda_arm.urdf"));
    q_.resize(7);
    q_ << 0, 0.3, 0, -1.5, 0, 1.8, 0.8;  // reaching forward (+x)
  }
  // The mesh vertex farthest along +x at q_, and its link.
  double reachX(int* link) const {
    const auto X_WL = mesh_->forwardKinematics(q_);
    double best = -1e9;
    for (std::size_t l = 0; l < mesh_->links().size(); ++l)
      for (const auto& s : mesh_->links()[l].collision)
        for (const auto& v : s.mesh->vertices) {
          const double x = (X_WL[l] * (s.X_LS * v)).x();
          if (x > best) {
            best = x;
            *link = static_cast<int>(l);
          }
        }
    return best;
  }
  static Environment wallAt(double x_face) {
    Environment env;
    Obstacle wall;
    wall.name = "wall";
    wall.X_WO.translation() = Eigen::Vector3d(x_face + 0.1, 0, 0.5);
    wall.size = Eigen::Vector3d(0.2, 2, 2);
    env.obstacles.push_back(wall);
    return env;
  }
  std::shared_ptr<const RobotModel> mesh_, spheres_;
  Eigen::VectorXd q_;
};

// A wall just inside, just beyond and clear of the arm's mesh: penetration, a contact (not
// allowed for a non-sensing link; for a sensing one, with the wall face's normal), free.
// With the meshes ignored all three would be valid and free.
TEST_F(PandaMeshes, AWallTouchesTheArmThroughItsMesh) {
  int link = -1;
  const double reach = reachX(&link);
  ASSERT_EQ(mesh_->links()[static_cast<std::size_t>(link)].name, "panda_link6");
  std::vector<std::string> all;
  for (const Link& l : mesh_->links()) all.push_back(l.name);
  EXPECT_EQ(CollisionChecker(mesh_, wallAt(reach - 0.002), {}, 0.01).check(q_).reason, Validity::kPenetration);
  EXPECT_EQ(CollisionChecker(mesh_, wallAt(reach + 0.004), {}, 0.01).check(q_).reason, Validity::kNonSensingContact);
  CollisionChecker sensing(mesh_, wallAt(reach + 0.004), all, 0.01);
  const StateCheck s = sensing.check(q_);
  ASSERT_TRUE(s.valid()) << toString(s.reason);
  bool found = false;
  for (const Contact& c : s.contact.contacts) {
    EXPECT_EQ(sensing.environment().surfaceName(c.surface), "wall/-x");
    EXPECT_TRUE(c.normal_W.isApprox(-Eigen::Vector3d::UnitX()));
    if (c.link == link) {
      found = true;
      EXPECT_NEAR(c.distance, 0.004, 1e-6);
      EXPECT_NEAR(c.p_robot_W.x(), reach, 1e-6);
    }
  }
  EXPECT_TRUE(found) << s.contact.toString(*mesh_, sensing.environment());
  const StateCheck clear = CollisionChecker(mesh_, wallAt(reach + 0.02), {}, 0.01).check(q_);
  EXPECT_TRUE(clear.valid());
  EXPECT_TRUE(clear.contact.empty());
}

// A pebble at a corner of the base plate that the sphere model leaves uncovered: only the
// mesh model collides with it.
TEST_F(PandaMeshes, APebbleOnlyTheMeshTouches) {
  const auto X_WL = spheres_->forwardKinematics(q_);
  const CollisionShape& base = mesh_->links()[0].collision.at(0);
  double clearance = -1;
  Eigen::Vector3d corner = Eigen::Vector3d::Zero();
  for (const auto& v : base.mesh->vertices) {
    const Eigen::Vector3d p = base.X_LS * v;  // link 0 is the world frame
    double c = 1e9;
    for (std::size_t l = 0; l < spheres_->links().size(); ++l)
      for (const auto& s : spheres_->links()[l].collision)
        c = std::min(c, (p - X_WL[l] * s.X_LS.translation()).norm() - s.size[0]);
    if (c > clearance) {
      clearance = c;
      corner = p;
    }
  }
  ASSERT_GT(clearance, 0.015);
  Environment pebble;
  Obstacle o;
  o.name = "pebble";
  o.X_WO.translation() = corner;
  o.size = Eigen::Vector3d::Constant(0.004);
  pebble.obstacles.push_back(o);
  EXPECT_EQ(CollisionChecker(mesh_, pebble, {}, 0.005).check(q_).reason, Validity::kPenetration);
  const StateCheck s = CollisionChecker(spheres_, pebble, {}, 0.005).check(q_);
  EXPECT_TRUE(s.valid()) << toString(s.reason);
  EXPECT_TRUE(s.contact.empty());
}

}  // namespace
