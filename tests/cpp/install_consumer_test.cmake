# The install check a user would do: install the built bvkit into a scratch
# prefix, configure examples/cpp against it with find_package(bvkit CONFIG),
# build it and run it. Catches a broken export set, package config, installed
# header tree or missing link dependency, none of which the in-tree tests see.
#
#   cmake -DBVKIT_SOURCE_DIR=<source> -DBVKIT_BINARY_DIR=<build> -DWORK_DIR=<scratch> \
#         -P install_consumer_test.cmake
#
# WORK_DIR is emptied first. The consumer is configured with the generator,
# compiler, build type and dependency locations of the bvkit build, so that it
# links the same way. With a multi-config generator, -DBVKIT_CONFIG=<config>
# picks the configuration (default: the first one that was built).
cmake_minimum_required(VERSION 3.25)

foreach(var BVKIT_SOURCE_DIR BVKIT_BINARY_DIR WORK_DIR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "install_consumer_test: pass -D${var}=...")
  endif()
endforeach()
if(NOT EXISTS "${BVKIT_BINARY_DIR}/CMakeCache.txt")
  message(FATAL_ERROR "install_consumer_test: ${BVKIT_BINARY_DIR} is not a configured bvkit build")
endif()

# WORK_DIR is deleted: refuse anything that holds the source or the build.
file(REAL_PATH "${WORK_DIR}" work_real)
foreach(dir "${BVKIT_SOURCE_DIR}" "${BVKIT_BINARY_DIR}")
  file(REAL_PATH "${dir}" dir_real)
  string(FIND "${dir_real}/" "${work_real}/" at)
  if(at EQUAL 0)
    message(FATAL_ERROR "install_consumer_test: WORK_DIR '${WORK_DIR}' contains '${dir}'")
  endif()
endforeach()

set(prefix "${WORK_DIR}/prefix")
set(build "${WORK_DIR}/build")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

# A value from the bvkit build's cache, or "" when it is not set there.
function(read_cache name out)
  file(STRINGS "${BVKIT_BINARY_DIR}/CMakeCache.txt" line REGEX "^${name}:[A-Z]+=" LIMIT_COUNT 1)
  string(REGEX REPLACE "^${name}:[A-Z]+=" "" value "${line}")
  string(REPLACE "\\;" ";" value "${value}")  # file(STRINGS) escapes list separators
  set(${out} "${value}" PARENT_SCOPE)
endfunction()

# Runs one step; on failure prints its command and output and stops.
function(run_step name)
  string(REPLACE ";" " " shown "${ARGN}")
  message(STATUS "install_consumer_test: ${name}: ${shown}")
  execute_process(COMMAND ${ARGN}
    RESULT_VARIABLE rc
    OUTPUT_VARIABLE output
    ERROR_VARIABLE output)
  if(NOT rc STREQUAL "0")
    message(FATAL_ERROR "install_consumer_test: step '${name}' failed (${rc}).\n"
                        "command: ${shown}\n--- output ---\n${output}")
  endif()
  set(step_output "${output}" PARENT_SCOPE)
endfunction()

read_cache(CMAKE_GENERATOR generator)
read_cache(CMAKE_CXX_COMPILER compiler)
read_cache(CMAKE_BUILD_TYPE build_type)
read_cache(CMAKE_CONFIGURATION_TYPES config_types)
read_cache(hwy_DIR hwy_dir)
read_cache(TBB_DIR tbb_dir)

set(configure_args -S "${BVKIT_SOURCE_DIR}/examples/cpp" -B "${build}"
    "-DCMAKE_PREFIX_PATH=${prefix}"
    -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON)
if(generator)
  list(APPEND configure_args -G "${generator}")
endif()
if(compiler)
  list(APPEND configure_args "-DCMAKE_CXX_COMPILER=${compiler}")
endif()
foreach(dep hwy TBB)
  string(TOLOWER "${dep}" lower)
  if(${lower}_dir AND NOT ${lower}_dir MATCHES "-NOTFOUND$")
    list(APPEND configure_args "-D${dep}_DIR=${${lower}_dir}")
  endif()
endforeach()

set(config_args "")
set(config "")
if(NOT config_types)
  # Single-config build: install what was built, consume with the same type.
  run_step(install "${CMAKE_COMMAND}" --install "${BVKIT_BINARY_DIR}" --prefix "${prefix}")
  if(build_type)
    list(APPEND configure_args "-DCMAKE_BUILD_TYPE=${build_type}")
  endif()
else()
  # Multi-config build: BVKIT_CONFIG if given, else the first configuration
  # that installs (that was built), Release first.
  if(BVKIT_CONFIG)
    set(candidates "${BVKIT_CONFIG}")
  else()
    set(candidates "${config_types}")
    if("Release" IN_LIST candidates)
      list(REMOVE_ITEM candidates Release)
      list(PREPEND candidates Release)
    endif()
  endif()
  set(install_log "")
  foreach(candidate IN LISTS candidates)
    set(command "${CMAKE_COMMAND}" --install "${BVKIT_BINARY_DIR}" --prefix "${prefix}"
        --config "${candidate}")
    string(REPLACE ";" " " shown "${command}")
    message(STATUS "install_consumer_test: install: ${shown}")
    execute_process(COMMAND ${command}
      RESULT_VARIABLE rc OUTPUT_VARIABLE output ERROR_VARIABLE output)
    if(rc STREQUAL "0")
      set(config "${candidate}")
      break()
    endif()
    string(APPEND install_log "--- ${shown} (${rc}) ---\n${output}\n")
  endforeach()
  if(config STREQUAL "")
    message(FATAL_ERROR "install_consumer_test: step 'install' failed for every "
                        "configuration (${candidates}).\n${install_log}")
  endif()
  set(config_args --config "${config}")
  list(APPEND configure_args "-DCMAKE_CONFIGURATION_TYPES=${config}")
endif()

run_step(configure "${CMAKE_COMMAND}" ${configure_args})

# The package must come from the scratch prefix, not from a system install.
file(STRINGS "${build}/CMakeCache.txt" found_dir REGEX "^bvkit_DIR:" LIMIT_COUNT 1)
string(REGEX REPLACE "^bvkit_DIR:[A-Z]+=" "" found_dir "${found_dir}")
file(REAL_PATH "${prefix}" real_prefix)
if(EXISTS "${found_dir}")
  file(REAL_PATH "${found_dir}" found_dir)
endif()
string(FIND "${found_dir}" "${real_prefix}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "install_consumer_test: find_package(bvkit) used '${found_dir}', "
                      "not the install in '${real_prefix}'")
endif()

run_step(build "${CMAKE_COMMAND}" --build "${build}" ${config_args})

set(example "")
foreach(candidate "${build}/bvkit_example" "${build}/bvkit_example.exe"
                  "${build}/${config}/bvkit_example" "${build}/${config}/bvkit_example.exe")
  if(NOT example AND EXISTS "${candidate}" AND NOT IS_DIRECTORY "${candidate}")
    set(example "${candidate}")
  endif()
endforeach()
if(NOT example)
  message(FATAL_ERROR "install_consumer_test: no bvkit_example under ${build}")
endif()
run_step(run "${example}")
message(STATUS "install_consumer_test: example output:\n${step_output}")
message(STATUS "install_consumer_test: passed")
