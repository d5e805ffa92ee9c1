cmake_minimum_required(VERSION 3.25)
project(bvkit VERSION 0.1.0 LANGUAGES CXX)

# bvkit: bounding volumes of 3D point sets (see README.md).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(BVKIT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BVKIT_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(BVKIT_BUILD_PYTHON "Build the nanobind extension (scikit-build-core sets this)" OFF)
include(cmake/Sanitizers.cmake)  # BVKIT_SANITIZE, BVKIT_BUILD_FUZZ

# Highway and oneTBB from the system (Debian: libhwy-dev, libtbb-dev), or any
# prefix on CMAKE_PREFIX_PATH. A Python build without a system oneTBB falls
# back to PyPI's tbb-devel in the building environment (pip install tbb-devel,
# then pip install --no-build-isolation; README.md): the extension then loads
# that environment's libtbb through an RPATH (BVKIT_TBB_RPATH).
find_package(hwy REQUIRED)
find_package(TBB QUIET)
if(NOT TBB_FOUND AND BVKIT_BUILD_PYTHON AND Python_EXECUTABLE)
  execute_process(COMMAND "${Python_EXECUTABLE}" -c "import sys; print(sys.prefix)"
    OUTPUT_VARIABLE bvkit_python_prefix OUTPUT_STRIP_TRAILING_WHITESPACE)
  find_package(TBB CONFIG HINTS "${bvkit_python_prefix}")
  if(TBB_FOUND)
    message(STATUS "oneTBB from the Python environment (tbb-devel): ${TBB_DIR}")
    set(BVKIT_TBB_RPATH "${bvkit_python_prefix}/lib")
  endif()
endif()
if(NOT TBB_FOUND)
  message(FATAL_ERROR "oneTBB not found: install libtbb-dev (Debian/Ubuntu), tbb-devel (Fedora), "
    "or for the Python build `pip install tbb-devel` and build with --no-build-isolation")
endif()

# Bit-identical results across targets need the same float operations
# everywhere: no contraction of a*b+c into FMA behind our back. And no SLP
# auto-vectorisation of scalar code: GCC 12's SLP pass drops the rounding of
# (double)(float)x round trips (seen in the SIMD filter's center, caught by
# tests/cpp/targets_test.cc); the kernels are explicit Highway code anyway.
set(BVKIT_FP_FLAGS -ffp-contract=off -fno-fast-math -fno-tree-slp-vectorize)

# One target per layer of src/ (scripts/include_graph.py has the rules; the
# bvkit_layers step below fails the build on a wrong-way include). Only the
# kernels compile against Highway; bvkit links its library for their symbols.
# Object libraries, so that libbvkit.a is still one archive to install.
add_library(bvkit_base OBJECT src/base/min_sphere_solver.cc)
add_library(bvkit_parallel OBJECT src/parallel/chunks.cc)
target_link_libraries(bvkit_parallel PRIVATE TBB::tbb)

# The scalar references are the paper's "Seq": never auto-vectorised.
add_library(bvkit_reference OBJECT
  src/reference/aabb_reference.cc
  src/reference/kdop_reference.cc
  src/reference/ritter_reference.cc
  src/reference/epos_reference.cc
  src/reference/min_sphere_reference.cc)
target_compile_options(bvkit_reference PRIVATE -fno-tree-vectorize)

add_library(bvkit_kernels OBJECT
  src/kernels/kdop_kernels.cc
  src/kernels/aabb_kernels.cc
  src/kernels/target_list.cc
  src/kernels/kdop_kernels_f32.cc
  src/kernels/kdop_kernels_f64.cc
  src/kernels/sphere_kernels.cc
  src/kernels/obb_kernels.cc
  src/kernels/batch_kernels.cc
  src/kernels/finish_kernels.cc)
target_link_libraries(bvkit_kernels PRIVATE hwy::hwy TBB::tbb)

add_library(bvkit
  src/core/normal_set.cc
  src/core/kdop_finish.cc
  src/core/kdop.cc
  src/core/sphere.cc
  src/core/validate.cc
  src/core/compute.cc
  src/core/targets.cc
  src/core/target_select.cc
  src/core/polytope.cc
  src/core/exact_sphere.cc
  src/core/engine.cc
  src/core/batch.cc
  src/core/obb.cc
  src/core/obb_pass.cc
  src/core/obb_dito.cc
  src/core/obb_pca.cc
  src/core/obb_finish.cc
  src/core/obb_minimal.cc
  src/core/convex_hull.cc
  src/core/passes.cc
  src/core/partial_bytes.cc
  src/core/partial_kdop.cc
  src/core/partial_sphere.cc
  src/collide/predicates.cc
  src/collide/fixed_point_sum.cc
  src/collide/tri_tri.cc
  src/collide/rigid_motion.cc
  src/collide/reference_collide.cc
  src/collide/collide_frame.cc
  src/collide/collide.cc
  src/collide/overlap.cc
  src/bvh/bvh.cc
  src/bvh/bvh_topology.cc
  src/bvh/bvh_median.cc
  src/bvh/bvh_sah.cc
  src/bvh/bvh_slabs.cc
  src/bvh/bvh_fitted.cc
  src/bvh/bvh_obb_fit.cc
  src/bvh/bvh_bytes.cc
  $<TARGET_OBJECTS:bvkit_base>
  $<TARGET_OBJECTS:bvkit_parallel>
  $<TARGET_OBJECTS:bvkit_reference>
  $<TARGET_OBJECTS:bvkit_kernels>)
