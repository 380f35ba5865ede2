file(GLOB_RECURSE CANOPY_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(canopy_engine STATIC ${CANOPY_ENGINE_SOURCES})
target_include_directories(canopy_engine PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/engine)
target_include_directories(canopy_engine SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(canopy_engine
  PUBLIC Vulkan::Vulkan glm::glm nlohmann_json::nlohmann_json
  PRIVATE TinyGLTF::TinyGLTF canopy_warnings)
target_compile_definitions(canopy_engine PRIVATE CANOPY_SHADER_DIR="${CANOPY_SHADER_DIR}")
add_dependencies(canopy_engine canopy_shaders)
