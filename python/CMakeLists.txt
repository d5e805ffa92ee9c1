# The nanobind extension bvkit._core (added by the top level when
# BVKIT_BUILD_PYTHON is ON; scikit-build-core sets that, see pyproject.toml).
# It links the static bvkit library (position-independent) and exposes thin,
# zero-copy wrappers; the public Python API lives in python/bvkit/.

# SKBUILD_SABI_COMPONENT is Development.SABIModule when scikit-build-core builds
# the stable-ABI wheel (pyproject.toml: wheel.py-api, Python >= 3.12); nanobind
# then compiles against the limited API and names the file _core.abi3.so.
# NumPy: its C API makes the small result arrays (bindings/points.cc).
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module ${SKBUILD_SABI_COMPONENT} NumPy)

# nanobind ships its CMake package inside the Python package.
execute_process(
  COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
  OUTPUT_STRIP_TRAILING_WHITESPACE
  OUTPUT_VARIABLE nanobind_ROOT
  RESULT_VARIABLE bvkit_nanobind_result)
if(NOT bvkit_nanobind_result EQUAL 0)
  message(FATAL_ERROR "nanobind not found for ${Python_EXECUTABLE}: pip install nanobind")
endif()
find_package(nanobind CONFIG REQUIRED)

# STABLE_ABI: one wheel for CPython 3.12 and later (ignored below 3.12).
nanobind_add_module(_core STABLE_ABI NB_STATIC
  bindings/module.cc
  bindings/points.cc
  bindings/aabb.cc
  bindings/kdop.cc
  bindings/sphere.cc
  bindings/targets.cc
  bindings/batch.cc
  bindings/obb.cc
  bindings/partials.cc
  bindings/timing.cc
  bindings/bvh.cc
  bindings/collide.cc)
# src/ for timing.cc, which times the scalar reference functions directly ("seq").
target_include_directories(_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bindings ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(_core PRIVATE bvkit Python::NumPy)
target_compile_definitions(_core PRIVATE BVKIT_PYTHON_VERSION="${PROJECT_VERSION}")
if(BVKIT_TBB_RPATH)  # oneTBB from tbb-devel (top-level CMakeLists.txt): its libtbb at run time
  set_target_properties(_core PROPERTIES INSTALL_RPATH "${BVKIT_TBB_RPATH}")
endif()

# Only this component goes into the wheel (pyproject.toml: install.components), not the
# C++ library, headers and CMake package that the top level installs.
install(TARGETS _core LIBRARY DESTINATION bvkit COMPONENT python)
