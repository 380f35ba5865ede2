# Every shaders/*.comp (and the driver ray tracing stages, *.rgen/.rmiss/.rchit/.rahit) compiles
# to build/shaders/NAME.spv at build time; glslangValidator's depfile tracks includes, so editing a
# shared header rebuilds every shader that includes it.
file(GLOB CANOPY_SHADER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.comp ${CMAKE_CURRENT_SOURCE_DIR}/*.rgen
     ${CMAKE_CURRENT_SOURCE_DIR}/*.rmiss ${CMAKE_CURRENT_SOURCE_DIR}/*.rchit ${CMAKE_CURRENT_SOURCE_DIR}/*.rahit)
set(CANOPY_SHADER_OUT ${CMAKE_BINARY_DIR}/shaders)
file(MAKE_DIRECTORY ${CANOPY_SHADER_OUT})
set(spv_files)
foreach(src ${CANOPY_SHADER_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  set(spv ${CANOPY_SHADER_OUT}/${name}.spv)
  add_custom_command(
    OUTPUT ${spv}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.2 -g -I${CMAKE_CURRENT_SOURCE_DIR}
            --depfile ${CANOPY_SHADER_OUT}/${name}.d -o ${spv} ${src}
    DEPENDS ${src}
    DEPFILE ${CANOPY_SHADER_OUT}/${name}.d
    COMMENT "glslang ${name}"
    VERBATIM)
  list(APPEND spv_files ${spv})
endforeach()
add_custom_target(canopy_shaders ALL DEPENDS ${spv_files})
set(CANOPY_SHADER_DIR ${CANOPY_SHADER_OUT} PARENT_SCOPE)
