# The `canopy` command line: main.cpp only wires the subcommands together.
file(GLOB CANOPY_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/canopy/*.cpp)
add_executable(canopy ${CANOPY_CLI_SOURCES})
target_link_libraries(canopy PRIVATE canopy_engine canopy_warnings)
set_target_properties(canopy PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Scene generators: each tools/make_*.cpp is one program.
file(GLOB CANOPY_GENERATORS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/make_*.cpp)
foreach(src ${CANOPY_GENERATORS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE canopy_engine canopy_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)
endforeach()
# make_shading_scenes embeds its PNG textures, written with stb_image_write (libstb-dev).
target_include_directories(make_shading_scenes SYSTEM PRIVATE ${STB_INCLUDE_DIR})
