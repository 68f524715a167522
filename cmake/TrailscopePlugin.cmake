# trailscope_add_plugin(<name> SOURCES <files...> [LIBRARIES <targets...>]
#                       [INSTALL [DESTINATION <folder>]])
#
# Builds libtrailscope_<name>.so, a plugin the trailscope host can load, with the flags it must share with
# the host (position-independent code, hidden visibility except the descriptor, and the host's C++
# standard). Used in the source tree and, through find_package(trailscope), by third-party plugins.
#
# INSTALL: `cmake --install` puts the plugin into the plugin folder of the trailscope it was built
# against (<trailscope prefix>/lib/trailscope/plugins, where that trailscope finds it without
# --plugin-path), or into DESTINATION. In the source tree every plugin is installed there anyway.
#
# The C++ standard is the host's, C++17: the build fingerprint records __cplusplus and the loader
# refuses a plugin built as another. A project that asks for another one (CMAKE_CXX_STANDARD, or -std=
# in CMAKE_CXX_FLAGS) is stopped here with a message, not silently overridden.
function(trailscope_add_plugin name)
  set(TRAILSCOPE_CXX_STANDARD 17)
  cmake_parse_arguments(ARG "INSTALL" "DESTINATION" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "trailscope_add_plugin(${name}): no SOURCES")
  endif()
  set(pin "a trailscope plugin is built as C++${TRAILSCOPE_CXX_STANDARD}, the standard of the host it "
          "loads into (its build fingerprint records __cplusplus, and the loader refuses a plugin "
          "of another standard)")
  if(DEFINED CMAKE_CXX_STANDARD AND NOT CMAKE_CXX_STANDARD STREQUAL TRAILSCOPE_CXX_STANDARD)
    message(FATAL_ERROR "trailscope_add_plugin(${name}): CMAKE_CXX_STANDARD is ${CMAKE_CXX_STANDARD}, but "
            ${pin} ". Set CMAKE_CXX_STANDARD to ${TRAILSCOPE_CXX_STANDARD} or leave it unset.")
  endif()
  string(TOUPPER "${CMAKE_BUILD_TYPE}" config)
  foreach(flags CMAKE_CXX_FLAGS CMAKE_CXX_FLAGS_${config})
    if("${${flags}}" MATCHES "(-std=[^ ]+)")
      message(FATAL_ERROR "trailscope_add_plugin(${name}): ${flags} has ${CMAKE_MATCH_1}, but " ${pin}
              ". Remove ${CMAKE_MATCH_1}; the function sets the standard.")
    endif()
  endforeach()
  set(target trailscope_plugin_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME trailscope_${name}
    PREFIX lib
    CXX_STANDARD ${TRAILSCOPE_CXX_STANDARD}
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
  elseif(ARG_INSTALL)
    set(destination "${ARG_DESTINATION}")
    if(NOT destination)
      set(destination "${trailscope_PLUGIN_DIR}")
    endif()
    install(TARGETS ${target} LIBRARY DESTINATION "${destination}")
  endif()
endfunction()
