# The `canopy` command line: a library of subcommands (canopy_cli) and a main that wires them
# together. With the viewer, viewer/ makes the `canopy` executable instead (its main adds `view`),
# so that nothing here includes GLFW or ImGui (DESIGN.md's layers).
# What the command line and the viewer share (tools/options): argument parsing, the frame options
# and their argv round trip, the frame sink (PNG files or ffmpeg). The viewer links it, not the CLI.
file(GLOB CANOPY_OPTIONS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/options/*.cpp)
add_library(canopy_options STATIC ${CANOPY_OPTIONS_SOURCES})
target_include_directories(canopy_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/options)
target_link_libraries(canopy_options PUBLIC canopy_engine PRIVATE canopy_warnings)

file(GLOB CANOPY_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/canopy/*.cpp)
list(REMOVE_ITEM CANOPY_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/canopy/main.cpp)
add_library(canopy_cli STATIC ${CANOPY_CLI_SOURCES})
target_include_directories(canopy_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/canopy)
# `canopy --version`: the project's version and, where git can say at configure time, the commit
# (as of the last configure; tools/canopy/version.cpp alone includes it).
find_package(Git QUIET)
set(CANOPY_GIT_COMMIT "")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                  OUTPUT_VARIABLE CANOPY_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE git_rc)
  if(NOT git_rc EQUAL 0)
    set(CANOPY_GIT_COMMIT "")
  endif()
endif()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/canopy_version.h CONTENT
  "#define CANOPY_VERSION \"@PROJECT_VERSION@\"\n#define CANOPY_GIT_COMMIT \"@CANOPY_GIT_COMMIT@\"\n" @ONLY)
target_include_directories(canopy_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(canopy_cli PUBLIC canopy_options canopy_engine PRIVATE canopy_warnings)
if(NOT CANOPY_BUILD_VIEWER)
  add_executable(canopy canopy/main.cpp)
  target_link_libraries(canopy PRIVATE canopy_cli canopy_warnings)
  set_target_properties(canopy PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()

# Scene generators: each tools/make_*.cpp is one program.
file(GLOB CANOPY_GENERATORS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/make_*.cpp)
foreach(src ${CANOPY_GENERATORS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE canopy_cpu canopy_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)
endforeach()
# sbvh_table: SAH cost and references of the binned SAH tree against the SBVH (docs/benchmarks.md).
add_executable(sbvh_table sbvh_table.cpp)
target_link_libraries(sbvh_table PRIVATE canopy_cpu canopy_warnings)
set_target_properties(sbvh_table PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)
# make_shading_scenes embeds its PNG textures, encoded by the engine (engine/image/image.h); its
# geometry, images, glTF document and scenes are in tools/shading_scenes/.
file(GLOB CANOPY_SHADING_SCENES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shading_scenes/*.cpp)
target_sources(make_shading_scenes PRIVATE ${CANOPY_SHADING_SCENES_SOURCES})
# The fixture scenes of the tests (tools/make_fixtures.cpp), written into build/fixtures at build
# time.
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/fixtures/written
  COMMAND make_fixtures ${CMAKE_BINARY_DIR}/fixtures
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_BINARY_DIR}/fixtures/written
  DEPENDS make_fixtures
  COMMENT "Writing the fixture scenes into ${CMAKE_BINARY_DIR}/fixtures")
add_custom_target(fixtures ALL DEPENDS ${CMAKE_BINARY_DIR}/fixtures/written)
