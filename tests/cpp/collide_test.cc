// Collide / CollideAny / SelfCollide against the brute-force reference
// (ReferenceCollide: every triangle pair whose boxes touch, decided by the
// exact test, itself checked against GMP oracles in tri_tri_test.cc). Every
// volume type and mixed types, identity and random rigid motions, touching
// and coplanar configurations built on purpose, a mesh against itself, the
// Coal k-DOP defect (disjoint k-DOPs whose slabs overlap on some axes),
// power-of-two scalings, float32 vs float64, thread counts and first-hit.
#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bvkit/bvh.h"
#include "bvkit/collide.h"
#include "bvkit/compute.h"
#include "bvkit/errors.h"
#include "bvkit/kdop.h"
#include "bvkit/obb.h"
#include "collide/collide_frame.h"
#include "collide/node_tests.h"
#include "collide/reference_collide.h"
#include "testing/bvh_meshes.h"
#include "testing/point_sets.h"

namespace bvkit {
namespace {

using testing::TriangleMesh;

const char* const kVolumes[] = {"aabb", "kdop14", "kdop18", "kdop26", "sphere:epos26", "obb:dito26"};

BvhOptions Opts(const std::string& bv, size_t leaf = 4) {
  BvhOptions o;
  o.volume = BvhVolume::Parse(bv);
  o.leaf_size = leaf;
  o.options.threads = 1;
  return o;
}

PointsView View(const TriangleMesh& m) { return PointsView::Interleaved(m.xyz.data(), m.vertex_count()); }

Bvh Tree(const TriangleMesh& m, const std::string& bv, size_t leaf = 4) {
  return Bvh::BuildTriangles(View(m), m.faces.data(), m.face_count(), Opts(bv, leaf));
}

internal::TriangleMeshView RefView(const TriangleMesh& m) {
  return {m.xyz.data(), m.vertex_count(), m.faces.data(), m.face_count()};
}

std::vector<TrianglePair> Pairs(const TriangleMesh& a, const std::string& bva, const TriangleMesh& b,
                                const std::string& bvb, const RigidMotion* motion, int threads = 1,
                                CollideStats* stats = nullptr) {
  const Bvh ta = Tree(a, bva), tb = Tree(b, bvb);
  Options o;
  o.threads = threads;
  return Collide(ta, View(a), tb, View(b), motion, o, stats);
}

TriangleMesh Moved(TriangleMesh m, double scale, double dx, double dy, double dz) {
  for (size_t i = 0; i < m.xyz.size(); i += 3) {
    m.xyz[i] = m.xyz[i] * scale + dx;
    m.xyz[i + 1] = m.xyz[i + 1] * scale + dy;
    m.xyz[i + 2] = m.xyz[i + 2] * scale + dz;
  }
  return m;
}

/// A random rotation (unit quaternion from normals) and a translation of at most `shift`.
RigidMotion RandomMotion(testing::Rng& rng, double shift) {
  const std::array<double, 9> r = testing::RandomRotation(rng);
  const double t[3] = {rng.Uniform(-shift, shift), rng.Uniform(-shift, shift), rng.Uniform(-shift, shift)};
  return RigidMotion::FromRt(r.data(), t);
}

/// An n x n grid of unit squares (two triangles each) at heights z(i, j).
template <typename Z>
TriangleMesh Grid(int n, Z z) {
  TriangleMesh m;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) m.xyz.insert(m.xyz.end(), {double(i), double(j), z(i, j)});
  }
  auto id = [n](int i, int j) { return uint32_t(i * (n + 1) + j); };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      m.faces.insert(m.faces.end(),
                     {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return m;
}

TEST(Collide, EveryVolumeTypeEqualsTheReferenceUnderRandomMotions) {
  const TriangleMesh a = testing::Icosphere(3, 0.2, 1);  // 1280 triangles
  const TriangleMesh b = Moved(testing::Icosphere(3, 0.2, 2), 0.9, 0.4, 0.1, 0);
  testing::Rng rng(42);
  std::vector<RigidMotion> motions(4);
  const double shift[3] = {0.5, 0, 0};
  const double ident[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  motions[0] = RigidMotion::FromRt(ident, shift);  // a translation
  for (size_t k = 1; k < motions.size(); ++k) motions[k] = RandomMotion(rng, 0.6);
  for (const char* bv : kVolumes) {
    SCOPED_TRACE(bv);
    const auto identity = Pairs(a, bv, b, bv, nullptr);
    EXPECT_EQ(identity, internal::ReferenceCollide(RefView(a), RefView(b)));
    EXPECT_GT(identity.size(), 50u);
    for (const RigidMotion& m : motions) {
      const auto expected = internal::ReferenceCollide(RefView(a), RefView(b), &m);
      EXPECT_EQ(Pairs(a, bv, b, bv, &m), expected);
      EXPECT_GT(expected.size(), 20u);
    }
  }
}

TEST(Collide, MixedVolumeTypesEqualTheReference) {
  const TriangleMesh a = testing::Icosphere(2, 0.3, 3);  // 320 triangles
  const TriangleMesh b = Moved(testing::Icosphere(2, 0.3, 4), 1.1, 0.3, -0.2, 0.1);
  testing::Rng rng(7);
  const RigidMotion m = RandomMotion(rng, 0.3);
  const auto expected_id = internal::ReferenceCollide(RefView(a), RefView(b));
  const auto expected_m = internal::ReferenceCollide(RefView(a), RefView(b), &m);
  ASSERT_GT(expected_m.size(), 10u);
  for (const char* bva : kVolumes) {
    for (const char* bvb : {"aabb", "kdop6", "kdop14", "kdop18", "kdop26", "kdop98", "sphere:ritter", "sphere:epos26",
                            "sphere:exact", "obb:dito26", "obb:dito14", "obb:pca"}) {
      SCOPED_TRACE(std::string(bva) + " vs " + bvb);
      EXPECT_EQ(Pairs(a, bva, b, bvb, nullptr), expected_id);
      EXPECT_EQ(Pairs(a, bva, b, bvb, &m), expected_m);
    }
  }
}

TEST(Collide, AMeshAgainstItselfAndARotatedCopyOfAShared) {
  const TriangleMesh& frog = testing::LoadTriangleMesh("frog");  // 7,116 triangles
  testing::Rng rng(11);
  const RigidMotion m = RandomMotion(rng, 0.0);
  const auto self = internal::ReferenceCollide(RefView(frog), RefView(frog));
  const auto rotated = internal::ReferenceCollide(RefView(frog), RefView(frog), &m);
  EXPECT_GE(self.size(), frog.face_count());  // every triangle meets itself
  for (const char* bv : {"aabb", "kdop26", "obb:dito26", "sphere:epos26"}) {
    SCOPED_TRACE(bv);
    EXPECT_EQ(Pairs(frog, bv, frog, bv, nullptr), self);
    EXPECT_EQ(Pairs(frog, bv, frog, bv, &m), rotated);
  }
}

TEST(Collide, TouchingAndCoplanarConfigurations) {
  // a: a flat grid; b: a bumpy grid touching z = 0 at vertices, along edges
  // and in coplanar patches, shifted by half a cell; a copy shifted by exactly
  // one cell (shared edges, coplanar overlap); a copy rotated by 90 degrees
  // (entries 0 and +-1: the exact slab-matching path); b resting on a's top
  // face only at z = 2 (touching from above).
  const TriangleMesh a = Grid(6, [](int, int) { return 0.0; });
  const TriangleMesh bumpy = Moved(Grid(6, [](int i, int j) { return double((i + j) % 3) - 1.0; }), 1, 0.5, 0, 0);
  const TriangleMesh shifted = Moved(a, 1, 1, 0, 0);
  const TriangleMesh above = Grid(6, [](int i, int j) { return (i == 3 && j == 3) ? 0.0 : 1.0; });
  const double r90[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1}, t90[3] = {6, 0, 0};
  const RigidMotion m90 = RigidMotion::FromRt(r90, t90);
  const double c = std::cos(0.3), s = std::sin(0.3);
  const double rz[9] = {c, -s, 0, s, c, 0, 0, 0, 1}, tz[3] = {0.25, 0.5, 0};
  const RigidMotion mz = RigidMotion::FromRt(rz, tz);  // in-plane rotation: coplanar everywhere
  for (const char* bv : kVolumes) {
    SCOPED_TRACE(bv);
    for (const TriangleMesh* b : {&bumpy, &shifted, &above}) {
      const auto expected = internal::ReferenceCollide(RefView(a), RefView(*b));
      EXPECT_FALSE(expected.empty());
      EXPECT_EQ(Pairs(a, bv, *b, bv, nullptr), expected);
      EXPECT_EQ(Pairs(a, bv, *b, bv, &m90), internal::ReferenceCollide(RefView(a), RefView(*b), &m90));
      EXPECT_EQ(Pairs(a, bv, *b, bv, &mz), internal::ReferenceCollide(RefView(a), RefView(*b), &mz));
    }
    // b's 6 triangles around the dipped vertex (3, 3) touch a's 6 around it, at that point only.
    EXPECT_EQ(Pairs(a, bv, above, bv, nullptr).size(), 36u);
  }
}

TEST(Collide, DisjointKdopsWhoseSlabsOverlapOnSomeAxesArePruned) {
  // Two triangles in the parallel planes x + y + z = 0 and x + y + z = 1.5:
  // their boxes overlap on every axis, their 26-DOPs are separated only along
  // (1, 1, 1). A test that takes the smallest slab separation (Coal's defect)
  // reports overlap; the largest prunes the pair at the root.
  TriangleMesh a, b;
  a.xyz = {1, -1, 0, -1, 1, 0, 0, 1, -1};
  a.faces = {0, 1, 2};
  b.xyz = {1.5, 0, 0, 0, 1.5, 0, 0, 0, 1.5};
  b.faces = {0, 1, 2};
  // The same along (1, 1, 0), a direction of the 18- and 26-DOP.
  TriangleMesh c, d;
  c.xyz = {1, -1, 0, -1, 1, 0, 0, 0, 1};
  c.faces = {0, 1, 2};
  d.xyz = {1.5, 0, 0, 0, 1.5, 0, 0.75, 0.75, 1};
  d.faces = {0, 1, 2};
  for (const char* bv : {"kdop14", "kdop18", "kdop26"}) {
    SCOPED_TRACE(bv);
    CollideStats st;
    if (std::string(bv) != "kdop18") {
      EXPECT_TRUE(Pairs(a, bv, b, bv, nullptr, 1, &st).empty());
      EXPECT_EQ(st.node_tests, 1u);
      EXPECT_EQ(st.leaf_pairs, 0u);
    }
    EXPECT_TRUE(Pairs(c, bv, d, bv, nullptr, 1, &st).empty());
    EXPECT_EQ(st.node_tests, 1u);
    EXPECT_EQ(st.leaf_pairs, 0u);
  }
  // The boxes overlap: an AABB tree has to compare the triangles.
  CollideStats box;
  EXPECT_TRUE(Pairs(a, "aabb", b, "aabb", nullptr, 1, &box).empty());
  EXPECT_EQ(box.leaf_pairs, 1u);
  // Whole meshes: a sphere and a copy moved along (1, 1, 1) until the
  // 26-DOPs part while the boxes still overlap on every axis.
  const TriangleMesh s = testing::Icosphere(3, 0.0, 1);
  const double step = 2.1 / std::sqrt(3.0);  // 2.1 along (1, 1, 1): the unit spheres part
  const TriangleMesh far = Moved(s, 1, step, step, step);
  EXPECT_TRUE(internal::ReferenceCollide(RefView(s), RefView(far)).empty());
  CollideStats st;
  EXPECT_TRUE(Pairs(s, "kdop26", far, "kdop26", nullptr, 1, &st).empty());
  EXPECT_EQ(st.node_tests, 1u);
  CollideStats aabb;
  EXPECT_TRUE(Pairs(s, "aabb", far, "aabb", nullptr, 1, &aabb).empty());
  EXPECT_GT(aabb.node_tests, 1u);
}

TEST(Collide, PowerOfTwoScalingGivesTheSamePairs) {
  const TriangleMesh a = testing::Icosphere(3, 0.2, 5);
  const TriangleMesh b = Moved(testing::Icosphere(3, 0.2, 6), 1, 0.7, 0, 0);
  testing::Rng rng(3);
  const RigidMotion m = RandomMotion(rng, 0.2);
  const auto base = Pairs(a, "kdop26", b, "kdop26", &m);
  ASSERT_GT(base.size(), 10u);
  for (int e : {-20, -7, 9, 20}) {
    SCOPED_TRACE(e);
    const double k = std::ldexp(1.0, e);
    RigidMotion mk = m;
    for (double& t : mk.t) t *= k;
    for (const char* bv : kVolumes) {
      EXPECT_EQ(Pairs(Moved(a, k, 0, 0, 0), bv, Moved(b, k, 0, 0, 0), bv, &mk), base) << bv;
    }
  }
}

TEST(Collide, Float32AndFloat64VerticesWithTheSameValuesGiveTheSamePairs) {
  TriangleMesh a = testing::Icosphere(3, 0.2, 8);
  TriangleMesh b = Moved(testing::Icosphere(3, 0.2, 9), 1, 0.5, 0.2, 0);
  for (TriangleMesh* m : {&a, &b}) {
    for (double& v : m->xyz) v = double(float(v));
    m->xyz32.assign(m->xyz.begin(), m->xyz.end());
  }
  for (const char* bv : kVolumes) {
    SCOPED_TRACE(bv);
    const auto v64 = Pairs(a, bv, b, bv, nullptr);
    const PointsView a32 = PointsView::Interleaved(a.xyz32.data(), a.vertex_count());
    const PointsView b32 = PointsView::Interleaved(b.xyz32.data(), b.vertex_count());
    const Bvh ta = Bvh::BuildTriangles(a32, a.faces.data(), a.face_count(), Opts(bv));
    const Bvh tb = Bvh::BuildTriangles(b32, b.faces.data(), b.face_count(), Opts(bv));
    EXPECT_EQ(Collide(ta, a32, tb, b32), v64);
    EXPECT_FALSE(v64.empty());
  }
}

TEST(Collide, ThreadCountsGiveTheSameArrayAndFirstHitAgreesWithEmptiness) {
  const TriangleMesh a = testing::Icosphere(4, 0.1, 12);  // 5120 triangles
  const TriangleMesh b = Moved(testing::Icosphere(4, 0.1, 13), 1, 0.3, 0.2, 0);
  const TriangleMesh far = Moved(a, 1, 5, 0, 0);
  testing::Rng rng(5);
  const RigidMotion m = RandomMotion(rng, 0.1);
  for (const char* bv : {"kdop26", "obb:dito26"}) {
    SCOPED_TRACE(bv);
    const Bvh ta = Tree(a, bv), tb = Tree(b, bv), tf = Tree(far, bv);
    Options one;
    one.threads = 1;
    CollideStats serial_stats;
    const auto serial = Collide(ta, View(a), tb, View(b), &m, one, &serial_stats);
    EXPECT_EQ(serial, internal::ReferenceCollide(RefView(a), RefView(b), &m));
    for (int threads : {0, 2, 8}) {
      Options o;
      o.threads = threads;
      CollideStats stats;
      EXPECT_EQ(Collide(ta, View(a), tb, View(b), &m, o, &stats), serial) << threads;
      // Every node pair is processed once, whichever task takes it.
      EXPECT_EQ(stats.node_tests, serial_stats.node_tests) << threads;
      EXPECT_EQ(stats.leaf_pairs, serial_stats.leaf_pairs) << threads;
      EXPECT_EQ(stats.triangle_tests, serial_stats.triangle_tests) << threads;
      EXPECT_TRUE(CollideAny(ta, View(a), tb, View(b), &m, o));
      EXPECT_FALSE(CollideAny(ta, View(a), tf, View(far), nullptr, o));
      EXPECT_TRUE(Collide(ta, View(a), tf, View(far), nullptr, o).empty());
    }
  }
}

TEST(Collide, SymmetricAndTheSameForTreesBuiltOnEveryTarget) {
  const TriangleMesh a = testing::Icosphere(3, 0.2, 41);
  const TriangleMesh b = Moved(testing::Icosphere(3, 0.2, 42), 1, 0.5, 0.3, 0);
  const auto ab = Pairs(a, "kdop26", b, "obb:dito26", nullptr);
  std::vector<TrianglePair> ba;
  for (const TrianglePair& p : Pairs(b, "obb:dito26", a, "kdop26", nullptr)) ba.push_back({p.b, p.a});
  std::sort(ba.begin(), ba.end());
  EXPECT_EQ(ab, ba);
  EXPECT_FALSE(ab.empty());
  // The trees are the same bits on every target, so the pairs are too.
  for (const std::string& target : {std::string("scalar"), std::string("")}) {
    for (const char* bv : {"kdop26", "obb:dito26", "sphere:epos26"}) {
      BvhOptions o = Opts(bv);
      o.options.target = target;
      const Bvh ta = Bvh::BuildTriangles(View(a), a.faces.data(), a.face_count(), o);
      const Bvh tb = Bvh::BuildTriangles(View(b), b.faces.data(), b.face_count(), o);
      EXPECT_EQ(Collide(ta, View(a), tb, View(b)), ab) << target << " " << bv;
    }
  }
}

TEST(Collide, SelfCollideEqualsTheFilteredReference) {
  // Two overlapping spheres in one mesh: they cut each other.
  TriangleMesh m = testing::Icosphere(3, 0.1, 21);
  const TriangleMesh other = Moved(testing::Icosphere(3, 0.1, 22), 1, 0.6, 0.1, 0);
  const uint32_t offset = uint32_t(m.vertex_count());
  m.xyz.insert(m.xyz.end(), other.xyz.begin(), other.xyz.end());
  for (uint32_t v : other.faces) m.faces.push_back(v + offset);
  std::vector<TrianglePair> expected;
  for (const TrianglePair& p : internal::ReferenceCollide(RefView(m), RefView(m))) {
    if (p.a >= p.b) continue;
    bool shared = false;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) shared = shared || m.faces[3 * p.a + i] == m.faces[3 * p.b + j];
    }
    if (!shared) expected.push_back(p);
  }
  ASSERT_GT(expected.size(), 50u);
  for (const char* bv : kVolumes) {
    SCOPED_TRACE(bv);
    const Bvh t = Tree(m, bv);
    for (int threads : {1, 2}) {
      Options o;
      o.threads = threads;
      EXPECT_EQ(SelfCollide(t, View(m), o), expected);
    }
  }
}

TEST(Collide, SphereAndObbNodesBeyondTheRootBoundAreNeverPruned) {
  // The magnitude bound of sphere and OBB trees is 4 times the root's: it
  // holds every node of these meshes (so it costs no pruning), and a node
  // above it is never pruned against (the slack tau does not cover it).
  const TriangleMesh a = testing::Icosphere(2, 0.3, 3);
  const TriangleMesh far = Moved(testing::Icosphere(2, 0.3, 4), 1.0, 5.0, 0, 0);
  const TriangleMesh& frog = testing::LoadTriangleMesh("frog");
  for (const char* bv : {"sphere:epos26", "sphere:ritter", "obb:dito26", "obb:pca"}) {
    SCOPED_TRACE(bv);
    for (const TriangleMesh* m : {&a, &frog}) {
      const Bvh t = Tree(*m, bv);
      const double bound = internal::MakeTreeFacts(t, "t").magnitude;
      for (const Sphere& s : t.spheres()) EXPECT_LE(internal::VolumeMagnitude(s), bound);
      for (const Obb& o : t.obbs()) EXPECT_LE(internal::VolumeMagnitude(o), bound);
    }
    const Bvh ta = Tree(a, bv), tb = Tree(far, bv);
    const internal::CollideFrame f = internal::MakeCollideFrame(ta, tb, nullptr);
    const internal::Faces faces{&ta.slab_normals(), 0, 0};
    if (std::string(bv).rfind("sphere", 0) == 0) {
      const internal::BallGetter ga{ta.spheres().data(), nullptr, f.fa.magnitude};
      const internal::BallGetter gb{tb.spheres().data(), &f.motion, f.fb.magnitude};
      const internal::BallGetter tight{tb.spheres().data(), &f.motion, 0.0};
      EXPECT_TRUE(internal::Disjoint(f, faces, ga(0), gb(0)));
      EXPECT_FALSE(internal::Disjoint(f, faces, ga(0), tight(0)));
    } else {
      const internal::BoxGetter ga{ta.obbs().data(), nullptr, f.fa.magnitude};
      const internal::BoxGetter gb{tb.obbs().data(), &f.motion, f.fb.magnitude};
      const internal::BoxGetter tight{tb.obbs().data(), &f.motion, 0.0};
      EXPECT_TRUE(internal::Disjoint(f, faces, ga(0), gb(0)));
      EXPECT_FALSE(internal::Disjoint(f, faces, ga(0), tight(0)));
    }
    CollideStats st;
    EXPECT_TRUE(Pairs(a, bv, far, bv, nullptr, 1, &st).empty());
    EXPECT_EQ(st.node_tests, 1u);  // the roots are pruned at once
  }
}

TEST(Collide, ConeIntervalsOfTheSlabPlanAreConeIntervalBitForBit) {
  // The flattened plan (SlabPlan, FillCones) computes the same sums as the
  // per-direction ConeInterval it replaced, so it prunes the same pairs.
  const TriangleMesh a = testing::Icosphere(2, 0.3, 3);
  testing::Rng rng(11);
  const RigidMotion m = RandomMotion(rng, 0.3);
  for (const char* bva : {"kdop14", "kdop26", "kdop98"}) {
    for (const char* bvb : {"aabb", "kdop18", "kdop98"}) {
      SCOPED_TRACE(std::string(bva) + " vs " + bvb);
      const Bvh ta = Tree(a, bva), tb = Tree(a, bvb);
      const internal::CollideFrame f = internal::MakeCollideFrame(ta, tb, &m);
      const internal::SlabPlan& p = f.plan;
      ASSERT_EQ(p.a.size(), ta.slab_count());  // a rotation matches nothing
      ASSERT_EQ(p.b.size(), tb.slab_count());
      for (size_t node = 0; node < tb.nodes().size(); node += 7) {
        internal::IntervalCache c;
        c.l.resize(p.a.size()), c.h.resize(p.a.size());
        const float* lo = tb.slab_lo().data() + node * p.kb;
        const float* hi = tb.slab_hi().data() + node * p.kb;
        internal::FillCones(p.a, lo, hi, p.kb, true, c);
        for (size_t e = 0; e < p.a.size(); ++e) {
          const int j = p.a.dir[e];
          double l, h;
          internal::Faces::ConeInterval(f.a_dir_cone[j], lo, hi, l, h);
          EXPECT_EQ(c.l[e], l + f.a_dir_t[j]);
          EXPECT_EQ(c.h[e], h + f.a_dir_t[j]);
        }
      }
      for (size_t node = 0; node < ta.nodes().size(); node += 7) {
        internal::IntervalCache c;
        c.l.resize(p.b.size()), c.h.resize(p.b.size());
        const float* lo = ta.slab_lo().data() + node * p.ka;
        const float* hi = ta.slab_hi().data() + node * p.ka;
        internal::FillCones(p.b, lo, hi, p.ka, false, c);
        for (size_t e = 0; e < p.b.size(); ++e) {
          double l, h;
          internal::Faces::ConeInterval(f.b_dir_cone[p.b.dir[e]], lo, hi, l, h);
          EXPECT_EQ(c.l[e], l);
          EXPECT_EQ(c.h[e], h);
        }
      }
    }
  }
}

/// The smallest weight sum over every triple of signed normals whose cone
/// holds d (long double Cramer, weights >= -1e-12): the brute-force optimum
/// that Decompose's hull facets must reach.
long double BestConeSum(const Vec3& d, const std::vector<Vec3>& normals) {
  std::vector<std::array<long double, 3>> p;
  for (const Vec3& n : normals) {
    p.push_back({n.x, n.y, n.z});
    p.push_back({-(long double)n.x, -(long double)n.y, -(long double)n.z});
  }
  auto det = [](const std::array<long double, 3>& a, const std::array<long double, 3>& b,
                const std::array<long double, 3>& c) {
    return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
  };
  const std::array<long double, 3> dd = {d.x, d.y, d.z};
  long double best = std::fabs((long double)d.x) + std::fabs((long double)d.y) + std::fabs((long double)d.z);
  for (size_t i = 0; i < p.size(); ++i) {
    for (size_t j = i + 1; j < p.size(); ++j) {
      for (size_t k = j + 1; k < p.size(); ++k) {
        const long double D = det(p[i], p[j], p[k]);
        if (std::fabs(D) < 1e-6L) continue;
        const long double l0 = det(dd, p[j], p[k]) / D, l1 = det(p[i], dd, p[k]) / D, l2 = det(p[i], p[j], dd) / D;
        if (l0 < -1e-12L || l1 < -1e-12L || l2 < -1e-12L) continue;
        best = std::min(best, l0 + l1 + l2);
      }
    }
  }
  return best;
}

/// Whether cone c is conservative for d: weights >= 0 and d within 2^-40
/// (L1) of their combination of the signed normals.
::testing::AssertionResult ConeHolds(const internal::Cone& c, const Vec3& d, const std::vector<Vec3>& n) {
  Vec3 sum(0, 0, 0);
  for (int k = 0; k < 3; ++k) {
    if (!(c.lam[k] >= 0.0)) return ::testing::AssertionFailure() << "weight " << k << " is " << c.lam[k];
    sum = sum + n[c.idx[k]] * (c.neg[k] ? -c.lam[k] : c.lam[k]);
  }
  const Vec3 e = d - sum;
  const double miss = std::fabs(e.x) + std::fabs(e.y) + std::fabs(e.z);
  if (miss > 0x1p-40) return ::testing::AssertionFailure() << "d missed by " << miss;
  return ::testing::AssertionSuccess();
}

TEST(Collide, DecomposeFindsTheSmallestValidCone) {
  // The cone is conservative (d within 2^-40 of its combination, weights >=
  // 0) and its weight sum is the optimum over all triples of signed normals.
  const TriangleMesh a = testing::Icosphere(1, 0.3, 3);
  testing::Rng rng(23);
  for (const char* bv : {"aabb", "kdop14", "kdop18", "kdop26", "kdop98"}) {
    SCOPED_TRACE(bv);
    const Bvh t = Tree(a, bv);
    const std::vector<Vec3>& n = t.slab_normals();
    int axis[3];
    for (int c = 0; c < 3; ++c) {
      Vec3 e(0, 0, 0);
      e[c] = 1;
      axis[c] = int(std::find(n.begin(), n.end(), e) - n.begin());
    }
    std::vector<Vec3> dirs = {{1, 0, 0}, {0, -1, 0}, {1, 1, 0}, {1, -1, 1}, {0.5, 0.5, 1e-17}};
    dirs.insert(dirs.end(), n.begin(), n.end());
    const int random = std::string(bv) == "kdop98" ? 12 : 200;
    for (int r = 0; r < random; ++r) dirs.push_back({rng.Normal(), rng.Normal(), rng.Normal()});
    for (const Vec3& d : dirs) {
      const internal::Cone c = internal::Decompose(d, n, axis);
      ASSERT_TRUE(ConeHolds(c, d, n));
      const long double got = (long double)c.lam[0] + c.lam[1] + c.lam[2];
      EXPECT_LE(got, BestConeSum(d, n) * (1 + 1e-9L) + 1e-15L) << d.x << " " << d.y << " " << d.z;
    }
  }
}

TEST(Collide, DecomposeOfALargeCustomSetIsValid) {
  // Above 64 normals the per-direction search is used (no facet table): its
  // cones must still hold d and never be worse than the axes' octant.
  testing::Rng rng(29);
  std::vector<Vec3> n = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  while (n.size() < 70) {
    const Vec3 v(rng.Normal(), rng.Normal(), rng.Normal());
    n.push_back(v * (1.0 / Length(v)));
  }
  const int axis[3] = {0, 1, 2};
  for (int r = 0; r < 100; ++r) {
    const Vec3 d(rng.Normal(), rng.Normal(), rng.Normal());
    const internal::Cone c = internal::Decompose(d, n, axis);
    ASSERT_TRUE(ConeHolds(c, d, n));
    EXPECT_LE(c.lam[0] + c.lam[1] + c.lam[2], std::fabs(d.x) + std::fabs(d.y) + std::fabs(d.z));
  }
}

TEST(Collide, RejectsBadInput) {
  const TriangleMesh a = testing::Icosphere(1, 0.1, 1);
  const Bvh t = Tree(a, "kdop26");
  const Bvh points = Bvh::BuildPoints(View(a), Opts("aabb"));
  EXPECT_THROW(Collide(points, View(a), t, View(a)), InputError);
  EXPECT_THROW(Collide(t, View(a), points, View(a)), InputError);
  const PointsView fewer = PointsView::Interleaved(a.xyz.data(), a.vertex_count() - 1);
  EXPECT_THROW(Collide(t, fewer, t, View(a)), InputError);
  const double bad[9] = {1, 0, 0, 0, 1, 0, 0, 0, 2}, zero[3] = {0, 0, 0};
  EXPECT_THROW(RigidMotion::FromRt(bad, zero), InputError);
  // Vertices that overflow under the motion.
  TriangleMesh huge = a;
  huge.xyz[0] = 1.7e308;
  const Bvh th = Tree(huge, "aabb");
  const double r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, tt[3] = {1.7e308, 0, 0};
  const RigidMotion m = RigidMotion::FromRt(r, tt);
  EXPECT_THROW(Collide(t, View(a), th, View(huge), &m), InputError);
}

// --- Overlap ---------------------------------------------------------------

/// Whether the closed triangle meets { x : lo_j <= n_j . x <= hi_j }, decided
/// in GMP rationals by clipping the triangle against each half-space
/// (Sutherland-Hodgman: the clip of a convex polygon by a closed half-space
/// is exact, degenerate results included). Independent of the code under test.
bool ClipMeets(const Vec3 tri[3], const std::vector<Vec3>& normals, const std::vector<double>& lo,
               const std::vector<double>& hi) {
  using P = std::array<mpq_class, 3>;
  std::vector<P> poly;
  for (int k = 0; k < 3; ++k) poly.push_back({mpq_class(tri[k].x), mpq_class(tri[k].y), mpq_class(tri[k].z)});
  auto clip = [&](const P& n, const mpq_class& bound) {  // keep n . x <= bound
    std::vector<P> out;
    const size_t m = poly.size();
    for (size_t i = 0; i < m; ++i) {
      const P& a = poly[i];
      const P& b = poly[(i + 1) % m];
      const mpq_class da = n[0] * a[0] + n[1] * a[1] + n[2] * a[2] - bound;
      const mpq_class db = n[0] * b[0] + n[1] * b[1] + n[2] * b[2] - bound;
      if (da <= 0) out.push_back(a);
      if ((da < 0 && db > 0) || (da > 0 && db < 0)) {
        const mpq_class s = da / (da - db);
        out.push_back({a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2])});
      }
    }
    poly = out;
  };
  for (size_t j = 0; j < normals.size() && !poly.empty(); ++j) {
    const P n{mpq_class(normals[j].x), mpq_class(normals[j].y), mpq_class(normals[j].z)};
    clip(n, mpq_class(hi[j]));
    if (poly.empty()) break;
    clip({-n[0], -n[1], -n[2]}, -mpq_class(lo[j]));
  }
  return !poly.empty();
}

