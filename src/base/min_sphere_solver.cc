// Minimum enclosing sphere: Welzl's move-to-front recursion (E. Welzl,
// "Smallest enclosing disks (balls and ellipsoids)", 1991) driven by
// Gaertner's pivoting (B. Gaertner, "Fast and robust smallest enclosing
// balls", ESA 1999).
//
// Outline. The current ball is always the smallest sphere through a support
// set S of at most 4 points. A pivot round scans all points for the one
// farthest outside the ball, p, and replaces the ball by mb(S + p), computed by
// the move-to-front recursion over the tiny list S with p forced onto the
// boundary (p is on the boundary of mb(S + p) because it lies outside mb(S)).
// In exact arithmetic the radius grows strictly every round, so rounds cannot
// repeat a support set, and the loop ends when no point lies outside. Each
// round costs one O(n) scan plus O(1) recursion; few rounds are needed in
// practice (1 to 10 on the tests' inputs, up to 1e6 points), hence expected
// O(n) time.
//
// Hardening, for the rounding that exact-arithmetic proofs ignore:
//  - All arithmetic runs in a local frame: coordinates relative to the first
//    point (one rounding, relative to the set's extent rather than to the
//    coordinates' size), scaled by a power of two (exact) so that the largest
//    lies in [0.5, 1). Squares then neither overflow nor underflow whatever
//    the input's magnitude (1e-300 and 1e300 alike), and a set far from the
//    origin but tiny keeps its relative accuracy.
//  - "Outside" means outside by more than a relative tolerance, so points that
//    are on the sphere up to rounding (co-spherical input, lattices full of
//    ties, duplicates) never trigger pushes; this is where plain Miniball loops.
//  - A push whose point is affinely dependent on the support (up to a relative
//    tolerance) is rejected instead of dividing by ~0.
//  - Each round's result is certified on its at most 5 points: all contained,
//    and the center inside the support's convex hull (barycentric coordinates
//    >= 0). When rounding decides near-ties, move-to-front alone may end with
//    a support whose hull misses the center, or leave a rejected point
//    outside; then the round is redone by trying every subset of its at most
//    5 points, which always yields a certified ball.
//  - The pivot loop is bounded (MaxPivotRounds) and also stops when a support
//    set comes back (a numerical cycle); the best ball found is then enlarged
//    to contain every point. Either way the last scan doubles as the final
//    enclosing pass, so every point is inside the returned radius.

#include "base/min_sphere_solver.h"

#include "base/rounding.h"
#include "base/small_buffer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace bvkit::internal {
namespace {

constexpr int kMaxSupport = 4;
// A point is outside the ball when |p - c|^2 > r^2 (1 + kExcessTolerance): far
// above the rounding noise of |p - c|^2 for points on the sphere (~1e-15), far
// below the accuracy we promise (radius to 1e-12).
constexpr double kExcessTolerance = 1e-13;
// A pushed point is affinely dependent on the support when its distance to
// the support's affine hull, squared, is below this times the support's
// squared size. The resulting sphere would be ill-conditioned or singular.
constexpr double kDependenceTolerance = 1e-14;
// A round's ball is certified when every barycentric coordinate of its center
// is >= -kLambdaTolerance and each of its points is within
// r^2 (1 + kContainTolerance).
constexpr double kLambdaTolerance = 1e-10;
constexpr double kContainTolerance = 1e-12;

// The pivot loop's hard bound: 64 + 4 * ceil(log2(n + 1)) rounds (144 for
// n = 1e6). Gaertner reports, and the tests observe, far fewer; the bound only
// guards against a numerical cycle, each round costing one O(n) scan.
size_t MaxPivotRounds(size_t n) {
  size_t bits = 0;
  while (bits < 64 && (n >> bits) != 0) ++bits;
  return 64 + 4 * bits;
}

// The points forced onto the boundary, kept affinely independent, and the
// smallest sphere through them (its center lies in their affine hull). Push
// adds a point in O(1) with one Gram-Schmidt step, as Miniball does; Pop
// undoes the last Push. Center and radius of every prefix are kept, because
// the recursion pushes onto a prefix after a deeper level is popped.
class SupportSet {
 public:
  int size() const { return size_; }
  void Clear() { size_ = 0; }
  void Pop() { --size_; }
  const Vec3& center() const { return center_[size_ - 1]; }
  double squared_radius() const { return squared_radius_[size_ - 1]; }

