#include "ply/ply_reader.h"

#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace bvkit::ply {
namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& why) { throw std::runtime_error(path + ": " + why); }

/// Byte size of a PLY scalar type name; 0 for an unknown name.
size_t TypeSize(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

bool IsFloat(const std::string& t) { return t == "float" || t == "float32"; }
bool IsDouble(const std::string& t) { return t == "double" || t == "float64"; }
bool IsSigned(const std::string& t) {
  return t == "char" || t == "int8" || t == "short" || t == "int16" || t == "int" || t == "int32";
}

/// A little-endian integer of `size` bytes (sign-extended for signed types).
int64_t ReadInt(const unsigned char* p, size_t size, bool is_signed) {
  uint64_t v = 0;
  for (size_t b = 0; b < size; ++b) v |= uint64_t{p[b]} << (8 * b);
  if (is_signed && size < 8 && (v >> (8 * size - 1)) != 0) v |= ~uint64_t{0} << (8 * size);
  return static_cast<int64_t>(v);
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

std::vector<Element> ReadHeader(const std::string& path, const std::string& bytes, size_t& data_start) {
  const std::string end_marker = "end_header\n";
  const size_t end = bytes.find(end_marker);
  if (bytes.compare(0, 4, "ply\n") != 0 || end == std::string::npos) Fail(path, "not a PLY file");
  data_start = end + end_marker.size();
  std::istringstream header(bytes.substr(0, end));
  std::vector<Element> elements;
  std::string line;
  bool format_ok = false;
  while (std::getline(header, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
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
  return elements;
}

}  // namespace

PlyMesh ReadPly(const std::string& path, bool read_faces) {
  if (!HostIsLittleEndian()) Fail(path, "the reader assumes a little-endian host");
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot open");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  size_t pos = 0;
  const std::vector<Element> elements = ReadHeader(path, bytes, pos);
  const unsigned char* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const size_t total = bytes.size();
  PlyMesh mesh;
  bool seen_vertex = false, seen_face = false;
  for (const Element& e : elements) {
    if (e.name == "vertex" && !seen_vertex) {
      // Fixed-size records, x, y, z at known offsets.
      seen_vertex = true;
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
        if (!IsFloat(type[c]) && !IsDouble(type[c]))
          Fail(path, "vertex coordinates must be float or double, got " + type[c]);
      }
      if (e.count > (total - pos) / record) Fail(path, "truncated vertex data");
      mesh.stored_float32 = IsFloat(type[0]) && IsFloat(type[1]) && IsFloat(type[2]);
      mesh.xyz.resize(3 * e.count);
      for (uint64_t i = 0; i < e.count; ++i) {
        for (int c = 0; c < 3; ++c) {
          const unsigned char* src = data + pos + i * record + offset[c];
          double v;
          if (IsFloat(type[c])) {
            float f;
            std::memcpy(&f, src, 4);
            v = f;  // exact
          } else {
            std::memcpy(&v, src, 8);
          }
          mesh.xyz[3 * i + c] = v;
        }
      }
      pos += e.count * record;
      if (!read_faces) break;  // what follows the vertices is not read
      continue;
    }
    // Any other element: walked record by record (lists have their own
    // lengths); the first face element's index list is kept when asked for.
    const bool faces = read_faces && e.name == "face" && !seen_face;
    seen_face = seen_face || e.name == "face";
    if (faces) mesh.faces.reserve(3 * e.count);
    for (uint64_t r = 0; r < e.count; ++r) {
      for (const Property& p : e.properties) {
        if (p.count_type.empty()) {
          pos += TypeSize(p.type);
        } else {
          const size_t cs = TypeSize(p.count_type), is = TypeSize(p.type);
          if (pos + cs > total) Fail(path, "truncated in element '" + e.name + "'");
          const int64_t n = ReadInt(data + pos, cs, IsSigned(p.count_type));
          pos += cs;
          if (n < 0 || static_cast<uint64_t>(n) > (total - pos) / is)
            Fail(path, "truncated in element '" + e.name + "'");
          const bool corners = faces && (p.name == "vertex_indices" || p.name == "vertex_index");
          if (corners) {
            if (n != 3) Fail(path, "a face without 3 corners");
            if (IsFloat(p.type) || IsDouble(p.type)) Fail(path, "face indices must be integers");
            for (int k = 0; k < 3; ++k) {
              const int64_t index = ReadInt(data + pos + k * is, is, IsSigned(p.type));
              if (index < 0 || index > UINT32_MAX) Fail(path, "face index out of range");
              mesh.faces.push_back(static_cast<uint32_t>(index));
            }
          }
          pos += static_cast<size_t>(n) * is;
        }
        if (pos > total) Fail(path, "truncated in element '" + e.name + "'");
      }
    }
  }
  if (!seen_vertex) Fail(path, "no vertex element");
  for (uint32_t index : mesh.faces) {
    if (index >= mesh.vertex_count()) Fail(path, "face index out of range");
  }
  if (read_faces && mesh.faces.empty()) Fail(path, "no triangles in a face element");
  return mesh;
}

}  // namespace bvkit::ply
