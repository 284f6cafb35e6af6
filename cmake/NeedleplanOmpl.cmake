# OMPL as the imported target needleplan::OMPL.
#
# Debian's omplConfig.cmake (find_package(ompl), lower case) defines variables only, and its
# OMPL_LIBRARIES names Boost .so files and "ode" that a machine without the matching -dev
# packages does not have: keep the OMPL library and the dependencies that exist. Its include
# directories contain /usr/include, which must not become an -isystem path (it breaks
# #include_next in libstdc++), so that one is dropped too. Used by the build and by the
# installed needleplanConfig.cmake.
if(TARGET needleplan::OMPL)
  return()
endif()
find_package(ompl REQUIRED)
set(_needleplan_ompl_libraries)
foreach(_lib IN LISTS OMPL_LIBRARIES)
  if(IS_ABSOLUTE "${_lib}" AND EXISTS "${_lib}")
    list(APPEND _needleplan_ompl_libraries "${_lib}")
  endif()
endforeach()
set(_needleplan_ompl_includes)
foreach(_dir IN LISTS OMPL_INCLUDE_DIRS)
  if(NOT _dir STREQUAL "/usr/include" AND EXISTS "${_dir}")
    list(APPEND _needleplan_ompl_includes "${_dir}")
  endif()
endforeach()
add_library(needleplan::OMPL INTERFACE IMPORTED)
set_target_properties(needleplan::OMPL PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES "${_needleplan_ompl_includes}"
  INTERFACE_LINK_LIBRARIES "${_needleplan_ompl_libraries}")