  // Adds p and moves the center so that p is on the sphere too. Returns false,
  // changing nothing, when the set is full or p is affinely dependent on it.
  bool Push(const Vec3& p) {
    if (size_ == kMaxSupport) return false;
    const int i = size_;
    if (i == 0) {
      points_[0] = p;
      center_[0] = p;
      squared_radius_[0] = 0.0;
      scale_sq_[0] = 0.0;
      size_ = 1;
      return true;
    }
    const Vec3 offset = p - points_[0];
    // The part of the offset orthogonal to the earlier directions. Modified
    // Gram-Schmidt, run twice: one pass leaves a residual non-orthogonality
    // of order u * |offset| / |w|, too much when p is nearly in the hull.
    Vec3 w = offset;
    for (int j = 1; j < i; ++j) coeff_[i][j] = 0.0;
    for (int pass = 0; pass < 2; ++pass) {
      for (int j = 1; j < i; ++j) {
        const double a = Dot(ortho_[j], w) / ortho_sq_[j];
        w = w - ortho_[j] * a;
        coeff_[i][j] += a;
      }
    }
    const double w_sq = LengthSquared(w);
    const double scale_sq = std::max(scale_sq_[i - 1], LengthSquared(offset));
    // Written as !(a > b) so that a NaN also rejects.
    if (!(w_sq > kDependenceTolerance * scale_sq)) return false;
    // Moving the center along w keeps it equidistant from the earlier points;
    // the step that also reaches p is e / (2 |w|^2), where e is p's excess
    // over the previous sphere.
    const double excess = LengthSquared(p - center_[i - 1]) - squared_radius_[i - 1];
    const double step = excess / (2.0 * w_sq);
    const Vec3 c = center_[i - 1] + w * step;
    points_[i] = p;
    ortho_[i] = w;
    ortho_sq_[i] = w_sq;
    step_[i] = step;
    center_[i] = c;
    scale_sq_[i] = scale_sq;
    // The largest distance to a support point, rather than the incremental
    // r^2 + e^2 / (4 |w|^2): the computed ball then contains its own support.
    double r_sq = 0.0;
    for (int j = 0; j <= i; ++j) r_sq = std::max(r_sq, LengthSquared(points_[j] - c));
    squared_radius_[i] = r_sq;
    size_ = i + 1;
    return true;
  }

  // Barycentric coordinates lambda[0..size()) of center() with respect to the
  // points. center - q0 = sum_j step_j w_j and q_k - q0 = w_k + sum_{j<k}
  // coeff_kj w_j, so the coefficients mu_k of the q_k - q0 solve a triangular
  // system: mu_j + sum_{k>j} mu_k coeff_kj = step_j.
  void Barycentric(double* lambda) const {
    double sum = 0.0;
    for (int j = size_ - 1; j >= 1; --j) {
      double mu = step_[j];
      for (int k = j + 1; k < size_; ++k) mu -= lambda[k] * coeff_[k][j];
      lambda[j] = mu;
      sum += mu;
    }
    lambda[0] = 1.0 - sum;
  }

 private:
  int size_ = 0;
  Vec3 points_[kMaxSupport];
  Vec3 ortho_[kMaxSupport];  // [i >= 1]: w_i, the new direction of point i
  double ortho_sq_[kMaxSupport] = {};
  double coeff_[kMaxSupport][kMaxSupport] = {};
  double step_[kMaxSupport] = {};
  Vec3 center_[kMaxSupport];
  double squared_radius_[kMaxSupport] = {};
  double scale_sq_[kMaxSupport] = {};  // max |q_j - q0|^2 over j <= i
};

// A sphere in the scaled frame with the input indices of its support.
struct Ball {
  Vec3 center;
  double squared_radius = -1.0;
  size_t support[kMaxSupport] = {};
  int support_size = 0;
  double min_lambda = 1.0;  // smallest barycentric coordinate of the center
};

// The map from input coordinates to the solver's: local(p) = (p s1 - o) s2,
// with o = points[0] s1. s1 is 1, or 1/2 when the coordinates are so large
// that a difference overflows; s2 = 2^shift brings the largest local
// coordinate to [0.5, 1). Both scalings are exact.
struct Frame {
  double pre_scale = 1.0;
  Vec3 origin;
  double scale = 1.0;
  int shift = 0;
  size_t farthest = 0;  // a point far from points[0], the first pivot
  bool all_equal = true;

