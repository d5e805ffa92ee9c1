// bvkit._core.Bvh: bvkit::Bvh on numpy arrays. Vertices are read zero-copy,
// faces as given (int32 or int64, C-contiguous: the Python layer converts),
// the GIL is released around the build and the refit; the accessors return
// owned copies (inspection, drawing and saving, not queries).
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bindings.h"

namespace bvkit::python {
namespace {

using FacesArray = nb::ndarray<nb::ro, nb::ndim<2>, nb::device::cpu, nb::c_contig>;
using NormalsArray = nb::ndarray<const double, nb::shape<-1, 3>, nb::device::cpu>;

BvhOptions MakeBvhOptions(const std::string& bv, const std::optional<NormalsArray>& normals, const std::string& split,
                          size_t leaf_size, const std::string& target, int threads) {
  BvhOptions o;
  if (normals) {
    auto v = normals->view();
    std::vector<Vec3> dirs(normals->shape(0));
    for (size_t i = 0; i < dirs.size(); ++i) dirs[i] = Vec3(v(i, 0), v(i, 1), v(i, 2));
    o.volume = BvhVolume::Custom(dirs.data(), dirs.size());
  } else {
    o.volume = BvhVolume::Parse(bv);
  }
  o.split = ParseBvhSplit(split);
  o.leaf_size = leaf_size;
  o.options = MakeOptions(target, threads);
  return o;
}

Bvh BuildTriangles(const PointsArray& vertices, const FacesArray& faces, const std::string& bv,
                   const std::optional<NormalsArray>& normals, const std::string& split, size_t leaf_size,
                   const std::string& target, int threads) {
  const PointsView view = PointsFromArray(vertices);
  if (faces.shape(1) != 3) throw nb::value_error("faces must have shape (m, 3)");
  const BvhOptions options = MakeBvhOptions(bv, normals, split, leaf_size, target, threads);
  const size_t m = faces.shape(0);
  nb::gil_scoped_release release;
  if (faces.dtype() == nb::dtype<int64_t>()) {
    return Bvh::BuildTriangles(view, static_cast<const int64_t*>(faces.data()), m, options);
  }
  if (faces.dtype() == nb::dtype<int32_t>()) {
    const int32_t* f = static_cast<const int32_t*>(faces.data());
    for (size_t k = 0; k < 3 * m; ++k) {
      if (f[k] < 0) {
        throw InputError("faces[" + std::to_string(k / 3) + ", " + std::to_string(k % 3) +
                         "] = " + std::to_string(f[k]) + " is negative");
      }
    }
    return Bvh::BuildTriangles(view, reinterpret_cast<const uint32_t*>(f), m, options);
  }
  throw nb::type_error("faces must be an int32 or int64 array");
}

Bvh BuildPoints(const PointsArray& points, const std::string& bv, const std::optional<NormalsArray>& normals,
                const std::string& split, size_t leaf_size, const std::string& target, int threads) {
  const PointsView view = PointsFromArray(points);
  const BvhOptions options = MakeBvhOptions(bv, normals, split, leaf_size, target, threads);
  nb::gil_scoped_release release;
  return Bvh::BuildPoints(view, options);
}

void Refit(Bvh& tree, const PointsArray& vertices, const std::string& target, int threads) {
  const PointsView view = PointsFromArray(vertices);
  const Options options = MakeOptions(target, threads);
  nb::gil_scoped_release release;
  tree.Refit(view, options);
}

nb::dict Nodes(const Bvh& t) {
  const auto& nodes = t.nodes();
  const size_t n = nodes.size();
  std::vector<int64_t> first(n), count(n), left(n), right(n);
  for (size_t i = 0; i < n; ++i) {
    first[i] = nodes[i].first, count[i] = nodes[i].count;
    left[i] = nodes[i].leaf() ? -1 : int64_t(i + 1);
    right[i] = nodes[i].leaf() ? -1 : int64_t(nodes[i].right);
  }
  std::vector<uint32_t> depth = t.Depths();
  std::vector<int64_t> depth64(depth.begin(), depth.end());
  nb::dict d;
  d["first"] = OwnedArray(std::move(first), {n});
  d["count"] = OwnedArray(std::move(count), {n});
  d["left"] = OwnedArray(std::move(left), {n});
  d["right"] = OwnedArray(std::move(right), {n});
  d["depth"] = OwnedArray(std::move(depth64), {n});
  return d;
}

nb::dict Volumes(const Bvh& t) {
  nb::dict d;
  const size_t n = t.nodes().size();
  if (t.slab_count() > 0) {
    d["lo"] = OwnedArray(t.slab_lo(), {n, t.slab_count()});
    d["hi"] = OwnedArray(t.slab_hi(), {n, t.slab_count()});
    std::vector<double> normals;
    for (const Vec3& u : t.slab_normals()) normals.insert(normals.end(), {u.x, u.y, u.z});
    d["normals"] = OwnedArray(std::move(normals), {t.slab_count(), 3});
  } else if (!t.spheres().empty()) {
    std::vector<double> center, radius;
    for (const Sphere& s : t.spheres())
      center.insert(center.end(), {s.center.x, s.center.y, s.center.z}), radius.push_back(s.radius);
    d["center"] = OwnedArray(std::move(center), {n, 3});
    d["radius"] = OwnedArray(std::move(radius), {n});
  } else {
    std::vector<double> center, axes, half, lo, hi;
    for (const Obb& b : t.obbs()) {
      center.insert(center.end(), {b.center.x, b.center.y, b.center.z});
      for (const Vec3& a : b.axes) axes.insert(axes.end(), {a.x, a.y, a.z});
      half.insert(half.end(), {b.half_extents.x, b.half_extents.y, b.half_extents.z});
      lo.insert(lo.end(), b.lo.begin(), b.lo.end());
      hi.insert(hi.end(), b.hi.begin(), b.hi.end());
    }
    d["center"] = OwnedArray(std::move(center), {n, 3});
    d["axes"] = OwnedArray(std::move(axes), {n, 3, 3});
    d["half_extents"] = OwnedArray(std::move(half), {n, 3});
    d["lo"] = OwnedArray(std::move(lo), {n, 3});
    d["hi"] = OwnedArray(std::move(hi), {n, 3});
  }
  return d;
}

nb::bytes ToBytes(const Bvh& t) {
  std::vector<uint8_t> bytes;
  {
    nb::gil_scoped_release release;
    bytes = t.ToBytes();
  }
  return nb::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

Bvh FromBytes(nb::bytes data) {
  const uint8_t* p = reinterpret_cast<const uint8_t*>(data.c_str());
  const size_t size = data.size();
  nb::gil_scoped_release release;
  return Bvh::FromBytes(p, size);
}

}  // namespace

void RegisterBvh(nb::module_& m) {
  nb::class_<Bvh>(m, "Bvh")
      .def_static("build_triangles", &BuildTriangles, nb::arg("vertices"), nb::arg("faces"), nb::arg("bv"),
                  nb::arg("normals").none(), nb::arg("split"), nb::arg("leaf_size"), nb::arg("target"),
                  nb::arg("threads"))
      .def_static("build_points", &BuildPoints, nb::arg("points"), nb::arg("bv"), nb::arg("normals").none(),
                  nb::arg("split"), nb::arg("leaf_size"), nb::arg("target"), nb::arg("threads"))
      .def("refit", &Refit, nb::arg("vertices"), nb::arg("target"), nb::arg("threads"))
      .def("nodes", &Nodes)
      .def("volumes", &Volumes)
      .def("primitives", [](const Bvh& t) { return OwnedArray(t.primitives(), {t.primitives().size()}); })
      .def("faces", [](const Bvh& t) { return OwnedArray(t.faces(), {t.faces().size() / 3, 3}); })
      .def("origin", [](const Bvh& t) { return ToArray(t.origin()); })
      .def("to_bytes", &ToBytes)
      .def_static("from_bytes", &FromBytes, nb::arg("data"))
      .def_prop_ro("bv", [](const Bvh& t) { return t.volume().Name(); })
      .def_prop_ro("split", [](const Bvh& t) { return std::string(t.split() == BvhSplit::kSah ? "sah" : "median"); })
      .def_prop_ro("leaf_size", &Bvh::leaf_size)
      .def_prop_ro("triangles", &Bvh::triangles)
      .def_prop_ro("vertex_count", &Bvh::vertex_count)
      .def_prop_ro("primitive_count", &Bvh::primitive_count)
      .def_prop_ro("node_count", [](const Bvh& t) { return t.nodes().size(); })
      .def_prop_ro("tree_bytes", &Bvh::TreeBytes)
      .def("sah_cost", &Bvh::SahCost);
}

}  // namespace bvkit::python
