# Sanitizer and fuzzing builds (the Makefile's test-asan and test-tsan configure
# build/asan and build/tsan with GCC and BVKIT_SANITIZE; test-fuzz builds only
# the fuzz target, see tests/fuzz/README.md; BVKIT_BUILD_FUZZ is the fully
# instrumented clang alternative, slow to compile).
#
#   BVKIT_SANITIZE="address,undefined"  ASan + UBSan on everything compiled here
#   BVKIT_SANITIZE="thread"             TSan (oneTBB itself stays uninstrumented:
#                                       tests/sanitizers/tsan.supp says why)
#   BVKIT_BUILD_FUZZ=ON                 also coverage instrumentation for libFuzzer
#                                       and the tests/fuzz target
# Included before any target so that add_compile_options reaches all of them.
set(BVKIT_SANITIZE "" CACHE STRING "Sanitizers to build with (-fsanitize=...), empty for none")
option(BVKIT_BUILD_FUZZ "Build the libFuzzer target (clang only)" OFF)

if(BVKIT_SANITIZE)
  # Stop at the first report (a finding must fail the test, not scroll by);
  # frame pointers for readable stacks.
  add_compile_options(-fsanitize=${BVKIT_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${BVKIT_SANITIZE})
endif()
if(BVKIT_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "BVKIT_BUILD_FUZZ needs clang (CXX=clang++): libFuzzer ships with it")
  endif()
  # Edge coverage and comparison tracing in the library too, not only in the
  # fuzz target, so that libFuzzer steers into the kernels' branches.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(BVKIT_SANITIZE)
  # Debug info makes GCC's variable tracking explode on the instrumented Highway
  # kernels (every SIMD target inlined into huge functions): with -g, ASan's
  # build of kdop_kernels_f32.cc ran past 8 minutes; with -g0 it takes 2.4
  # (measured). Reports from these files still name the function, not the line.
  set_property(SOURCE src/kernels/kdop_kernels_f32.cc src/kernels/kdop_kernels_f64.cc
    src/kernels/aabb_kernels.cc src/kernels/sphere_kernels.cc src/kernels/batch_kernels.cc
    src/kernels/obb_kernels.cc src/kernels/finish_kernels.cc
    APPEND_STRING PROPERTY COMPILE_FLAGS " -g0")
endif()

if(BVKIT_SANITIZE)
  # Instrumented builds of the Highway kernels cost minutes per file and
  # target, and `make test` builds two of them within the CI budget: both
  # build sse4 only, the kernels' static target on x86 (CMakeLists.txt), so
  # the one that costs no extra compile; every test then runs its kernels.
  # Until stop 12, ASan also kept avx512 (16 lanes, the widest tails), but
  # its build had grown to 9 of CI's 20 minutes (batch_kernels.cc alone
  # 209 s, measured in a clean clone). The vector loops load only whole
  # vectors and every tail goes through the same lane-generic padding code,
  # which ASan checks at 4 lanes; the plain build and its tests keep every
  # target, bit for bit against the reference. TSan checks the threading
  # around the kernels, which is the same for every target.
  set(BVKIT_SANITIZER_DISABLED_TARGETS "|HWY_AVX2|HWY_AVX3")
endif()

if(BVKIT_SANITIZE MATCHES "undefined")
  # GCC 12's UBSan on the Highway k-DOP kernels (five SIMD targets, 26-49
  # accumulators, all inlined) takes over 6 CPU minutes per file, against 76 s
  # for ASan alone (measured): those files, and the batch and OBB kernels built
  # on the same in-register k-DOP sink, get ASan without UBSan, so that
  # `make test` stays within its time budget. Every other file, the scalar
  # reference k-DOP included, has both. COMPILE_FLAGS, not COMPILE_OPTIONS,
  # which CMakeLists.txt sets for these files.
  set_property(SOURCE src/kernels/kdop_kernels_f32.cc src/kernels/kdop_kernels_f64.cc
    src/kernels/batch_kernels.cc src/kernels/obb_kernels.cc
    APPEND_STRING PROPERTY COMPILE_FLAGS " -fno-sanitize=undefined")
endif()
