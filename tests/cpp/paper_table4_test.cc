// The paper's Table 4 (sphere radii) on horse.ply, the one shared mesh that is
// the paper's own (PROVENANCE.md); a table for all seven meshes is printed.
//
// The paper scaled each mesh so that its AABB's longest side is 1
// (docs/measured-facts.md: that reproduces the horse's radii). Here:
// p' = (p - lo) / max extent, in double, from the stored vertices, passed as
// float64 so that the scaling adds no float rounding.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bvkit/compute.h"
#include "testing/meshes.h"

namespace bvkit {
namespace {

constexpr SphereMethod kColumns[] = {SphereMethod::kExact,  SphereMethod::kEpos6,  SphereMethod::kEpos14,
                                     SphereMethod::kEpos26, SphereMethod::kEpos98, SphereMethod::kRitter};

/// The paper's Table 4, Seq columns: optimal, EPOS-6, EPOS-14, EPOS-26, Ritter.
struct PaperRow {
  double exact, epos6, epos14, epos26, ritter;
};
const std::map<std::string, PaperRow>& PaperTable4() {
  static const std::map<std::string, PaperRow> rows = {
      {"frog", {0.59903, 0.61349, 0.60019, 0.59903, 0.65965}},
      {"chair", {0.63776, 0.69474, 0.64359, 0.63792, 0.73014}},
      {"tiger", {0.51397, 0.52531, 0.51507, 0.51507, 0.53835}},
      {"bunny", {0.64321, 0.65017, 0.64423, 0.64415, 0.67694}},
      {"horse", {0.62897, 0.63023, 0.62899, 0.62897, 0.63476}},
      {"golfball", {0.50110, 0.50155, 0.50145, 0.50114, 0.51531}},
      {"hand", {0.52948, 0.52949, 0.52949, 0.52949, 0.52949}},
  };
  return rows;
}

/// The mesh scaled so that its AABB's longest side is 1, with its min corner at 0.
std::vector<double> PaperScaled(const testing::Mesh& mesh) {
  double lo[3], hi[3];
  for (int c = 0; c < 3; ++c) lo[c] = hi[c] = mesh.xyz64[c];
  for (size_t i = 0; i < mesh.xyz64.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], mesh.xyz64[i]);
    hi[i % 3] = std::max(hi[i % 3], mesh.xyz64[i]);
  }
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  std::vector<double> out(mesh.xyz64.size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = (mesh.xyz64[i] - lo[i % 3]) / extent;
  return out;
}

std::map<SphereMethod, double> Radii(const std::vector<double>& xyz) {
  std::map<SphereMethod, double> r;
  const PointsView view = PointsView::Interleaved(xyz.data(), xyz.size() / 3);
  for (SphereMethod m : kColumns) r[m] = ComputeSphere(view, m).radius;
  return r;
}

std::string Round5(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.5f", v);
  return buf;
}

TEST(PaperTable4, Horse) {
  BVKIT_SKIP_OR_FAIL_IF_NO_MESHES();
  const testing::Mesh& horse = testing::LoadMesh("horse");
  ASSERT_EQ(horse.size(), 48485u) << "the paper's horse has 48485 vertices";
  std::map<SphereMethod, double> r = Radii(PaperScaled(horse));
  const PaperRow& paper = PaperTable4().at("horse");
  std::printf("horse, scaled to a unit longest AABB side:\n");
  std::printf("  %-8s %-10s %-8s\n", "method", "bvkit", "paper");
  std::printf("  %-8s %.8f %.5f\n", "exact", r[SphereMethod::kExact], paper.exact);
  std::printf("  %-8s %.8f %.5f\n", "epos6", r[SphereMethod::kEpos6], paper.epos6);
  std::printf("  %-8s %.8f %.5f\n", "epos14", r[SphereMethod::kEpos14], paper.epos14);
  std::printf("  %-8s %.8f %.5f\n", "epos26", r[SphereMethod::kEpos26], paper.epos26);
  std::printf("  %-8s %.8f %s\n", "epos98", r[SphereMethod::kEpos98], "-");
  std::printf("  %-8s %.8f %.5f\n", "ritter", r[SphereMethod::kRitter], paper.ritter);
  // The exact sphere and Ritter (Graphics Gems) are deterministic algorithms:
  // they must reproduce the paper's digits.
  EXPECT_EQ(Round5(r[SphereMethod::kExact]), "0.62897");
  EXPECT_EQ(Round5(r[SphereMethod::kRitter]), "0.63476");
  // EPOS picks among tied extremal points, so the paper's own Seq and SSE
  // columns differ for some meshes: only closeness is asked of it.
  EXPECT_NEAR(r[SphereMethod::kEpos6], paper.epos6, 2e-4);
  EXPECT_NEAR(r[SphereMethod::kEpos14], paper.epos14, 2e-4);
  EXPECT_NEAR(r[SphereMethod::kEpos26], paper.epos26, 2e-4);
  EXPECT_NEAR(r[SphereMethod::kEpos26], r[SphereMethod::kExact], 1e-5);
  for (SphereMethod m : kColumns) EXPECT_GE(r[m], r[SphereMethod::kExact]) << SphereMethodName(m);
}

// Informational: the same table for every mesh, bvkit's row above the paper's.
// Six of the seven meshes are substitutes (PROVENANCE.md), so their rows are
// not expected to match; the test only asserts the ordering every method owes
// the exact radius.
TEST(PaperTable4, AllMeshesTable) {
  BVKIT_SKIP_OR_FAIL_IF_NO_MESHES();
  std::printf("%-9s %7s %-6s %8s %8s %8s %8s %8s %8s\n", "mesh", "n", "source", "exact", "epos6", "epos14", "epos26",
              "epos98", "ritter");
  for (const std::string& name : testing::MeshNames()) {
    const testing::Mesh& mesh = testing::LoadMesh(name);
    std::map<SphereMethod, double> r = Radii(PaperScaled(mesh));
    std::printf("%-9s %7zu %-6s", name.c_str(), mesh.size(), "bvkit");
    for (SphereMethod m : kColumns) std::printf(" %.5f", r[m]);
    const PaperRow& p = PaperTable4().at(name);
    std::printf("\n%-9s %7s %-6s %.5f %.5f %.5f %.5f %8s %.5f%s\n", "", "", "paper", p.exact, p.epos6, p.epos14,
                p.epos26, "-", p.ritter, name == "horse" ? "" : "  (substitute mesh)");
    for (SphereMethod m : kColumns) { EXPECT_GE(r[m], r[SphereMethod::kExact]) << name << " " << SphereMethodName(m); }
  }
  std::fflush(stdout);
}

}  // namespace
}  // namespace bvkit
