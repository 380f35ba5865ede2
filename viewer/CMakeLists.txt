# The GLFW viewer (DESIGN.md's top layer): `canopy view`. It links the engine and the options it
# shares with the command line (canopy_options), not the command line itself. The `canopy`
# executable is made here, from the tool commands (canopy_cli) and the viewer's `view`; nothing
# below this folder sees GLFW or Dear ImGui.
find_package(glfw3 3.3 REQUIRED)
find_path(IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui REQUIRED)
find_library(IMGUI_LIBRARY imgui REQUIRED)
find_library(STB_LIBRARY stb REQUIRED) # Debian's libimgui.a uses the system stb (imgui.pc: Requires: stb)

# Dear ImGui's GLFW and Vulkan backends ship as sources in libimgui-dev's documentation folder
# (plain or gzipped, depending on the packaging); they are compiled here, never copied into the repo.
set(IMGUI_BACKEND_SOURCE_DIR /usr/share/doc/libimgui-dev/examples/backends CACHE PATH
    "Folder of imgui_impl_glfw.cpp and imgui_impl_vulkan.cpp (libimgui-dev)")
set(CANOPY_IMGUI_BACKENDS "")
foreach(name imgui_impl_glfw imgui_impl_vulkan)
  set(src ${IMGUI_BACKEND_SOURCE_DIR}/${name}.cpp)
  if(EXISTS ${src})
    list(APPEND CANOPY_IMGUI_BACKENDS ${src})
  elseif(EXISTS ${src}.gz)
    set(out ${CMAKE_CURRENT_BINARY_DIR}/imgui_backends/${name}.cpp)
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/imgui_backends)
    execute_process(COMMAND gzip -dc ${src}.gz OUTPUT_FILE ${out} RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "cannot unpack ${src}.gz")
    endif()
    list(APPEND CANOPY_IMGUI_BACKENDS ${out})
  else()
    message(FATAL_ERROR "Dear ImGui's ${name}.cpp is not in ${IMGUI_BACKEND_SOURCE_DIR} "
                        "(apt-get install libimgui-dev, or -DCANOPY_BUILD_VIEWER=OFF)")
  endif()
endforeach()
add_library(canopy_imgui_backends STATIC ${CANOPY_IMGUI_BACKENDS})
target_include_directories(canopy_imgui_backends SYSTEM PUBLIC ${IMGUI_INCLUDE_DIR} ${IMGUI_INCLUDE_DIR}/backends)
target_link_libraries(canopy_imgui_backends PUBLIC ${IMGUI_LIBRARY} ${STB_LIBRARY} glfw Vulkan::Vulkan)
target_compile_options(canopy_imgui_backends PRIVATE -w) # not our code: no warnings, so -Werror stays ours

# The viewer's code; main.cpp alone makes the executable.
file(GLOB CANOPY_VIEWER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM CANOPY_VIEWER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(canopy_viewer STATIC ${CANOPY_VIEWER_SOURCES})
target_include_directories(canopy_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(canopy_viewer PUBLIC canopy_options canopy_imgui_backends glfw PRIVATE canopy_warnings)

# The program: the tool commands and the viewer's `view`.
add_executable(canopy main.cpp)
target_link_libraries(canopy PRIVATE canopy_viewer canopy_cli canopy_warnings)
set_target_properties(canopy PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
