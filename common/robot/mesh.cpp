#include "common/robot/mesh.hpp"

#include "common/core/file.hpp"
#include "common/core/format.hpp"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <Eigen/Geometry>
#include <assimp/Importer.hpp>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string_view>
#include <unordered_map>

namespace ece::robot {
namespace {

namespace fs = std::filesystem;

// As robot_model.cpp's limit on lengths: beyond it a coordinate is nonsense [m].
constexpr double kMaxCoordinate = 1e6;
constexpr std::size_t kBinaryHeaderBytes = 84;    // 80-byte comment + uint32 triangle count
constexpr std::size_t kBinaryTriangleBytes = 50;  // normal, 3 vertices (float32 x 12), uint16

using Triangle = std::array<Eigen::Vector3d, 3>;

std::uint32_t readU32(const char* p) {  // little-endian, whatever the host
  unsigned char b[4];
  std::memcpy(b, p, 4);
  return std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 | std::uint32_t(b[3]) << 24;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

// A token for an error message: bounded, printable (the bytes may be anything).
std::string quote(std::string_view token) {
  std::string out = "'";
  for (std::size_t i = 0; i < token.size() && i < 40; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    out += std::isprint(c) ? static_cast<char>(c) : '?';
  }
  return out + (token.size() > 40 ? "...'" : "'");
}

std::string formatPoint(const Eigen::Vector3d& p) {
  return formatNumber(p.x()) + " " + formatNumber(p.y()) + " " + formatNumber(p.z());
}

// Binary STL: the triangle count must account for the size exactly, or the file is not
// what its header says (truncated, or not binary STL at all).
Status parseBinary(const std::string& bytes, std::vector<Triangle>* out) {
  if (bytes.size() < kBinaryHeaderBytes) {
    return Status::fail("truncated binary STL: " + std::to_string(bytes.size()) + " bytes, less than its " +
                        std::to_string(kBinaryHeaderBytes) + "-byte header");
  }
  const std::uint64_t count = readU32(bytes.data() + 80);
  const std::uint64_t expected = kBinaryHeaderBytes + kBinaryTriangleBytes * count;
  if (expected != bytes.size()) {
    return Status::fail("binary STL header says " + std::to_string(count) + " triangles (" + std::to_string(expected) +
                        " bytes) but the file has " + std::to_string(bytes.size()) + " bytes" +
                        (bytes.size() < expected ? " (truncated)" : ""));
  }
  out->reserve(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    const char* p = bytes.data() + kBinaryHeaderBytes + kBinaryTriangleBytes * i + 12;  // past the normal
    Triangle t;
    for (int v = 0; v < 3; ++v)
      for (int k = 0; k < 3; ++k) t[v][k] = std::bit_cast<float>(readU32(p + 12 * v + 4 * k));
    out->push_back(t);
  }
  return Status::ok();
}

// Whitespace-separated tokens with their line numbers.
class Tokens {
 public:
  explicit Tokens(const std::string& text) : s_(text) {}
  std::string_view next() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) {
      if (s_[pos_] == '\n') ++line_;
      ++pos_;
    }
    const std::size_t start = pos_;
    while (pos_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    return std::string_view(s_).substr(start, pos_ - start);
  }
  void skipLine() {  // the free-text name after solid / endsolid
    while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
  }
  int line() const { return line_; }

 private:
  const std::string& s_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

// ASCII STL begins with "solid" and, being text, holds no NUL byte; a binary file whose
// comment begins with "solid" has NULs in its counts and coordinates.
bool looksAscii(const std::string& bytes) {
  Tokens t(bytes);
  return iequals(t.next(), "solid") && std::memchr(bytes.data(), '\0', bytes.size()) == nullptr;
}

// ASCII STL: solid NAME, then facets (facet normal n n n / outer loop / 3 x vertex x y z /
// endloop / endfacet), then endsolid NAME; several solids may follow one another.
// Keywords are matched case-insensitively (some exporters write them in capitals).
Status parseAscii(const std::string& bytes, std::vector<Triangle>* out) {
  Tokens t(bytes);
  std::string error;
  auto fail = [&](const std::string& why) {
    return Status::fail("ASCII STL line " + std::to_string(t.line()) + ": " + why);
  };
  auto expect = [&](std::string_view keyword) {
    const std::string_view got = t.next();
    if (iequals(got, keyword)) return true;
    error = "expected '" + std::string(keyword) + "', got " + (got.empty() ? "the end of the file" : quote(got));
    return false;
  };
  auto number = [&](double* v) {
    std::string_view tok = t.next();
    const std::string_view shown = tok;
    if (!tok.empty() && tok[0] == '+') tok.remove_prefix(1);
    const auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), *v);
    if (tok.empty() || end != tok.data() + tok.size() || (ec != std::errc() && ec != std::errc::result_out_of_range)) {
      error = "expected a number, got " + (shown.empty() ? "the end of the file" : quote(shown));
      return false;
    }
    if (ec == std::errc::result_out_of_range) *v = std::strtod(std::string(tok).c_str(), nullptr);  // +-inf or ~0
    return true;
  };
  if (!expect("solid")) return fail(error);
  t.skipLine();
  for (;;) {
    const std::string_view tok = t.next();
    if (tok.empty()) return fail("the file ends without 'endsolid'");
    if (iequals(tok, "endsolid")) {
      t.skipLine();
      const std::string_view after = t.next();
      if (after.empty()) return Status::ok();
      if (!iequals(after, "solid")) return fail("expected 'solid' or the end of the file, got " + quote(after));
      t.skipLine();
      continue;
    }
    if (!iequals(tok, "facet")) return fail("expected 'facet' or 'endsolid', got " + quote(tok));
    double n[3];  // the normal: read, not used (the vertices define the triangle)
    if (!expect("normal") || !number(&n[0]) || !number(&n[1]) || !number(&n[2]) || !expect("outer") ||
        !expect("loop")) {
      return fail(error);
    }
    Triangle tri;
    for (int v = 0; v < 3; ++v) {
      if (!expect("vertex") || !number(&tri[v].x()) || !number(&tri[v].y()) || !number(&tri[v].z())) {
        return fail(error);
      }
    }
    if (!expect("endloop") || !expect("endfacet")) return fail(error);
    out->push_back(tri);
  }
}

struct VertexKey {
  std::uint64_t bits[3];
  bool operator==(const VertexKey& o) const { return std::memcmp(bits, o.bits, sizeof bits) == 0; }
};
struct VertexHash {
  std::size_t operator()(const VertexKey& k) const {
    std::size_t h = 0;
    for (std::uint64_t b : k.bits) h = (h ^ std::hash<std::uint64_t>()(b)) * 1099511628211ull;
    return h;
  }
};

// Checked, scaled, indexed. Zero-area triangles are skipped: they bound nothing.
Result<TriangleMesh> toMesh(const std::vector<Triangle>& soup, const Eigen::Vector3d& scale, const std::string& file) {
  if (soup.empty()) return Result<TriangleMesh>::fail("no triangles");
  TriangleMesh m;
  m.file = file;
  std::unordered_map<VertexKey, std::uint32_t, VertexHash> index;
  for (std::size_t i = 0; i < soup.size(); ++i) {
    Triangle s;
    for (int v = 0; v < 3; ++v) {
      const std::string where = "triangle " + std::to_string(i) + " vertex " + std::to_string(v);
      if (!soup[i][v].allFinite())
        return Result<TriangleMesh>::fail(where + " is not finite (" + formatPoint(soup[i][v]) + ")");
      s[v] = soup[i][v].cwiseProduct(scale) + Eigen::Vector3d::Zero();  // + 0: -0.0 merges with 0.0
      if (!(s[v].cwiseAbs().maxCoeff() <= kMaxCoordinate)) {
        return Result<TriangleMesh>::fail(where + " (" + formatPoint(s[v]) + ", scaled) is beyond " +
                                          formatNumber(kMaxCoordinate) + " m");
      }
    }
    if ((s[1] - s[0]).cross(s[2] - s[0]).squaredNorm() == 0.0) {
      ++m.degenerate_triangles;
      continue;
    }
    std::array<std::uint32_t, 3> tri;
    for (int v = 0; v < 3; ++v) {
      VertexKey key;
      for (int k = 0; k < 3; ++k) key.bits[k] = std::bit_cast<std::uint64_t>(s[v][k]);
      const auto [it, inserted] = index.emplace(key, static_cast<std::uint32_t>(m.vertices.size()));
      if (inserted) m.vertices.push_back(s[v]);
      tri[v] = it->second;
    }
    m.triangles.push_back(tri);
  }
  if (m.triangles.empty()) {
    return Result<TriangleMesh>::fail(soup.size() == 1
                                          ? std::string("its one triangle has zero area")
                                          : "all " + std::to_string(soup.size()) + " triangles have zero area");
  }
  return Result<TriangleMesh>::ok(std::move(m));
}

std::string withoutTrailingSlashes(std::string s) {
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

}  // namespace

Result<TriangleMesh> parseStl(const std::string& bytes, const Eigen::Vector3d& scale, const std::string& file) {
  std::vector<Triangle> soup;
  // Binary files may begin with "solid" too (some exporters write it into the comment):
  // a size that matches the count decides for binary.
  const bool binary_size =
      bytes.size() >= kBinaryHeaderBytes &&
      bytes.size() == kBinaryHeaderBytes + kBinaryTriangleBytes * std::uint64_t(readU32(bytes.data() + 80));
  const Status parsed = !binary_size && looksAscii(bytes) ? parseAscii(bytes, &soup) : parseBinary(bytes, &soup);
  if (!parsed) return Result<TriangleMesh>::fail(parsed);
  return toMesh(soup, scale, file);
}

namespace {

Status checkSize(const std::string& path, std::size_t max_bytes) {
  const Result<std::uint64_t> size = regularFileSize(path);
  if (!size) return Status::fail(size.error());
  if (max_bytes > 0 && *size > max_bytes) {
    return Status::fail(path + ": " + std::to_string(*size) +
                        " bytes, more than max_mesh_bytes = " + std::to_string(max_bytes));
  }
  return Status::ok();
}

std::string lowerExtension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// COLLADA, Wavefront OBJ and PLY through assimp: the meshes of every node, placed by the
// node transforms (aiProcess_PreTransformVertices), polygons triangulated, points and lines
// dropped. Decision: a COLLADA file's up_axis is ignored and its <unit meter> honoured, as
// ROS tools read robot meshes (RViz and MoveIt keep the authored axes, URDF frames are
// Z-up); assimp would otherwise turn a Z_UP file to Y-up. Returns "E" + the error, or "T" +
// 9 doubles per triangle.
std::string readWithAssimp(const std::string& path) {
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_PreTransformVertices);
  if (!scene || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || !scene->mRootNode) {
    const std::string why = importer.GetErrorString();
    if (why == "std::bad_alloc") return "Eassimp ran out of memory reading it (malformed?)";
    return "E" + (why.empty() ? std::string("not readable") : why);
  }
  std::string out = "T";
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines (after triangulation)
      for (int v = 0; v < 3; ++v) {
        if (face.mIndices[v] >= mesh->mNumVertices) {
          return "Emesh " + std::to_string(m) + " face " + std::to_string(f) + " names vertex " +
                 std::to_string(face.mIndices[v]) + " of " + std::to_string(mesh->mNumVertices);
        }
        const aiVector3D& p = mesh->mVertices[face.mIndices[v]];
        for (const double x : {double(p.x), double(p.y), double(p.z)})
          out.append(reinterpret_cast<const char*>(&x), sizeof x);
      }
    }
  }
  return out;
}