  Vec3 Local(const Vec3& p) const {
    return Vec3((p.x * pre_scale - origin.x) * scale, (p.y * pre_scale - origin.y) * scale,
                (p.z * pre_scale - origin.z) * scale);
  }
  Vec3 Global(const Vec3& c) const {
    const Vec3 unscaled(std::ldexp(c.x, -shift), std::ldexp(c.y, -shift), std::ldexp(c.z, -shift));
    return (unscaled + origin) * (1.0 / pre_scale);
  }
  double GlobalLength(double local_length) const { return std::ldexp(local_length, -shift) * (1.0 / pre_scale); }
};

// The largest |coordinate| of d_i = points[i] * pre_scale - origin, and in
// *farthest the i with the largest |d_i|^2, or with the largest coordinate
// when the squares overflow or underflow (only a heuristic for the pivot).
double MaxOffset(const Vec3* points, size_t n, double pre_scale, const Vec3& origin, size_t* farthest) {
  double max_offset = 0.0, max_d_sq = 0.0;
  size_t max_offset_index = 0, max_d_sq_index = 0;
  for (size_t i = 0; i < n; ++i) {
    const Vec3 d = points[i] * pre_scale - origin;
    const double offset = std::max(std::fabs(d.x), std::max(std::fabs(d.y), std::fabs(d.z)));
    const double d_sq = LengthSquared(d);
    if (offset > max_offset) max_offset = offset, max_offset_index = i;
    if (d_sq > max_d_sq) max_d_sq = d_sq, max_d_sq_index = i;
  }
  const bool squares_ok = max_d_sq >= 0x1p-1000 && max_d_sq <= 0x1p1000;
  *farthest = squares_ok ? max_d_sq_index : max_offset_index;
  return max_offset;
}

Frame MakeFrame(const Vec3* points, size_t n) {
  Frame frame;
  frame.origin = points[0];
  double max_local = MaxOffset(points, n, 1.0, frame.origin, &frame.farthest);
  if (max_local >= 0x1p1023) {
    // A difference may have overflowed (coordinates near +-DBL_MAX): halve.
    frame.pre_scale = 0.5;
    frame.origin = points[0] * 0.5;
    max_local = MaxOffset(points, n, 0.5, frame.origin, &frame.farthest);
  }
  frame.all_equal = !(max_local > 0.0);
  // The clamp keeps 2^shift finite: for all-subnormal differences the largest
  // local magnitude is then >= 2^-51, still safe to square.
  int exponent = 0;
  if (max_local > 0.0 && std::isfinite(max_local)) std::frexp(max_local, &exponent);
  frame.shift = std::min(-exponent, 1023);
  frame.scale = std::ldexp(1.0, frame.shift);
  return frame;
}

// A support set as sorted input indices, unused slots last.
using SupportKey = std::array<size_t, kMaxSupport>;

SupportKey KeyOf(const Ball& ball) {
  SupportKey key;
  key.fill(std::numeric_limits<size_t>::max());
  std::copy(ball.support, ball.support + ball.support_size, key.begin());
  std::sort(key.begin(), key.end());
  return key;
}

/// The support sets of the rounds so far. Most solves take a few rounds, so
/// the first kInline live on the stack (a heap buffer reserved for all
/// MaxPivotRounds was most of the allocations of a small solve).
class SeenSupports {
 public:
  bool Contains(const SupportKey& key) const {
    const size_t inline_count = std::min(count_, kInline);
    for (size_t i = 0; i < inline_count; ++i) {
      if (inline_[i] == key) return true;
    }
    return std::find(more_.begin(), more_.end(), key) != more_.end();
  }
  void Add(const SupportKey& key) {
    if (count_ < kInline) {
      inline_[count_] = key;
    } else {
      more_.push_back(key);
    }
    ++count_;
  }

 private:
  static constexpr size_t kInline = 16;
  std::array<SupportKey, kInline> inline_;
  std::vector<SupportKey> more_;
  size_t count_ = 0;
};

class PivotSolver {
 public:
  PivotSolver(const Vec3* points, size_t n, const Frame& frame) : points_(points), n_(n), frame_(frame) {}

