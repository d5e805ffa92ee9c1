// bvkit._core.pass_*: one pass of an algorithm over one chunk, for bvkit.dask
// (src/core/passes.h). Thin, zero-copy, GIL released; every result is plain
// numpy arrays and numbers, so chunk results pickle for process schedulers.
// The caller merges chunk results; positions are relative to the chunk.
#include <nanobind/stl/optional.h>

#include <optional>
#include <vector>

#include "bindings.h"
#include "core/exact_sphere.h"
#include "core/passes.h"

namespace bvkit::python {

namespace {

using VecArray = nb::ndarray<const double, nb::shape<3>, nb::device::cpu>;
using ValuesArray = nb::ndarray<const double, nb::ndim<1>, nb::device::cpu>;

Vec3 VecOf(const VecArray& a) {
  auto v = a.view();
  return {v(0), v(1), v(2)};
}

std::vector<double> ValuesOf(const ValuesArray& a) {
  auto v = a.view();
  std::vector<double> out(a.shape(0));
  for (size_t i = 0; i < out.size(); ++i) out[i] = v(i);
  return out;
}

const internal::ResolvedTarget& BestTarget() {
  static const internal::ResolvedTarget target = internal::ResolveTarget("");
  return target;
}

nb::object IndexOrNone(const std::vector<size_t>& indices, bool wanted) {
  if (!wanted) return nb::none();
  return nb::cast(ToIndexArray(indices));
}

/// (min, max, argmin|None, argmax|None, box_lo, box_hi, origin, maybe_nonfinite, scale_exp).
nb::tuple KdopChunk(const PointsArray& points, int k, const VecArray& origin, bool extremes, bool wide) {
  const PointsView view = PointsFromArray(points);
  const NormalSet normals = NormalSet::Fixed(k);
  const Vec3 o = VecOf(origin);
  internal::KdopRaw raw;
  bool flag = false;
  {
    nb::gil_scoped_release release;
    raw = wide ? internal::ChunkKdopRawWide(view, normals, extremes, o)
               : internal::ChunkKdopRaw(view, normals, extremes, o, BestTarget(), &flag);
  }
  return nb::make_tuple(ToArray(raw.min), ToArray(raw.max), IndexOrNone(raw.argmin, extremes),
                        IndexOrNone(raw.argmax, extremes), ToArray(raw.box.lo), ToArray(raw.box.hi),
                        ToArray(raw.origin), flag, raw.scale_exp);
}

nb::tuple FinishKdop(int k, bool float32, const ValuesArray& min, const ValuesArray& max,
                     const VecArray& box_lo, const VecArray& box_hi, const VecArray& origin, bool in_double,
                     int scale_exp, const VecArray& exact_lo, const VecArray& exact_hi) {
  const NormalSet normals = NormalSet::Fixed(k);
  internal::KdopRaw raw;
  raw.min = ValuesOf(min);
  raw.max = ValuesOf(max);
  if (raw.min.size() != normals.size() || raw.max.size() != normals.size()) {
    throw nb::value_error("min and max must have one value per direction of the k-DOP");
  }
  raw.box.lo = VecOf(box_lo);
  raw.box.hi = VecOf(box_hi);
  raw.origin = VecOf(origin);
  raw.in_double = in_double;
  raw.scale_exp = scale_exp;
  raw.exact_box.lo = VecOf(exact_lo);
  raw.exact_box.hi = VecOf(exact_hi);
  const Kdop kdop = internal::FinishKdop(raw, normals, float32 ? ScalarType::kFloat32 : ScalarType::kFloat64);
  return nb::make_tuple(ToArray(kdop.normals), ToArray(kdop.lo), ToArray(kdop.hi));
}

bool NeedsWide(const VecArray& box_lo, const VecArray& box_hi, bool float32) {
  Aabb box;
  box.lo = VecOf(box_lo);
  box.hi = VecOf(box_hi);
  return internal::NeedsWidePass(box, float32 ? ScalarType::kFloat32 : ScalarType::kFloat64);
}

nb::tuple AabbChunk(const PointsArray& points) {
  const PointsView view = PointsFromArray(points);
  Aabb box;
  bool flag = false;
  {
    nb::gil_scoped_release release;
    box = internal::ChunkAabb(view, BestTarget(), &flag);
  }
  return nb::make_tuple(ToArray(box.lo), ToArray(box.hi), flag);
}

template <Sphere (*Initial)(const PointsView&)>
nb::tuple InitialSphere(const PointsArray& points) {
  const PointsView view = PointsFromArray(points);
  if (view.size() == 0) throw nb::value_error("no extremal points");
  Sphere s;
  {
    nb::gil_scoped_release release;
    s = Initial(view);
  }
  return nb::make_tuple(ToArray(s.center), s.radius);
}

Int64Array GrowthCandidates(const PointsArray& points, const VecArray& center, double radius) {
  const PointsView view = PointsFromArray(points);
  const Vec3 c = VecOf(center);
  std::vector<size_t> out;
  {
    nb::gil_scoped_release release;
    out = internal::ChunkGrowthCandidates(view, c, radius, BestTarget());
  }
  return ToIndexArray(out);
}

nb::tuple Growth(const PointsArray& points, const VecArray& center, double radius) {
  const PointsView view = PointsFromArray(points);
  Vec3 c = VecOf(center);
  {
    nb::gil_scoped_release release;
    internal::GrowthOver(view, c, radius, BestTarget());
  }
  return nb::make_tuple(ToArray(c), radius);
}

nb::tuple SolveCandidates(const PointsArray& points) {
  const PointsView view = PointsFromArray(points);
  if (view.size() == 0) throw nb::value_error("no candidate points");
  internal::CandidateSphere out;
  {
    nb::gil_scoped_release release;
    out = internal::SolveCandidates(view);
  }
  return nb::make_tuple(ToArray(out.sphere.center), out.sphere.radius, ToIndexArray(out.support));
}

/// (violator_count, max_upper_distance, violators int64, violator_distances).
nb::tuple FarPointsChunk(const PointsArray& points, const VecArray& center, double r, double tolerance,
                         size_t keep) {
  const PointsView view = PointsFromArray(points);
  const Vec3 c = VecOf(center);
  kernels::FarPoints far;
  {
    nb::gil_scoped_release release;
    far = internal::ChunkFarPoints(view, c, r, tolerance, keep, BestTarget());
  }
  return nb::make_tuple(far.violator_count, far.max_upper_distance, ToIndexArray(far.violators),
                        ToArray(far.violator_distances));
}

}  // namespace

void RegisterPasses(nb::module_& m) {
  m.attr("core_set_tolerance") = internal::kCoreSetTolerance;
  m.attr("core_set_add_per_round") = internal::kCoreSetAddPerRound;
  m.attr("core_set_max_rounds") = internal::kMaxCoreSetRounds;
  m.def("pass_kdop", &KdopChunk, nb::arg("points"), nb::arg("k"), nb::arg("origin"), nb::arg("extremes"),
        nb::arg("wide") = false,
        "Raw k-DOP of one chunk relative to `origin` (the whole set's first point):\n"
        "(min, max, argmin|None, argmax|None, box_lo, box_hi, origin, maybe_nonfinite, scale_exp).\n"
        "wide=True is the engine's double-precision redo (pass_needs_wide).");
  m.def("pass_needs_wide", &NeedsWide, nb::arg("box_lo"), nb::arg("box_hi"), nb::arg("float32"),
        "Whether a k-DOP pass over points in this exact box must be redone wide.");
  m.def("pass_finish_kdop", &FinishKdop, nb::arg("k"), nb::arg("float32"), nb::arg("min"), nb::arg("max"),
        nb::arg("box_lo"), nb::arg("box_hi"), nb::arg("origin"), nb::arg("in_double"), nb::arg("scale_exp"),
        nb::arg("exact_lo"), nb::arg("exact_hi"),
        "(unit normals, lo, hi): FinishKdop on merged raw chunk values.");
  m.def("pass_aabb", &AabbChunk, nb::arg("points"),
        "(lo, hi, maybe_nonfinite): exact box of one chunk, -0 not canonicalised.");
  m.def("pass_epos_initial", &InitialSphere<internal::EposInitialFromPoints>, nb::arg("points"),
        "(center, radius): EPOS's initial sphere of the distinct extremal points, in index order.");
  m.def("pass_ritter_initial", &InitialSphere<internal::RitterInitialFromPoints>, nb::arg("points"),
        "(center, radius): Ritter's initial sphere of the six axis extremes (argmin x y z, argmax x y z).");
  m.def("pass_growth_candidates", &GrowthCandidates, nb::arg("points"), nb::arg("center"),
        nb::arg("radius"), "Positions (int64) of the points a growth pass from this sphere must visit.");
  m.def("pass_growth", &Growth, nb::arg("points"), nb::arg("center"), nb::arg("radius"),
        "(center, radius) after the growth pass over the points in order.");
  m.def("pass_solve_candidates", &SolveCandidates, nb::arg("points"),
        "(center, radius, support positions): one core-set round's exact sphere of the candidates.");
  m.def("pass_far_points", &FarPointsChunk, nb::arg("points"), nb::arg("center"), nb::arg("r"),
        nb::arg("tolerance"), nb::arg("keep"),
        "(violator_count, max_upper_distance, violators, distances): the exact solver's pass on one chunk.");
}

}  // namespace bvkit::python