// The memory and time a child process reading one mesh file may take. Decision: assimp runs
// in a child, because a malformed file can make it allocate without bound (5.2.5: one
// corrupted character in a COLLADA <p> list allocates until std::bad_alloc, 30 s of
// zeroing pages and all the memory there is); the caller, a service holding accepted
// requests, must not pay for that. A crash, a hang or exhaustion is the child's, and an error here.
constexpr rlim_t kChildExtraMemory = rlim_t(1) << 30;  // above the caller's address space
constexpr int kChildSeconds = 30;

// The caller's virtual size: the child starts with all of it mapped.
rlim_t currentAddressSpace() {
  std::ifstream statm("/proc/self/statm");
  unsigned long long pages = 0;
  statm >> pages;
  return static_cast<rlim_t>(pages) * static_cast<rlim_t>(::sysconf(_SC_PAGESIZE));
}

Result<TriangleMesh> loadWithAssimp(const std::string& path, const Eigen::Vector3d& scale) {
  using R = Result<TriangleMesh>;
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    return R::fail(path + ": cannot start the mesh reader (pipe: " + std::strerror(errno) + ")");
  const rlim_t memory = currentAddressSpace() + kChildExtraMemory;
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return R::fail(path + ": cannot start the mesh reader (fork: " + std::strerror(errno) + ")");
  }
  if (pid == 0) {  // the child: read, write the answer, _exit (no destructors of the caller's state)
    ::close(fds[0]);
#if !defined(__SANITIZE_ADDRESS__)  // ASan's shadow memory does not fit an address-space limit
    const rlimit as{memory, memory};
    ::setrlimit(RLIMIT_AS, &as);
#endif
    const rlimit cpu{kChildSeconds, kChildSeconds};
    ::setrlimit(RLIMIT_CPU, &cpu);
    std::string answer;
    try {
      answer = readWithAssimp(path);
    } catch (const std::bad_alloc&) {
      answer = "Eassimp ran out of memory reading it (malformed?)";
    } catch (const std::exception& e) {
      answer = std::string("E") + e.what();
    }
    for (std::size_t done = 0; done < answer.size();) {
      const ssize_t n = ::write(fds[1], answer.data() + done, answer.size() - done);
      if (n <= 0) ::_exit(1);
      done += static_cast<std::size_t>(n);
    }
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string answer;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kChildSeconds + 5);
  bool timed_out = false;
  char buf[1 << 16];
  for (;;) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd pfd{fds[0], POLLIN, 0};
    const int ready = ::poll(&pfd, 1, static_cast<int>(left.count()));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) {
      timed_out = ready == 0;
      break;
    }
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    answer.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out)
    return R::fail(path + ": the mesh reader (assimp) took more than " + std::to_string(kChildSeconds) + " s");
  if (WIFSIGNALED(status)) {
    return R::fail(path + ": the mesh reader (assimp) " +
                   (WTERMSIG(status) == SIGXCPU ? std::string("ran out of CPU time")
                                                : "died of signal " + std::to_string(WTERMSIG(status))));
  }
  if (answer.empty() || (answer[0] != 'E' && answer[0] != 'T') ||
      (answer[0] == 'T' && (answer.size() - 1) % (9 * sizeof(double)) != 0))
    return R::fail(path + ": the mesh reader (assimp) gave no answer (exit status " +
                   std::to_string(WEXITSTATUS(status)) + ")");
  if (answer[0] == 'E') return R::fail(path + ": " + answer.substr(1));
  std::vector<Triangle> soup((answer.size() - 1) / (9 * sizeof(double)));
  const char* p = answer.data() + 1;
  for (Triangle& t : soup)
    for (auto& v : t)
      for (int k = 0; k < 3; ++k, p += sizeof(double)) std::memcpy(&v[k], p, sizeof(double));
  Result<TriangleMesh> out = toMesh(soup, scale, path);
  if (!out) return R::fail(path + ": " + out.error());
  return out;
}

}  // namespace

