// bvkit._core's partial results (include/bvkit/partial.h) for bvkit.dask and
// any other scheduler: opaque objects made from one chunk, merged exactly,
// finished once; they pickle through ToBytes / FromBytes. Passes release the GIL.
#include <nanobind/operators.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include <optional>
#include <string>
#include <vector>

#include "bindings.h"

namespace bvkit::python {

namespace {

using VecArray = nb::ndarray<const double, nb::shape<3>, nb::device::cpu>;

Vec3 VecOf(const VecArray& a) {
  auto v = a.view();
  return {v(0), v(1), v(2)};
}

Sphere SphereOf(const VecArray& center, double radius) {
  Sphere s;
  s.center = VecOf(center);
  s.radius = radius;
  return s;
}

nb::tuple SphereTuple(const Sphere& s) { return nb::make_tuple(ToArray(s.center), s.radius); }

nb::bytes BytesOf(const std::vector<uint8_t>& b) {
  return nb::bytes(reinterpret_cast<const char*>(b.data()), b.size());
}

/// to_bytes / from_bytes and pickling, for every partial type.
template <class T>
void AddBytes(nb::class_<T>& cls) {
  cls.def(
      "to_bytes", [](const T& p) { return BytesOf(p.ToBytes()); },
      "The partial as bytes (a versioned, checksummed format).");
  cls.def_static(
      "from_bytes", [](nb::bytes b) { return T::FromBytes(b.c_str(), b.size()); }, nb::arg("data"),
      "The partial from to_bytes' output; ValueError on a truncated, corrupted or foreign buffer.");
  cls.def("__getstate__", [](const T& p) { return BytesOf(p.ToBytes()); });
  cls.def("__setstate__", [](T& p, nb::bytes b) { new (&p) T(T::FromBytes(b.c_str(), b.size())); });
  cls.def(nb::self == nb::self);
}

template <class Make>
auto Released(Make&& make) {
  nb::gil_scoped_release release;
  return make();
}

}  // namespace

void RegisterPartials(nb::module_& m) {
  auto aabb = nb::class_<AabbPartial>(m, "AabbPartial", "The exact box of a chunk (bvkit/partial.h).");
  aabb.def(nb::init<>())
      .def_static(
          "of",
          [](const PointsArray& points, size_t first, const std::string& target, int threads) {
            const PointsView view = PointsFromArray(points);
            const Options options = MakeOptions(target, threads);
            return Released([&] { return AabbPartial::Of(view, first, options); });
          },
          nb::arg("points"), nb::arg("first") = 0, nb::arg("target") = "", nb::arg("threads") = 0)
      .def("merge", &AabbPartial::Merge, nb::arg("other"))
      .def_prop_ro("empty", &AabbPartial::empty)
      .def("finish", [](const AabbPartial& p) {
        const Aabb box = p.Finish();
        return nb::make_tuple(ToArray(box.lo), ToArray(box.hi));
      });
  AddBytes(aabb);

  auto kdop = nb::class_<KdopPartial>(m, "KdopPartial", "A k-DOP's raw extents over a chunk (bvkit/partial.h).");
  kdop.def(nb::init<>())
      .def_static(
          "of",
          [](const PointsArray& points, int k, const std::optional<NormalsArray>& normals, const VecArray& origin,
             size_t first, bool extremes, bool wide, const std::string& target, int threads) {
            const PointsView view = PointsFromArray(points);
            const NormalSet set = MakeNormalSet(k, normals);
            const Vec3 o = VecOf(origin);
            const Options options = MakeOptions(target, threads);
            return Released([&] { return KdopPartial::Of(view, set, o, first, extremes, wide, options); });
          },
          nb::arg("points"), nb::arg("k") = 26, nb::arg("normals") = nb::none(), nb::arg("origin"),
          nb::arg("first") = 0, nb::arg("extremes") = false, nb::arg("wide") = false, nb::arg("target") = "",
          nb::arg("threads") = 0)
      .def("merge", &KdopPartial::Merge, nb::arg("other"))
      .def_prop_ro("empty", &KdopPartial::empty)
      .def_prop_ro("needs_wide", &KdopPartial::needs_wide)
      .def_prop_ro("has_extremes", &KdopPartial::has_extremes)
      .def("finish",
           [](const KdopPartial& p) {
             const Kdop kdop = p.Finish();
             return nb::make_tuple(ToArray(kdop.normals), ToArray(kdop.lo), ToArray(kdop.hi));
           })
      .def("finish_extremes",
           [](const KdopPartial& p) {
             const KdopExtremes e = p.FinishExtremes();
             return nb::make_tuple(ToArray(e.kdop.normals), ToArray(e.kdop.lo), ToArray(e.kdop.hi),
                                   ToIndexArray(e.argmin), ToIndexArray(e.argmax));
           })
      .def("epos_initial", [](const KdopPartial& p) { return SphereTuple(EposInitialSphere(p)); })
      .def("ritter_initial", [](const KdopPartial& p) { return SphereTuple(RitterInitialSphere(p)); });
  AddBytes(kdop);

  auto growth = nb::class_<SphereGrowthPartial>(m, "SphereGrowthPartial",
                                                "EPOS's / Ritter's growth candidates of a chunk (bvkit/partial.h).");
  growth.def(nb::init<>())
      .def_static(
          "of",
          [](const PointsArray& points, const VecArray& center, double radius, size_t first, const std::string& target,
             int threads) {
            const PointsView view = PointsFromArray(points);
            const Sphere initial = SphereOf(center, radius);
            const Options options = MakeOptions(target, threads);
            return Released([&] { return SphereGrowthPartial::Of(view, initial, first, options); });
          },
          nb::arg("points"), nb::arg("center"), nb::arg("radius"), nb::arg("first") = 0, nb::arg("target") = "",
          nb::arg("threads") = 0)
      .def("merge", &SphereGrowthPartial::Merge, nb::arg("other"))
      .def("__len__", &SphereGrowthPartial::size)
      .def("finish", [](const SphereGrowthPartial& p) { return SphereTuple(Released([&] { return p.Finish(); })); });
  AddBytes(growth);

  auto far = nb::class_<FarPointsPartial>(m, "FarPointsPartial",
                                          "One core-set round's distance pass over a chunk (bvkit/partial.h).");
  far.def(nb::init<>())
      .def("merge", &FarPointsPartial::Merge, nb::arg("other"))
      .def_prop_ro("violator_count", &FarPointsPartial::violator_count);
  AddBytes(far);

  nb::class_<MinimumSphereSearch>(m, "MinimumSphereSearch",
                                  "The exact sphere's core-set loop, one pass at a time (bvkit/partial.h).")
      .def(nb::init<const KdopPartial&, int>(), nb::arg("extremes26"),
           nb::arg("rounds_before_doubling") = MinimumSphereSearch::kRoundsBeforeDoubling)
      .def_prop_ro("round_sphere", [](const MinimumSphereSearch& s) { return SphereTuple(s.round_sphere()); })
      .def_prop_ro("keep", &MinimumSphereSearch::keep)
      .def_static(
          "scan_round",
          [](const PointsArray& points, const VecArray& center, double radius, size_t keep, size_t first,
             const std::string& target, int threads) {
            const PointsView view = PointsFromArray(points);
            const Sphere round = SphereOf(center, radius);
            const Options options = MakeOptions(target, threads);
            return Released([&] { return MinimumSphereSearch::ScanRound(view, round, keep, first, options); });
          },
          nb::arg("points"), nb::arg("center"), nb::arg("radius"), nb::arg("keep"), nb::arg("first") = 0,
          nb::arg("target") = "", nb::arg("threads") = 0)
      .def(
          "scan",
          [](const MinimumSphereSearch& s, const PointsArray& points, size_t first, const std::string& target,
             int threads) {
            const PointsView view = PointsFromArray(points);
            const Options options = MakeOptions(target, threads);
            return Released([&] { return s.Scan(view, first, options); });
          },
          nb::arg("points"), nb::arg("first") = 0, nb::arg("target") = "", nb::arg("threads") = 0)
      .def(
          "advance",
          [](MinimumSphereSearch& s, const FarPointsPartial& all) { return Released([&] { return s.Advance(all); }); },
          nb::arg("all"))
      .def_prop_ro("done", &MinimumSphereSearch::done)
      .def_prop_ro("rounds", &MinimumSphereSearch::rounds)
      .def("result", [](const MinimumSphereSearch& s) {
        const MinimumSphere r = s.Result();
        return nb::make_tuple(ToArray(r.sphere.center), r.sphere.radius, ToIndexArray(r.support));
      });
}

}  // namespace bvkit::python
