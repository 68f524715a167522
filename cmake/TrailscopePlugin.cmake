# trailscope_add_plugin(<name> SOURCES <files...> [LIBRARIES <targets...>])
#
# Builds libtrailscope_<name>.so, a plugin the trailscope host can load, with the flags it must share with
# the host (C++17, position-independent code, hidden visibility except the descriptor). Used in the
# source tree and, through find_package(trailscope), by third-party plugins.
function(trailscope_add_plugin name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "trailscope_add_plugin(${name}): no SOURCES")
  endif()
  set(target trailscope_plugin_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME trailscope_${name}
    PREFIX lib
    CXX_STANDARD 17
    CXX_STANDARD_REQUIRED ON
    CXX_EXTENSIONS OFF
    POSITION_INDEPENDENT_CODE ON
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_link_libraries(${target} PRIVATE trailscope::core ${ARG_LIBRARIES})
  if(TARGET trailscope_core)  # inside the trailscope source tree
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${TRAILSCOPE_PLUGIN_BUILD_DIR}")
    install(TARGETS ${target} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/trailscope/plugins)
    add_dependencies(trailscope_plugins ${target})
  endif()
endfunction()
