// bvkit._core.collide / self_collide: bvkit::Collide on two trees and their
// vertex arrays (zero-copy), the GIL released for the query, pairs returned
// as an owned (m, 2) int64 array. Also _reference_collide, the brute-force
// reference, for the Python tests only.
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bindings.h"
#include "bvkit/collide.h"
#include "collide/reference_collide.h"

namespace bvkit::python {
namespace {

using Matrix = nb::ndarray<const double, nb::device::cpu, nb::c_contig>;
using Faces32 = nb::ndarray<const uint32_t, nb::shape<-1, 3>, nb::device::cpu, nb::c_contig>;
using Xyz64 = nb::ndarray<const double, nb::shape<-1, 3>, nb::device::cpu, nb::c_contig>;

Int64Array PairsArray(const std::vector<TrianglePair>& pairs) {
  std::vector<int64_t> values(2 * pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i) values[2 * i] = pairs[i].a, values[2 * i + 1] = pairs[i].b;
  return OwnedArray(std::move(values), {pairs.size(), 2});
}

/// The motion from a flattened 4x4 (16 values) or R (9) with t (3).
std::optional<RigidMotion> Motion(const std::optional<Matrix>& r, const std::optional<Matrix>& t) {
  if (!r) return std::nullopt;
  if (r->size() == 16 && !t) return RigidMotion::FromMatrix(r->data());
  if (r->size() == 9 && t && t->size() == 3) return RigidMotion::FromRt(r->data(), t->data());
  throw nb::value_error("transform must be a 4x4 matrix or (R, t) with R 3x3 and t of length 3");
}

Options Threads(int threads) {
  Options o;
  o.threads = threads;
  return o;
}

nb::object Collide(const Bvh& a, const PointsArray& av, const Bvh& b, const PointsArray& bv,
                   const std::optional<Matrix>& r, const std::optional<Matrix>& t, bool first, int threads) {
  const PointsView va = PointsFromArray(av), vb = PointsFromArray(bv);
  const std::optional<RigidMotion> m = Motion(r, t);
  const RigidMotion* mp = m ? &*m : nullptr;
  const Options o = Threads(threads);
  if (first) {
    bool hit;
    {
      nb::gil_scoped_release release;
      hit = CollideAny(a, va, b, vb, mp, o);
    }
    return nb::bool_(hit);
  }
  std::vector<TrianglePair> pairs;
  {
    nb::gil_scoped_release release;
    pairs = bvkit::Collide(a, va, b, vb, mp, o);
  }
  return nb::cast(PairsArray(pairs));
}

Int64Array SelfCollidePairs(const Bvh& tree, const PointsArray& v, int threads) {
  const PointsView view = PointsFromArray(v);
  const Options o = Threads(threads);
  std::vector<TrianglePair> pairs;
  {
    nb::gil_scoped_release release;
    pairs = SelfCollide(tree, view, o);
  }
  return PairsArray(pairs);
}

/// kind "aabb": lo, hi; "sphere": center, radius; "obb": center, axes (9),
/// half extents, lo, hi; "kdop": m normals (3 m), lo (m), hi (m).
Int64Array OverlapIds(const Bvh& tree, const PointsArray& v, const std::string& kind, const Matrix& values) {
  const PointsView view = PointsFromArray(v);
  const double* x = values.data();
  const size_t n = values.size();
  auto vec = [x](size_t i) { return Vec3(x[i], x[i + 1], x[i + 2]); };
  std::vector<uint32_t> ids;
  if (kind == "aabb" && n == 6) {
    Aabb box;
    box.lo = vec(0), box.hi = vec(3);
    nb::gil_scoped_release release;
    ids = Overlap(tree, view, box);
  } else if (kind == "sphere" && n == 4) {
    Sphere s;
    s.center = vec(0), s.radius = x[3];
    nb::gil_scoped_release release;
    ids = Overlap(tree, view, s);
  } else if (kind == "obb" && n == 21) {
    Obb o;
    o.center = vec(0);
    for (int k = 0; k < 3; ++k) {
      o.axes[k] = vec(3 + 3 * k);
      o.half_extents[k] = x[12 + k];
      o.lo[k] = x[15 + k], o.hi[k] = x[18 + k];
    }
    nb::gil_scoped_release release;
    ids = Overlap(tree, view, o);
  } else if (kind == "kdop" && n % 5 == 0 && n > 0) {
    const size_t m = n / 5;
    Kdop k;
    for (size_t j = 0; j < m; ++j) k.normals.push_back(vec(3 * j));
    k.lo.assign(x + 3 * m, x + 4 * m);
    k.hi.assign(x + 4 * m, x + 5 * m);
    nb::gil_scoped_release release;
    ids = Overlap(tree, view, k);
  } else {
    throw nb::value_error("overlap: unknown volume layout");
  }
  std::vector<size_t> wide(ids.begin(), ids.end());
  return ToIndexArray(wide);
}

Int64Array ReferencePairs(const Xyz64& av, const Faces32& af, const Xyz64& bv, const Faces32& bf,
                          const std::optional<Matrix>& r, const std::optional<Matrix>& t) {
  const std::optional<RigidMotion> m = Motion(r, t);
  const internal::TriangleMeshView a{av.data(), av.shape(0), af.data(), af.shape(0)};
  const internal::TriangleMeshView b{bv.data(), bv.shape(0), bf.data(), bf.shape(0)};
  std::vector<TrianglePair> pairs;
  {
    nb::gil_scoped_release release;
    pairs = internal::ReferenceCollide(a, b, m ? &*m : nullptr);
  }
  return PairsArray(pairs);
}

}  // namespace

void RegisterCollide(nb::module_& m) {
  m.def("collide", &Collide, nb::arg("a"), nb::arg("a_vertices"), nb::arg("b"), nb::arg("b_vertices"),
        nb::arg("r").none(), nb::arg("t").none(), nb::arg("first"), nb::arg("threads"));
  m.def("overlap", &OverlapIds, nb::arg("tree"), nb::arg("vertices"), nb::arg("kind"), nb::arg("values"));
  m.def("self_collide", &SelfCollidePairs, nb::arg("tree"), nb::arg("vertices"), nb::arg("threads"));
  m.def("_reference_collide", &ReferencePairs, nb::arg("a_vertices"), nb::arg("a_faces"), nb::arg("b_vertices"),
        nb::arg("b_faces"), nb::arg("r").none(), nb::arg("t").none());
}

}  // namespace bvkit::python