Result<TriangleMesh> loadStl(const std::string& path, const Eigen::Vector3d& scale, std::size_t max_bytes) {
  if (Status s = checkSize(path, max_bytes); !s) return Result<TriangleMesh>::fail(s);
  const Result<std::string> bytes = readFile(path, max_bytes > 0 ? max_bytes : std::numeric_limits<std::size_t>::max());
  if (!bytes) return Result<TriangleMesh>::fail(bytes.error());
  Result<TriangleMesh> mesh = parseStl(*bytes, scale, path);
  if (!mesh) return Result<TriangleMesh>::fail(path + ": " + mesh.error());
  return mesh;
}

Status checkMeshFormat(const std::string& filename) {
  const std::string e = lowerExtension(filename);
  if (e == ".stl" || e == ".dae" || e == ".obj" || e == ".ply") return Status::ok();
  return Status::fail("unsupported mesh format " + (e.empty() ? "(no extension)" : "'" + e + "'") +
                      " (STL, COLLADA .dae, OBJ, PLY)");
}

Result<TriangleMesh> loadMesh(const std::string& path, const Eigen::Vector3d& scale, std::size_t max_bytes) {
  if (Status s = checkMeshFormat(path); !s) return Result<TriangleMesh>::fail(s);
  if (lowerExtension(path) == ".stl") return loadStl(path, scale, max_bytes);
  if (Status s = checkSize(path, max_bytes); !s) return Result<TriangleMesh>::fail(s);
  return loadWithAssimp(path, scale);
}

