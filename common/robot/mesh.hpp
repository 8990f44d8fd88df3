#pragma once
// Triangle meshes for collision geometry: STL (binary and ASCII, our parser), COLLADA
// (.dae), Wavefront OBJ and PLY (Debian's assimp), and the URDF mesh filenames that name them.
//
//   Result<std::string> path = resolveMeshPath("package://panda/meshes/link1.stl", base_dir,
//                                              packageSearchPaths(options.package_paths));
//   Result<TriangleMesh> mesh = loadMesh(*path, Eigen::Vector3d::Ones(), 64 << 20);
//
// The format is the file's extension; it is never guessed from the bytes. An STL file is
// rejected (never partly loaded) when it is neither a binary STL whose triangle count matches
// its size nor a well-formed ASCII STL. Any file is rejected when a coordinate is not finite
// or lies beyond 1e6 m after scaling, or when no triangle with a nonzero area is left.
// Triangles of zero area are skipped and counted. COLLADA: the authored axes are kept (its
// up_axis is ignored, as ROS tools do) and <unit meter> is applied.
#include "common/core/result.hpp"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace ece::robot {

// An indexed triangle list in its shape frame, scaled. Vertices shared by triangles are
// stored once (exact duplicates merged).
struct TriangleMesh {
  std::string file;  // the file it was read from
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::size_t degenerate_triangles = 0;  // of the file's triangles, skipped for zero area
};

// The triangles of an STL file's bytes (binary when 84 + 50 * count == size, else ASCII),
// each vertex multiplied componentwise by `scale`. `file` only names the mesh.
Result<TriangleMesh> parseStl(const std::string& bytes, const Eigen::Vector3d& scale, const std::string& file);
// Reads and parses `path`; fails without reading when it is not a regular file or has more
// than max_bytes bytes (0: no limit).
Result<TriangleMesh> loadStl(const std::string& path, const Eigen::Vector3d& scale, std::size_t max_bytes);

// Ok when `filename`'s extension (any case) is .stl, .dae, .obj or .ply; else "unsupported
// mesh format '.3ds' (STL, COLLADA .dae, OBJ, PLY)".
Status checkMeshFormat(const std::string& filename);
// The triangles of the mesh file `path` in the format its extension names, scaled; fails
// without reading when it is not a regular file or has more than max_bytes bytes (0: no
// limit), and for any other extension.
Result<TriangleMesh> loadMesh(const std::string& path, const Eigen::Vector3d& scale, std::size_t max_bytes);

// The file a URDF mesh filename names: an absolute path; a path relative to `base_dir` (the
// URDF's folder; a relative path with no base_dir fails); file://PATH; or package://PKG/REST,
// found as D/PKG/REST, or D/REST when D's last component is PKG, for the first search
// directory D where that exists. Other URI schemes fail. The failure for a package that is
// not found lists the paths tried.
Result<std::string> resolveMeshPath(const std::string& filename, const std::string& base_dir,
                                    const std::vector<std::string>& package_paths);
// `paths`, then the colon-separated entries of $ECE_PACKAGE_PATH and $ROS_PACKAGE_PATH
// (read at each call), empty entries left out.
std::vector<std::string> packageSearchPaths(const std::vector<std::string>& paths);

}  // namespace ece::robot
