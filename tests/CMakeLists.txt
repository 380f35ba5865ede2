# One GoogleTest executable per tests/test_*.cpp. Every test runs with the Vulkan validation
# layer on (CANOPY_VALIDATION=1): any validation message fails it.
find_package(GTest REQUIRED)
include(GoogleTest)
set(CANOPY_SHARED_DIR ${CMAKE_SOURCE_DIR}/../shared)
set(CANOPY_MESA25_DIR ${CMAKE_SOURCE_DIR}/.mesa25 CACHE PATH "Mesa 25's lavapipe, unpacked by tools/get_mesa25.sh (test_driver_gpu)")
file(GLOB CANOPY_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(NOT CANOPY_BUILD_VIEWER)
  list(FILTER CANOPY_TEST_SOURCES EXCLUDE REGEX "/test_viewer\\.cpp$") # the viewer's own test needs it built
endif()
# The test support in two halves: the CPU half (paths, the CLI runner, fixtures, ray sets) links the
# engine's CPU side alone, so that the CPU tests below (the sanitizer run of tools/test.sh) build
# without the GPU side; the GPU half adds the tests' Vulkan context and the built scenes.
set(CANOPY_TEST_GPU_SUPPORT ${CMAKE_CURRENT_SOURCE_DIR}/support/built_scene.cpp ${CMAKE_CURRENT_SOURCE_DIR}/support/lavapipe_context.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/support/reference_settings.cpp)
file(GLOB CANOPY_TEST_CPU_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
list(REMOVE_ITEM CANOPY_TEST_CPU_SUPPORT ${CANOPY_TEST_GPU_SUPPORT})
# The canopy binary the tests run (runCanopy); the sanitizer run points it at the main build's.
set(CANOPY_TEST_EXE "" CACHE FILEPATH "The canopy binary the tests run (default: this build's)")
add_library(canopy_test_cpu_support STATIC ${CANOPY_TEST_CPU_SUPPORT})
target_link_libraries(canopy_test_cpu_support PUBLIC canopy_cpu GTest::gtest canopy_warnings)
target_include_directories(canopy_test_cpu_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(canopy_test_cpu_support PUBLIC
  CANOPY_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  CANOPY_SHARED_DIR="${CANOPY_SHARED_DIR}"
  CANOPY_BINARY_DIR="${CMAKE_BINARY_DIR}"
  CANOPY_EXE="$<IF:$<BOOL:${CANOPY_TEST_EXE}>,${CANOPY_TEST_EXE},$<TARGET_FILE:canopy>>"
  CANOPY_MESA25_DIR="${CANOPY_MESA25_DIR}")
add_library(canopy_test_support STATIC ${CANOPY_TEST_GPU_SUPPORT})
target_link_libraries(canopy_test_support PUBLIC canopy_test_cpu_support canopy_engine GTest::gtest canopy_warnings)
# The tests that need no Vulkan device: import, the CPU reference, images, FLIP, malformed files.
set(CANOPY_CPU_TESTS test_import test_reference test_image test_flip test_malformed test_tonemap test_owen_sobol)

# The tests' own files compile at -O1 (their loops are glue; the oracles they call live in
# support/ and the engine, which keep the build type's level), with one precompiled header of
# GoogleTest, JSON and GLM made once for all of them: most of the suite's build time otherwise.
# The header's owner is a target of its own, so that building a few tests (the sanitizer run)
# does not build another test for its header.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/test_pch_owner.cpp "// owns the tests' precompiled header\n")
add_library(canopy_test_pch OBJECT ${CMAKE_CURRENT_BINARY_DIR}/test_pch_owner.cpp)
target_link_libraries(canopy_test_pch PRIVATE canopy_test_cpu_support GTest::gtest_main canopy_warnings)
target_compile_options(canopy_test_pch PRIVATE -O1)
target_precompile_headers(canopy_test_pch PRIVATE <gtest/gtest.h> <nlohmann/json.hpp> <glm/glm.hpp> <string> <vector>)
foreach(src ${CANOPY_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  if(name IN_LIST CANOPY_CPU_TESTS)
    target_link_libraries(${name} PRIVATE canopy_test_cpu_support GTest::gtest_main canopy_warnings)
  else()
    target_link_libraries(${name} PRIVATE canopy_test_support GTest::gtest_main canopy_warnings)
  endif()
  target_compile_options(${name} PRIVATE -O1)
  target_precompile_headers(${name} REUSE_FROM canopy_test_pch)
  add_dependencies(${name} make_cornell_box fixtures)
  if(NOT CANOPY_TEST_EXE)
    add_dependencies(${name} canopy)
  endif()
  if(name STREQUAL "test_driver_gpu")
    continue() # registered below, with Mesa 25's lavapipe
  endif()
  gtest_discover_tests(${name}
    DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "CANOPY_VALIDATION=1" TIMEOUT 600)
endforeach()

# test_cli_help compares the help with the option tables themselves (tools/options, and the
# viewer's rows where it is built).
target_link_libraries(test_cli_help PRIVATE canopy_options)
if(CANOPY_BUILD_VIEWER)
  target_link_libraries(test_cli_help PRIVATE canopy_viewer)
  target_compile_definitions(test_cli_help PRIVATE CANOPY_TEST_VIEWER=1)
endif()

# tools/bench_plots.py plots every swept option of real bench records (a Python test; exit 77,
# shown by ctest as skipped, where /usr/bin/python3 has no matplotlib).
add_test(NAME BenchPlots.EverySweptOptionIsPlottedOrNamed
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_plots.py
                 $<IF:$<BOOL:${CANOPY_TEST_EXE}>,${CANOPY_TEST_EXE},$<TARGET_FILE:canopy>>)
set_tests_properties(BenchPlots.EverySweptOptionIsPlottedOrNamed PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
                     ENVIRONMENT "CANOPY_VALIDATION=1")

# test_viewer drives the viewer's window-free parts (fly camera, stats history) directly too; its
# tests are split over tests/viewer/*.cpp (one binary, as test_import below).
if(TARGET test_viewer)
  target_link_libraries(test_viewer PRIVATE canopy_viewer)
  file(GLOB CANOPY_VIEWER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/*.cpp)
  target_sources(test_viewer PRIVATE ${CANOPY_VIEWER_TEST_SOURCES})
endif()

# The driver ray tracing path on Mesa 25's lavapipe (tools/get_mesa25.sh unpacks it; never
# installed over Debian 12's Mesa 22.3, which has no ray tracing); without it the tests fail, never
# skip. Each test runs through a wrapper that selects it (gtest_discover_tests passes one
# environment entry only: the rest are the wrapper's), so that ctest sees every test on its own
# and a corpus scene that is absent shows as skipped.
set(mesa25 ${CANOPY_MESA25_DIR})
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/with_mesa25 CONTENT [=[#!/bin/sh
# Runs its arguments on Mesa 25's lavapipe (tests/CMakeLists.txt writes this file).
export VK_DRIVER_FILES=@mesa25@/lvp_icd.json VK_ICD_FILENAMES=@mesa25@/lvp_icd.json
export LD_LIBRARY_PATH=@mesa25@/usr/lib/x86_64-linux-gnu${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
export CANOPY_REQUIRE_RAY_TRACING=1
exec "$@"
]=] @ONLY)
file(CHMOD ${CMAKE_CURRENT_BINARY_DIR}/with_mesa25 PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
set_target_properties(test_driver_gpu PROPERTIES CROSSCOMPILING_EMULATOR ${CMAKE_CURRENT_BINARY_DIR}/with_mesa25)
gtest_discover_tests(test_driver_gpu DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "CANOPY_VALIDATION=1" TIMEOUT 600)
# staging: the frames again with device-local buffers and staging copies (the GPU's memory path);
# the corpus frames' sweep adds scenes, not memory paths.
add_test(NAME test_driver_gpu_staging COMMAND ${CMAKE_CURRENT_BINARY_DIR}/with_mesa25 $<TARGET_FILE:test_driver_gpu>
  --gtest_filter=DriverTraversal.*:-DriverTraversal.ShadedCorpusFramesEqualTheStackTraversals)
set_tests_properties(test_driver_gpu_staging PROPERTIES TIMEOUT 900 ENVIRONMENT "CANOPY_VALIDATION=1;CANOPY_TEST_STAGING=1")

# The GPU's memory path (device-local buffers, staging copies) exercised on lavapipe too.
foreach(name test_frame test_bvh_build_gpu)
  add_test(NAME ${name}_staging COMMAND ${name})
  set_tests_properties(${name}_staging PROPERTIES ENVIRONMENT "CANOPY_VALIDATION=1;CANOPY_TEST_STAGING=1" TIMEOUT 600)
endforeach()

# The importer's tests are one binary (test_import), split over tests/import/*.cpp, so that
# `ctest -R Import` and the sanitizer run of tools/test.sh cover them all.
file(GLOB CANOPY_IMPORT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/import/*.cpp)
target_sources(test_import PRIVATE ${CANOPY_IMPORT_TEST_SOURCES})