  // Runs the pivot loop. Returns the ball and sets *squared_radius to a
  // squared radius that encloses every point (in the scaled frame).
  Ball Run(size_t* rounds, double* squared_radius) {
    // The first ball is points[0] alone (local origin, radius 0).
    support_.Clear();
    support_.Push(Point(0));
    support_index_[0] = 0;
    RecordBall();
    *rounds = 0;
    *squared_radius = 0.0;
    if (frame_.all_equal) return ball_;

    const size_t max_rounds = MaxPivotRounds(n_);
    SeenSupports seen;  // the support of every round's ball
    // Every other point lies outside the first ball, so any may be the first
    // pivot; the frame's pass already found the farthest, which saves a scan.
    PivotRound(frame_.farthest);
    *rounds = 1;
    Ball best;
    double best_enclosing = std::numeric_limits<double>::infinity();
    for (;;) {
      size_t farthest = 0;
      const double max_d_sq = FarthestPoint(&farthest);
      const double enclosing = std::max(ball_.squared_radius, max_d_sq);
      if (max_d_sq - ball_.squared_radius <= kExcessTolerance * ball_.squared_radius) {
        // Converged: this scan was the final enclosing pass.
        *squared_radius = enclosing;
        return ball_;
      }
      if (enclosing < best_enclosing) {
        best = ball_;
        best_enclosing = enclosing;
      }
      // In exact arithmetic the radius grows every round, so no support set
      // comes back; if one does, rounding has taken over and the rounds would
      // cycle. (The radius itself cannot tell: near ties it may grow by only
      // about the square of the pivot's relative excess, below double
      // resolution for an excess of 1e-9, while the center still moves.)
      const SupportKey key = KeyOf(ball_);
      if (*rounds == max_rounds || seen.Contains(key)) break;
      seen.Add(key);
      PivotRound(farthest);
      ++*rounds;
    }
    *squared_radius = best_enclosing;
    return best;
  }

 private:
  Vec3 Point(size_t i) const { return frame_.Local(points_[i]); }

  // The point farthest from the ball's center; returns its squared distance.
  // The inner loop of the whole solver: no branches but the rare new maximum.
  double FarthestPoint(size_t* index) const {
    const double cx = ball_.center.x, cy = ball_.center.y, cz = ball_.center.z;
    const double s1 = frame_.pre_scale, s2 = frame_.scale;
    const double ox = frame_.origin.x, oy = frame_.origin.y, oz = frame_.origin.z;
    double best = -1.0;
    size_t best_index = 0;
    for (size_t i = 0; i < n_; ++i) {
      // Frame::Local, spelled out so that the loop keeps everything in registers.
      const double dx = (points_[i].x * s1 - ox) * s2 - cx;
      const double dy = (points_[i].y * s1 - oy) * s2 - cy;
      const double dz = (points_[i].z * s1 - oz) * s2 - cz;
      const double d_sq = dx * dx + dy * dy + dz * dz;
      if (d_sq > best) {
        best = d_sq;
        best_index = i;
      }
    }
    *index = best_index;
    return best;
  }

  bool Outside(const Vec3& p, const Ball& ball, double tolerance) const {
    return LengthSquared(p - ball.center) - ball.squared_radius > tolerance * ball.squared_radius;
  }

  // The current ball becomes the sphere of the support set.
  void RecordBall() {
    ball_.center = support_.center();
    ball_.squared_radius = support_.squared_radius();
    ball_.support_size = support_.size();
    double lambda[kMaxSupport];
    support_.Barycentric(lambda);
    ball_.min_lambda = 1.0;
    for (int j = 0; j < support_.size(); ++j) {
      ball_.support[j] = support_index_[j];
      ball_.min_lambda = std::min(ball_.min_lambda, lambda[j]);
    }
  }

  // Welzl's move-to-front recursion on list_[0..end) with the support set
  // forced onto the boundary. Each level loops over a shorter prefix than its
  // caller's (end <= 4 at the top), so a round makes at most 2^4 - 1 = 15
  // pushes: the recursion always terminates.
  void Mtf(int end) {
    if (support_.size() == kMaxSupport) return;
    for (int k = 0; k < end; ++k) {
      const size_t index = list_[k];
      const Vec3 p = Point(index);
      if (!Outside(p, ball_, kExcessTolerance)) continue;
      support_index_[support_.size()] = index;
      if (!support_.Push(p)) continue;  // dependent: the certificate catches it
      RecordBall();
      Mtf(k);
      support_.Pop();
      // Move to front: points that were outside are likely needed again.
      for (int j = k; j > 0; --j) list_[j] = list_[j - 1];
      list_[0] = index;
    }
  }

