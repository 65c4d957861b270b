# How every library of the project becomes part of the exported package `eeball`.

# eeball_export(<target> <export name>): alias eeball::<export name>, include root src/ in the
# build tree and include/ when installed (headers are included as "eeball/<library>/X.h"),
# installed into the export set eeballTargets.
function(eeball_export target name)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    set(scope INTERFACE)
  else()
    set(scope PUBLIC)
  endif()
  target_include_directories(${target} ${scope}
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  add_library(eeball::${name} ALIAS ${target})
  install(TARGETS ${target} EXPORT eeballTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# eeball_module_library(<name> SOURCES ... LINKS ...): a library of framework modules.
# MAKE_MODULE registers each module from a static initializer that nothing references, so the
# archive eeball_<name>_modules must be linked whole. eeball::<name> is the interface target that
# does this for every consumer ($<LINK_LIBRARY:WHOLE_ARCHIVE,...> travels with the export).
function(eeball_module_library name)
  cmake_parse_arguments(A "" "" "SOURCES;LINKS" ${ARGN})
  add_library(eeball_${name}_modules STATIC ${A_SOURCES})
  target_link_libraries(eeball_${name}_modules PUBLIC eeball_framework ${A_LINKS})
  eeball_export(eeball_${name}_modules ${name}_modules)
  add_library(eeball_${name} INTERFACE)
  # the namespaced name, so that the exported genex names the imported target
  target_link_libraries(eeball_${name} INTERFACE "$<LINK_LIBRARY:WHOLE_ARCHIVE,eeball::${name}_modules>")
  eeball_export(eeball_${name} ${name})
endfunction()

# eeball_binary(<name> SOURCES ... LINKS ...): an installed program.
function(eeball_binary name)
  cmake_parse_arguments(A "" "" "SOURCES;LINKS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_LINKS})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()
