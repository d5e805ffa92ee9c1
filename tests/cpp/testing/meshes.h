// The shared benchmark meshes (the paper's Table 1 set, see
// ../shared/meshes/PROVENANCE.md) and a minimal reader for their format:
// binary little-endian PLY, of which only the vertex positions are read.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace bvkit::testing {

/// The folder holding the meshes: $BVKIT_MESHES if set and non-empty, else the
/// BVKIT_DEFAULT_MESHES compile definition (../shared/meshes of the checkout).
std::string MeshesDir();

/// The seven meshes, in the paper's order: frog chair tiger bunny horse golfball hand.
const std::vector<std::string>& MeshNames();

/// MeshesDir() + "/" + name + ".ply".
std::string MeshPath(const std::string& name);

/// Whether MeshesDir() exists (the per-file checks are left to LoadMesh).
bool MeshesDirExists();

/// Whether the environment says this is CI (CI=true or CI=1), where a missing
/// mesh folder is a failure rather than a skip.
bool InCi();

/// The vertex positions of one mesh. chair.ply stores float64, the others
/// float32, so both precisions are kept: xyz64 holds every file value exactly,
/// xyz32 the same rounded to nearest float (identical values for float files).
struct Mesh {
  std::string name;
  bool stored_float32 = true;  ///< whether the file's x, y, z are float
  std::vector<double> xyz64;   ///< packed x, y, z as stored (exact)
  std::vector<float> xyz32;    ///< packed x, y, z as float32
  size_t size() const { return xyz64.size() / 3; }
};

/// Reads the vertex element of a binary little-endian PLY file: x, y, z may be
/// float or double and may sit among other properties (horse.ply has normals);
/// elements before `vertex` are skipped, those after are not read. Throws
/// std::runtime_error naming the file on anything it cannot parse.
Mesh ReadPlyVertices(const std::string& path);

/// ReadPlyVertices(MeshPath(name)), read once per process and cached.
const Mesh& LoadMesh(const std::string& name);

}  // namespace bvkit::testing

/// Skips the current test when the mesh folder is missing, with a message that
/// says where it looked and how to point elsewhere; fails instead under CI,
/// where the meshes must be present. A macro so that GTEST_SKIP() and FAIL()
/// return from the test body itself.
#define BVKIT_SKIP_OR_FAIL_IF_NO_MESHES()                                                        \
  do {                                                                                           \
    if (!::bvkit::testing::MeshesDirExists()) {                                                  \
      const std::string bvkit_msg_ = "mesh folder not found: " + ::bvkit::testing::MeshesDir() + \
                                     " (set BVKIT_MESHES to the folder with the .ply files)";    \
      if (::bvkit::testing::InCi()) FAIL() << bvkit_msg_ << "; CI requires the meshes";          \
      GTEST_SKIP() << bvkit_msg_;                                                                \
    }                                                                                            \
  } while (0)