std::vector<Vec3> Corners(const TriangleMesh& m, size_t t) {
  std::vector<Vec3> c;
  for (int k = 0; k < 3; ++k) {
    const uint32_t v = m.faces[3 * t + k];
    c.emplace_back(m.xyz[3 * v], m.xyz[3 * v + 1], m.xyz[3 * v + 2]);
  }
  return c;
}

/// Triangles the slab set surely holds (shrunk by eps) and may hold (grown by eps).
void Bracket(const TriangleMesh& m, const std::vector<Vec3>& n, std::vector<double> lo, std::vector<double> hi,
             double eps, std::vector<uint32_t>& must, std::vector<uint32_t>& may) {
  std::vector<double> slo = lo, shi = hi;
  for (size_t j = 0; j < n.size(); ++j) slo[j] += eps, shi[j] -= eps, lo[j] -= eps, hi[j] += eps;
  for (size_t t = 0; t < m.face_count(); ++t) {
    const std::vector<Vec3> c = Corners(m, t);
    if (ClipMeets(c.data(), n, slo, shi)) must.push_back(uint32_t(t));
    if (ClipMeets(c.data(), n, lo, hi)) may.push_back(uint32_t(t));
  }
}

::testing::AssertionResult Between(const std::vector<uint32_t>& must, const std::vector<uint32_t>& got,
                                   const std::vector<uint32_t>& may) {
  if (!std::includes(got.begin(), got.end(), must.begin(), must.end()))
    return ::testing::AssertionFailure() << "a triangle that meets the volume is missing";
  if (!std::includes(may.begin(), may.end(), got.begin(), got.end()))
    return ::testing::AssertionFailure() << "a triangle far from the volume is reported";
  return ::testing::AssertionSuccess();
}