Result<std::string> resolveMeshPath(const std::string& filename, const std::string& base_dir,
                                    const std::vector<std::string>& package_paths) {
  using R = Result<std::string>;
  if (filename.empty()) return R::fail("empty mesh filename");
  std::string path = filename;
  if (const auto scheme_end = filename.find("://"); scheme_end != std::string::npos) {
    const std::string scheme = filename.substr(0, scheme_end);
    const std::string rest = filename.substr(scheme_end + 3);
    if (scheme == "package") {
      const auto slash = rest.find('/');
      if (slash == std::string::npos || slash == 0 || slash + 1 == rest.size()) {
        return R::fail("'" + filename + "' is not package://PACKAGE/PATH");
      }
      const std::string package = rest.substr(0, slash), sub = rest.substr(slash + 1);
      if (package_paths.empty()) {
        return R::fail("package '" + package +
                       "': no package search path (UrdfOptions::package_paths, ECE_PACKAGE_PATH and ROS_PACKAGE_PATH "
                       "are empty)");
      }
      std::string tried;
      auto found = [&tried](const fs::path& candidate) {
        std::error_code ec;
        if (fs::exists(candidate, ec)) return true;
        tried += (tried.empty() ? "" : ", ") + candidate.string();
        return false;
      };
      for (const std::string& d : package_paths) {
        const fs::path dir(withoutTrailingSlashes(d));
        if (found(dir / package / sub)) return R::ok((dir / package / sub).lexically_normal().string());
        if (dir.filename() == package && found(dir / sub)) return R::ok((dir / sub).lexically_normal().string());
      }
      return R::fail("package '" + package + "' has no '" + sub + "': tried " + tried);
    }
    if (scheme != "file") {
      return R::fail("unsupported URI scheme '" + scheme + "://' (only file://, package:// and file paths)");
    }
    path = rest;
    if (path.empty()) return R::fail("'" + filename + "' names no file");
  }
  const fs::path p(path);
  if (p.is_absolute()) return R::ok(p.lexically_normal().string());
  if (base_dir.empty()) {
    return R::fail("relative path '" + path +
                   "' and no base directory (UrdfOptions::base_dir; fromUrdfFile uses the URDF's folder)");
  }
  return R::ok((fs::path(base_dir) / p).lexically_normal().string());
}

std::vector<std::string> packageSearchPaths(const std::vector<std::string>& paths) {
  std::vector<std::string> out;
  for (const std::string& p : paths)
    if (!p.empty()) out.push_back(p);
  for (const char* variable : {"ECE_PACKAGE_PATH", "ROS_PACKAGE_PATH"}) {
    const char* value = std::getenv(variable);
    if (!value) continue;
    std::string_view rest(value);
    while (!rest.empty()) {
      const auto colon = rest.find(':');
      const std::string_view entry = rest.substr(0, colon);
      if (!entry.empty()) out.emplace_back(entry);
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  return out;
}

}  // namespace ece::robot
