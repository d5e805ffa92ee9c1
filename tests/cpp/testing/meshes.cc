#include "testing/meshes.h"

#include "ply/ply_reader.h"

#include <sys/stat.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>

#ifndef BVKIT_DEFAULT_MESHES
#define BVKIT_DEFAULT_MESHES "../shared/meshes"
#endif

namespace bvkit::testing {
std::string MeshesDir() {
  const char* env = std::getenv("BVKIT_MESHES");
  if (env != nullptr && env[0] != '\0') return env;
  return BVKIT_DEFAULT_MESHES;
}

const std::vector<std::string>& MeshNames() {
  static const std::vector<std::string> names = {"frog", "chair", "tiger", "bunny", "horse", "golfball", "hand"};
  return names;
}

std::string MeshPath(const std::string& name) { return MeshesDir() + "/" + name + ".ply"; }

bool MeshesDirExists() {
  struct stat st;
  return stat(MeshesDir().c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool InCi() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && (std::strcmp(ci, "true") == 0 || std::strcmp(ci, "1") == 0);
}

Mesh ReadPlyVertices(const std::string& path) {
  ply::PlyMesh file = ply::ReadPly(path);
  Mesh mesh;
  mesh.stored_float32 = file.stored_float32;
  mesh.xyz32.assign(file.xyz.begin(), file.xyz.end());  // rounded to nearest float
  mesh.xyz64 = std::move(file.xyz);
  return mesh;
}

const Mesh& LoadMesh(const std::string& name) {
  // Several tests of one binary read the same meshes: read each once.
  static std::mutex mu;
  static std::map<std::string, std::unique_ptr<Mesh>> cache;
  std::lock_guard<std::mutex> lock(mu);
  std::unique_ptr<Mesh>& slot = cache[name];
  if (!slot) {
    slot = std::make_unique<Mesh>(ReadPlyVertices(MeshPath(name)));
    slot->name = name;
  }
  return *slot;
}

}  // namespace bvkit::testing
