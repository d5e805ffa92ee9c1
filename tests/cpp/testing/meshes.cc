#include "testing/meshes.h"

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
namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& why) {
  throw std::runtime_error(path + ": " + why);
}

/// Byte size of a PLY scalar type name; 0 for an unknown name.
size_t TypeSize(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

bool IsFloatType(const std::string& t) { return t == "float" || t == "float32"; }
bool IsDoubleType(const std::string& t) { return t == "double" || t == "float64"; }

/// Reads an unsigned list count of `size` bytes, little-endian.
uint64_t ReadCount(const unsigned char* p, size_t size) {
  uint64_t v = 0;
  for (size_t b = 0; b < size; ++b) v |= uint64_t{p[b]} << (8 * b);
  return v;
}

struct Property {
  std::string name;
  std::string type;        // scalar type, or the item type of a list
  std::string count_type;  // non-empty for a list
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> properties;
};

bool HostIsLittleEndian() {
  const uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

}  // namespace

std::string MeshesDir() {
  const char* env = std::getenv("BVKIT_MESHES");
  if (env != nullptr && env[0] != '\0') return env;
  return BVKIT_DEFAULT_MESHES;
}

const std::vector<std::string>& MeshNames() {
  static const std::vector<std::string> names = {"frog",  "chair",    "tiger", "bunny",
                                                 "horse", "golfball", "hand"};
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
  if (!HostIsLittleEndian()) Fail(path, "the reader assumes a little-endian host");
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot open");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());

  // Header: ASCII lines up to "end_header\n".
  const std::string end_marker = "end_header\n";
  const size_t end = bytes.find(end_marker);
  if (bytes.compare(0, 4, "ply\n") != 0 || end == std::string::npos) Fail(path, "not a PLY file");
  std::istringstream header(bytes.substr(0, end));
  std::vector<Element> elements;
  std::string line;
  bool format_ok = false;
  while (std::getline(header, line)) {
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "format") {
      std::string format;
      words >> format;
      if (format != "binary_little_endian") Fail(path, "format '" + format + "' is not supported");
      format_ok = true;
    } else if (keyword == "element") {
      Element e;
      words >> e.name >> e.count;
      if (!words) Fail(path, "bad element line '" + line + "'");
      elements.push_back(e);
    } else if (keyword == "property") {
      if (elements.empty()) Fail(path, "property before any element");
      Property p;
      std::string first;
      words >> first;
      if (first == "list") {
        words >> p.count_type >> p.type >> p.name;
        if (TypeSize(p.count_type) == 0) Fail(path, "bad list count type in '" + line + "'");
      } else {
        p.type = first;
        words >> p.name;
      }
      if (!words || TypeSize(p.type) == 0) Fail(path, "bad property line '" + line + "'");
      elements.back().properties.push_back(p);
    }
    // "ply", "comment", "obj_info": nothing to do.
  }
  if (!format_ok) Fail(path, "no format line");

  const unsigned char* data = reinterpret_cast<const unsigned char*>(bytes.data());
  size_t pos = end + end_marker.size();
  const size_t total = bytes.size();
  for (const Element& e : elements) {
    if (e.name != "vertex") {
      // Skip the records of an element before the vertices (lists need a walk).
      for (uint64_t r = 0; r < e.count; ++r) {
        for (const Property& p : e.properties) {
          if (p.count_type.empty()) {
            pos += TypeSize(p.type);
          } else {
            const size_t cs = TypeSize(p.count_type);
            if (pos + cs > total) Fail(path, "truncated in element '" + e.name + "'");
            pos += cs + ReadCount(data + pos, cs) * TypeSize(p.type);
          }
          if (pos > total) Fail(path, "truncated in element '" + e.name + "'");
        }
      }
      continue;
    }
    // The vertex element: fixed-size records, x, y, z at known offsets.
    size_t record = 0;
    size_t offset[3] = {SIZE_MAX, SIZE_MAX, SIZE_MAX};
    std::string type[3];
    static const char* const kAxis[3] = {"x", "y", "z"};
    for (const Property& p : e.properties) {
      if (!p.count_type.empty()) Fail(path, "list property in the vertex element");
      for (int c = 0; c < 3; ++c) {
        if (p.name == kAxis[c]) offset[c] = record, type[c] = p.type;
      }
      record += TypeSize(p.type);
    }
    for (int c = 0; c < 3; ++c) {
      if (offset[c] == SIZE_MAX) Fail(path, std::string("vertex has no property ") + kAxis[c]);
      if (!IsFloatType(type[c]) && !IsDoubleType(type[c]))
        Fail(path, "vertex coordinates must be float or double, got " + type[c]);
    }
    if (e.count > (total - pos) / record) Fail(path, "truncated vertex data");
    Mesh mesh;
    mesh.stored_float32 = IsFloatType(type[0]) && IsFloatType(type[1]) && IsFloatType(type[2]);
    mesh.xyz64.resize(3 * e.count);
    mesh.xyz32.resize(3 * e.count);
    for (uint64_t i = 0; i < e.count; ++i) {
      for (int c = 0; c < 3; ++c) {
        const unsigned char* src = data + pos + i * record + offset[c];
        double v;
        if (IsFloatType(type[c])) {
          float f;
          std::memcpy(&f, src, 4);
          v = f;  // exact
        } else {
          std::memcpy(&v, src, 8);
        }
        mesh.xyz64[3 * i + c] = v;
        mesh.xyz32[3 * i + c] = static_cast<float>(v);
      }
    }
    return mesh;
  }
  Fail(path, "no vertex element");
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