  // Replaces the ball by mb(S + pivot), S the current support.
  void PivotRound(size_t pivot) {
    size_t candidates[kMaxSupport + 1];
    int list_size = 0;
    for (int j = 0; j < ball_.support_size; ++j) {
      if (ball_.support[j] != pivot) list_[list_size++] = ball_.support[j];
    }
    std::copy(list_, list_ + list_size, candidates);
    candidates[list_size] = pivot;
    const int candidate_count = list_size + 1;

    support_.Clear();
    support_.Push(Point(pivot));
    support_index_[0] = pivot;
    RecordBall();
    Mtf(list_size);
    support_.Pop();

    if (!Certified(candidates, candidate_count)) SolveBySubsets(candidates, candidate_count);
  }

  bool Certified(const size_t* candidates, int count) const {
    if (!(ball_.min_lambda >= -kLambdaTolerance)) return false;
    for (int j = 0; j < count; ++j) {
      if (Outside(Point(candidates[j]), ball_, kContainTolerance)) return false;
    }
    return true;
  }

  // The minimum ball of at most 5 points by trying every subset of at most 4
  // as the support: the smallest sphere through a subset whose center is in
  // its hull and which contains all the points. Singletons always qualify on
  // the hull test, so when rounding rejects every subset the best singleton,
  // enlarged to contain the rest, is taken instead.
  void SolveBySubsets(const size_t* candidates, int count) {
    Ball best, fallback;
    best.squared_radius = std::numeric_limits<double>::infinity();
    fallback.squared_radius = std::numeric_limits<double>::infinity();
    for (unsigned mask = 1; mask < (1u << count); ++mask) {
      int bits = 0;
      for (int j = 0; j < count; ++j) bits += (mask >> j) & 1u;
      if (bits > kMaxSupport) continue;
      support_.Clear();
      bool independent = true;
      for (int j = 0; j < count && independent; ++j) {
        if ((mask >> j) & 1u) {
          support_index_[support_.size()] = candidates[j];
          independent = support_.Push(Point(candidates[j]));
        }
      }
      if (!independent) continue;
      RecordBall();
      if (!(ball_.min_lambda >= -kLambdaTolerance)) continue;
      double max_d_sq = 0.0;
      for (int j = 0; j < count; ++j) {
        max_d_sq = std::max(max_d_sq, LengthSquared(Point(candidates[j]) - ball_.center));
      }
      if (max_d_sq - ball_.squared_radius <= kContainTolerance * ball_.squared_radius) {
        if (ball_.squared_radius < best.squared_radius) best = ball_;
      } else if (max_d_sq < fallback.squared_radius) {
        fallback = ball_;
        fallback.squared_radius = max_d_sq;
      }
    }
    support_.Clear();
    ball_ = best.squared_radius < std::numeric_limits<double>::infinity() ? best : fallback;
  }

  const Vec3* points_;
  size_t n_;
  Frame frame_;
  SupportSet support_;
  size_t support_index_[kMaxSupport] = {};  // input index of each support_ point
  Ball ball_;                               // the current ball
  size_t list_[kMaxSupport] = {};           // move-to-front list of a round
};

}  // namespace

SolvedSphere SolveMinimumSphere(const Vec3* points, size_t n) {
  SolvedSphere result;
  if (n == 0) return result;
  const Frame frame = MakeFrame(points, n);
  PivotSolver solver(points, n, frame);
  double squared_radius = 0.0;
  const Ball ball = solver.Run(&result.pivot_rounds, &squared_radius);
  result.center = frame.Global(ball.center);
  result.radius = frame.GlobalLength(std::sqrt(squared_radius));
  result.support.assign(ball.support, ball.support + ball.support_size);
  return result;
}

SolvedSphere SolveMinimumSphereGlobal(const Vec3* points, size_t n) {
  if (n == 0) return SolvedSphere();
  const int e = SafeScaleExponent(points, n);  // 0 unless near the double maximum
  const Vec3 origin = Scaled(points[0], -e);
  SmallBuffer<Vec3, 98> local(n);  // EPOS's extremes stay on the stack
  for (size_t i = 0; i < n; ++i) local[i] = Scaled(points[i], -e) - origin;
  SolvedSphere solved = SolveMinimumSphere(local.data(), n);
  // Add in the scaled frame, then scale back: |center - points[0]| may exceed
  // the double maximum (points[0] at +max, the center near -max / 8) where the
  // center itself does not.
  solved.center = ClampFinite(Scaled(solved.center + origin, e));
  if (e != 0) solved.radius = std::ldexp(solved.radius, e);
  return solved;
}

}  // namespace bvkit::internal
