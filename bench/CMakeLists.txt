# bvkit_bench: Google Benchmark programs for the kernels (see docs/performance.md;
# scripts/perf_table.py runs them and writes that file).
#
# Names are  <algorithm>/<target>/<data>/<layout>, e.g. kdop26/avx512/gauss_1000000/xyz32,
# so that --benchmark_filter can select by any of the four.

add_executable(bvkit_bench
  bvkit_bench.cc
  stream_kernels.cc
  best_compiler_loops.cc)
# bvkit_bench.cc calls the scalar reference (the paper's "Seq") directly, from src/.
# (and the repository root, for Highway's HWY_TARGET_INCLUDE "bench/stream_kernels.cc")
target_include_directories(bvkit_bench PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
target_link_libraries(bvkit_bench PRIVATE bvkit::bvkit bvkit_ply benchmark::benchmark hwy::hwy)

# The streaming-read floor: Highway, one implementation per target, chosen at
# run time; the same targets bvkit compiles.
set_source_files_properties(stream_kernels.cc PROPERTIES COMPILE_DEFINITIONS
  "HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_SVE|HWY_SVE2|HWY_SVE_256|HWY_SVE2_128|HWY_RVV)")

# "The best a compiler makes from plain code": the plain scalar AABB and 26-DOP
# loops with everything a user could switch on. GCC 12 vectorises float
# min/max reductions only with -ffast-math.
set_source_files_properties(best_compiler_loops.cc PROPERTIES COMPILE_OPTIONS
  "-O3;-march=native;-ffast-math;-mprefer-vector-width=512")

# What the containment guarantee costs (docs/guarantees.md); needs the test
# utilities (mesh reader), so only with BVKIT_BUILD_TESTS.
if(TARGET bvkit_testing)
  add_executable(guarantee_cost guarantee_cost.cc)
  target_include_directories(guarantee_cost PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(guarantee_cost PRIVATE bvkit::bvkit bvkit_testing)
endif()

# DiTO-26 against the 26-DOP, interleaved (docs/obb.md, "Speed"); needs the mesh reader.
if(TARGET bvkit_testing)
  add_executable(obb_speed obb_speed.cc)
  target_link_libraries(obb_speed PRIVATE bvkit::bvkit bvkit_testing)
endif()

# A lower bound on a pose-covariant DiTO's time (docs/obb.md, "Pose"); internal headers from src/.
if(TARGET bvkit_testing)
  add_executable(obb_pose_cost obb_pose_cost.cc)
  target_include_directories(obb_pose_cost PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(obb_pose_cost PRIVATE bvkit::bvkit bvkit_testing)
endif()

# 1 vs 2 vs automatic threads, interleaved pair by pair (docs/parallel.md); needs the mesh reader.
if(TARGET bvkit_testing)
  add_executable(thread_ratios thread_ratios.cc)
  target_link_libraries(thread_ratios PRIVATE bvkit::bvkit bvkit_testing)
endif()

# Threaded calls with oneTBB's worker asleep against back to back (docs/parallel.md);
# the gaussian sets of the test utilities.
if(TARGET bvkit_testing)
  add_executable(thread_wakeup thread_wakeup.cc)
  target_link_libraries(thread_wakeup PRIVATE bvkit::bvkit bvkit_testing)
endif()

# ns per exact triangle-triangle test (docs/collide.md); internal headers from src/.
add_executable(tri_tri_bench tri_tri_bench.cc)
target_include_directories(tri_tri_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tri_tri_bench PRIVATE bvkit::bvkit benchmark::benchmark)

# BVH build and refit times for every volume type (docs/bvh.md); needs the mesh reader.
if(TARGET bvkit_testing)
  add_executable(bvh_build bvh_build.cc)
  target_link_libraries(bvh_build PRIVATE bvkit::bvkit bvkit_testing)
endif()

# Mesh-mesh collision per volume type, identity vs rotation (docs/collide.md); needs the mesh reader.
if(TARGET bvkit_testing)
  add_executable(collide_bench collide_bench.cc)
  target_link_libraries(collide_bench PRIVATE bvkit::bvkit bvkit_testing)
endif()

# bvkit's minimal box against CGAL's oriented_bounding_box (docs/obb.md); only
# where CGAL (header-only) and Eigen are found: `make peers` installs them
# (Debian libcgal-dev, libeigen3-dev). bvkit itself never links CGAL.
if(TARGET bvkit_testing)
  set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
  find_package(CGAL QUIET)
  find_package(Eigen3 3.1 QUIET NO_MODULE)
  if(CGAL_FOUND AND TARGET Eigen3::Eigen)
    add_executable(obb_cgal obb_cgal.cc)
    target_compile_definitions(obb_cgal PRIVATE CGAL_EIGEN3_ENABLED)
    target_link_libraries(obb_cgal PRIVATE bvkit::bvkit bvkit_testing CGAL::CGAL Eigen3::Eigen)
  else()
    message(STATUS "obb_cgal not built: CGAL or Eigen not found (make peers)")
  endif()
endif()

# bvkit's BVH build beside C++ peers (docs/bvh.md), one binary per peer found:
# Embree 3 and FCL from the system (make bvh-peers installs libembree-dev and
# libfcl-dev), Coal from its PyPI wheel's prefix (cmeel.prefix in the venv, or
# BVKIT_COAL_PREFIX). Benchmark-only: nothing else links them; absent, they are
# skipped with a message.
option(BVKIT_BENCH_PEERS "Build the BVH peer benchmarks for the peers that are installed" ON)
if(TARGET bvkit_testing AND BVKIT_BENCH_PEERS)
  find_package(embree 3 QUIET)
  if(embree_FOUND)
    add_executable(bvh_peers_embree bvh_peer_builds.cc)
    target_compile_definitions(bvh_peers_embree PRIVATE BVKIT_PEER_EMBREE)
    target_link_libraries(bvh_peers_embree PRIVATE bvkit::bvkit bvkit_testing embree)
  else()
    message(STATUS "bvh_peers_embree skipped: Embree 3 not found (make bvh-peers)")
  endif()
  find_package(fcl QUIET)
  if(fcl_FOUND)
    add_executable(bvh_peers_fcl bvh_peer_builds.cc)
    target_compile_definitions(bvh_peers_fcl PRIVATE BVKIT_PEER_FCL)
    target_link_libraries(bvh_peers_fcl PRIVATE bvkit::bvkit bvkit_testing fcl)
  else()
    message(STATUS "bvh_peers_fcl skipped: FCL not found (make bvh-peers)")
  endif()
  file(GLOB _bvkit_coal_prefixes "${PROJECT_SOURCE_DIR}/.venv/lib/python3*/site-packages/cmeel.prefix")
  set(BVKIT_COAL_PREFIX "${_bvkit_coal_prefixes}" CACHE PATH "Coal's install prefix (its PyPI wheel's cmeel.prefix)")
  find_library(BVKIT_COAL_LIBRARY coal PATHS "${BVKIT_COAL_PREFIX}/lib" NO_DEFAULT_PATH)
  find_path(BVKIT_EIGEN_INCLUDE Eigen/Core PATH_SUFFIXES eigen3)
  if(BVKIT_COAL_LIBRARY AND EXISTS "${BVKIT_COAL_PREFIX}/include/coal/BVH/BVH_model.h" AND BVKIT_EIGEN_INCLUDE)
    add_executable(bvh_peers_coal bvh_peer_builds.cc)
    target_compile_definitions(bvh_peers_coal PRIVATE BVKIT_PEER_COAL)
    target_include_directories(bvh_peers_coal SYSTEM PRIVATE "${BVKIT_COAL_PREFIX}/include" "${BVKIT_EIGEN_INCLUDE}")
    target_link_libraries(bvh_peers_coal PRIVATE bvkit::bvkit bvkit_testing "${BVKIT_COAL_LIBRARY}")
    set_target_properties(bvh_peers_coal PROPERTIES BUILD_RPATH "${BVKIT_COAL_PREFIX}/lib")
  else()
    message(STATUS "bvh_peers_coal skipped: Coal not found (make bvh-peers; or -DBVKIT_COAL_PREFIX=)")
  endif()
endif()