add_library(bvkit::bvkit ALIAS bvkit)
foreach(layer bvkit_base bvkit_parallel bvkit_reference bvkit_kernels bvkit)
  target_compile_options(${layer} PRIVATE ${BVKIT_FP_FLAGS})
  target_include_directories(${layer} PRIVATE include src)
  target_compile_features(${layer} PRIVATE cxx_std_17)
endforeach()
# One kernel source for every width: SSE4, AVX2, AVX-512 on x86, NEON on Arm.
# (SSSE3 adds nothing over SSE4 here; SVE/RVV need sizeless-type care not yet taken.)
# The kernels keep one accumulator vector per slab (26 for a 26-DOP) in small
# arrays; GCC only keeps such arrays in registers (SRA) below a size limit.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(src/kernels/kdop_kernels_f32.cc src/kernels/kdop_kernels_f64.cc
    src/kernels/aabb_kernels.cc src/kernels/sphere_kernels.cc src/kernels/batch_kernels.cc src/kernels/obb_kernels.cc
    src/kernels/finish_kernels.cc
    PROPERTIES COMPILE_OPTIONS "--param=sra-max-scalarization-size-Ospeed=16384")
endif()
# On x86 the kernels' baseline is x86-64-v2 (SSE4.2; the level RHEL 9 and
# other distributions already require): SSE4 becomes Highway's static target, so these files no longer also
# compile Highway's emulated EMU128 target, which none of them calls (the
# "scalar" target runs the scalar reference) and which took a third of their
# compile time in each of the builds CI makes (measured: batch_kernels.cc 38 of
# 120 s). obb_kernels.cc keeps EMU128: it is the OBB passes' scalar target.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_property(SOURCE src/kernels/kdop_kernels_f32.cc src/kernels/kdop_kernels_f64.cc
    src/kernels/aabb_kernels.cc src/kernels/sphere_kernels.cc src/kernels/batch_kernels.cc
    src/kernels/finish_kernels.cc src/kernels/target_list.cc
    APPEND PROPERTY COMPILE_OPTIONS -msse4.2 -mpclmul -maes)
endif()
target_compile_definitions(bvkit_kernels PRIVATE
  "HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_SVE|HWY_SVE2|HWY_SVE_256|HWY_SVE2_128|HWY_RVV${BVKIT_SANITIZER_DISABLED_TARGETS})")
target_include_directories(bvkit
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE src)
target_link_libraries(bvkit PRIVATE $<LINK_ONLY:hwy::hwy> TBB::tbb)
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  file(GLOB_RECURSE bvkit_layer_files CONFIGURE_DEPENDS src/*.h src/*.cc include/bvkit/*.h)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/bvkit_layers.stamp
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/include_graph.py --check
    COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/bvkit_layers.stamp
    DEPENDS ${bvkit_layer_files} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/include_graph.py
    COMMENT "Checking that src/ includes point one way (scripts/include_graph.py)")
  add_custom_target(bvkit_layers DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/bvkit_layers.stamp)
  add_dependencies(bvkit bvkit_layers)
endif()
target_compile_features(bvkit PUBLIC cxx_std_17)
set_target_properties(bvkit PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

# Installable package: find_package(bvkit CONFIG) gives bvkit::bvkit.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS bvkit EXPORT bvkitTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/bvkit DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT bvkitTargets NAMESPACE bvkit:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bvkit)
configure_package_config_file(cmake/bvkitConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/bvkitConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bvkit)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/bvkitConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/bvkitConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/bvkitConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bvkit)

# The PLY reader of the tests and the benchmarks (not part of the library).
if(BVKIT_BUILD_TESTS OR BVKIT_BUILD_BENCH)
  add_library(bvkit_ply STATIC tests/cpp/ply/ply_reader.cc)
  target_include_directories(bvkit_ply PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tests/cpp)
  target_compile_features(bvkit_ply PUBLIC cxx_std_17)
endif()
if(BVKIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()
if(BVKIT_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(BVKIT_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
if(BVKIT_BUILD_PYTHON)
  add_subdirectory(python)
endif()
