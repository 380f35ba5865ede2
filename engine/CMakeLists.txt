# The engine's CPU side: scene import, the CPU reference, images, treelet formation and the camera
# model; nothing here touches a Vulkan device. The sanitizer run of tools/test.sh builds this
# library alone with the CPU tests.
file(GLOB_RECURSE CANOPY_CPU_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scene/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/image/*.cpp)
list(APPEND CANOPY_CPU_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/frame/treelets.cpp ${CMAKE_CURRENT_SOURCE_DIR}/frame/camera.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/frame/camera_fit.cpp)
add_library(canopy_cpu STATIC ${CANOPY_CPU_SOURCES})
target_include_directories(canopy_cpu PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}> $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/engine>
  $<INSTALL_INTERFACE:include/canopy> $<INSTALL_INTERFACE:include/canopy/engine>)
target_include_directories(canopy_cpu SYSTEM PRIVATE ${STB_INCLUDE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(canopy_cpu
  PUBLIC Vulkan::Headers glm::glm nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE TinyGLTF::TinyGLTF canopy_warnings)

# The GPU side: the Vulkan context, buffers, passes, tracers and the frame session.
file(GLOB_RECURSE CANOPY_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM CANOPY_ENGINE_SOURCES ${CANOPY_CPU_SOURCES})
add_library(canopy_engine STATIC ${CANOPY_ENGINE_SOURCES})
target_include_directories(canopy_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}> $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/engine>
  $<INSTALL_INTERFACE:include/canopy> $<INSTALL_INTERFACE:include/canopy/engine>)
target_include_directories(canopy_engine SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(canopy_engine
  PUBLIC canopy_cpu Vulkan::Vulkan glm::glm nlohmann_json::nlohmann_json
  PRIVATE TinyGLTF::TinyGLTF canopy_warnings)
include(GNUInstallDirs)
target_compile_definitions(canopy_engine PRIVATE CANOPY_SHADER_DIR="${CANOPY_SHADER_DIR}"
  CANOPY_INSTALLED_SHADER_DIR="${CMAKE_INSTALL_FULL_DATADIR}/canopy/shaders")
add_dependencies(canopy_engine canopy_shaders)

# The engine as a library (find_package(Canopy), examples/render_png): the static library, its
# headers (include/canopy/engine, include/canopy/shaders/shared, as the sources include them) and
# the compiled shaders (share/canopy/shaders, where shaderDirectory() looks last).
set_target_properties(canopy_engine PROPERTIES EXPORT_NAME engine)
set_target_properties(canopy_cpu PROPERTIES EXPORT_NAME cpu)
install(TARGETS canopy_cpu canopy_engine canopy_warnings EXPORT CanopyTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/canopy/engine
        FILES_MATCHING PATTERN "*.h")
install(DIRECTORY ${CMAKE_SOURCE_DIR}/shaders/shared/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/canopy/shaders/shared
        FILES_MATCHING PATTERN "*.h")
install(DIRECTORY ${CANOPY_SHADER_DIR}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/canopy/shaders FILES_MATCHING PATTERN "*.spv")
install(EXPORT CanopyTargets NAMESPACE Canopy:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Canopy)
include(CMakePackageConfigHelpers)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/CanopyConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/CanopyConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Canopy)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/CanopyConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/CanopyConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/CanopyConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Canopy)
