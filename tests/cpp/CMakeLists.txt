# One GoogleTest binary per *_test.cc; shared test utilities in testing/.
find_package(GTest REQUIRED)
include(GoogleTest)
find_library(GMP_LIBRARY gmp REQUIRED)
find_path(GMP_INCLUDE_DIR gmp.h REQUIRED)

file(GLOB BVKIT_TESTING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/testing/*.cc)
add_library(bvkit_testing STATIC ${BVKIT_TESTING_SOURCES})
target_include_directories(bvkit_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src ${GMP_INCLUDE_DIR})
target_link_libraries(bvkit_testing PUBLIC bvkit bvkit_ply GTest::gtest ${GMP_LIBRARY})
target_compile_definitions(bvkit_testing PUBLIC BVKIT_DEFAULT_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes")

file(GLOB BVKIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${BVKIT_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE bvkit_testing GTest::gtest_main hwy::hwy TBB::tbb)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# Installs bvkit into a scratch prefix and builds examples/cpp against it.
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBVKIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DBVKIT_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer_test.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 300)