struct OverlapCase {
  Aabb box;
  std::vector<uint32_t> box_exact;
  Kdop kdop;
  std::vector<uint32_t> kdop_must, kdop_box;
  Obb obb;
  std::vector<uint32_t> obb_must, obb_may;
  Sphere sphere;
  std::vector<uint32_t> sphere_must, sphere_may;
};

TEST(Overlap, BoxesAreExactAndOtherVolumesBracketed) {
  const TriangleMesh m = testing::Icosphere(3, 0.2, 31);
  testing::Rng rng(17);
  const std::vector<Vec3> axes = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  // The queries and their answers by the independent checks, once.
  std::vector<OverlapCase> cases(5);
  for (OverlapCase& q : cases) {
    const Vec3 c(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    const double r = rng.Uniform(0.05, 0.6);
    q.box.lo = c - Vec3(r, 0.5 * r, 0.8 * r), q.box.hi = c + Vec3(0.7 * r, r, 0.3 * r);
    std::vector<uint32_t> unused;
    Bracket(m, axes, {q.box.lo.x, q.box.lo.y, q.box.lo.z}, {q.box.hi.x, q.box.hi.y, q.box.hi.z}, 0.0, q.box_exact,
            unused);
    std::vector<double> pts;  // a few mesh vertices: their 26-DOP and OBB meet the mesh
    for (int k = 0; k < 5; ++k) {
      const size_t v = rng.Below(m.vertex_count());
      pts.insert(pts.end(), {m.xyz[3 * v], m.xyz[3 * v + 1], m.xyz[3 * v + 2]});
    }
    q.kdop = ComputeKdop(PointsView::Interleaved(pts.data(), 5), NormalSet::Fixed(26));
    // The k-DOP test is conservative, not tight (docs/collide.md): every
    // triangle that meets the k-DOP, and none outside its box.
    Bracket(m, q.kdop.normals, q.kdop.lo, q.kdop.hi, 1e-9, q.kdop_must, unused);
    unused.clear();
    Bracket(m, axes, {q.kdop.lo[0], q.kdop.lo[1], q.kdop.lo[2]}, {q.kdop.hi[0], q.kdop.hi[1], q.kdop.hi[2]}, 1e-9,
            unused, q.kdop_box);
    q.obb = ComputeObb(PointsView::Interleaved(pts.data(), 5));  // its slab form
    Bracket(m, {q.obb.axes[0], q.obb.axes[1], q.obb.axes[2]}, {q.obb.lo[0], q.obb.lo[1], q.obb.lo[2]},
            {q.obb.hi[0], q.obb.hi[1], q.obb.hi[2]}, 1e-9, q.obb_must, q.obb_may);
    // Sphere: the distance to each triangle sampled on a grid is an upper
    // bound, exceeding the true one by at most the spacing.
    q.sphere.center = c, q.sphere.radius = r;
    for (size_t f = 0; f < m.face_count(); ++f) {
      const std::vector<Vec3> cs = Corners(m, f);
      double sampled = 1e300, edge = 0;
      for (int i = 0; i <= 40; ++i) {
        for (int j = 0; i + j <= 40; ++j) {
          const Vec3 p = cs[0] * ((40.0 - i - j) / 40) + cs[1] * (i / 40.0) + cs[2] * (j / 40.0);
          sampled = std::min(sampled, Length(p - c));
        }
      }
      for (int k = 0; k < 3; ++k) edge = std::max(edge, Length(cs[k] - cs[(k + 1) % 3]));
      if (sampled < r) q.sphere_must.push_back(uint32_t(f));
      if (sampled <= r + edge / 40 + 1e-9) q.sphere_may.push_back(uint32_t(f));
    }
    EXPECT_FALSE(q.kdop_must.empty());
    EXPECT_FALSE(q.obb_must.empty());
  }
  size_t top = 0;  // the highest vertex: a box touching it from above
  for (size_t v = 0; v < m.vertex_count(); ++v) top = m.xyz[3 * v + 2] > m.xyz[3 * top + 2] ? v : top;
  Aabb touch;
  touch.lo = Vec3(-5, -5, m.xyz[3 * top + 2]), touch.hi = Vec3(5, 5, 9);
  for (const char* bv : kVolumes) {
    SCOPED_TRACE(bv);
    const Bvh t = Tree(m, bv);
    for (const OverlapCase& q : cases) {
      EXPECT_EQ(Overlap(t, View(m), q.box), q.box_exact);
      EXPECT_TRUE(Between(q.kdop_must, Overlap(t, View(m), q.kdop), q.kdop_box));
      EXPECT_TRUE(Between(q.obb_must, Overlap(t, View(m), q.obb), q.obb_may));
      EXPECT_TRUE(Between(q.sphere_must, Overlap(t, View(m), q.sphere), q.sphere_may));
    }
    // Touching counts: exactly the triangles around the top vertex.
    const std::vector<uint32_t> got = Overlap(t, View(m), touch);
    EXPECT_FALSE(got.empty());
    for (uint32_t f : got) {
      EXPECT_TRUE(m.faces[3 * f] == top || m.faces[3 * f + 1] == top || m.faces[3 * f + 2] == top) << f;
    }
  }
  const Bvh t = Tree(m, "aabb");
  EXPECT_THROW(Overlap(t, View(m), Aabb{}), InputError);
  EXPECT_THROW(Overlap(t, View(m), Sphere{}), InputError);
}

}  // namespace
}  // namespace bvkit
