# The static probe's direct solver is CHOLMOD (SuiteSparse, supernodal, through Eigen's
# CholmodSupport) when it is found; otherwise Eigen's SimplicialLDLT. Optional: the DEM component
# works without it. Provides the imported target SuiteSparse::CHOLMOD (the name SuiteSparse 7's
# own package config exports) and sets GAPSTIFF_CHOLMOD_FOUND. Used by the build and, installed
# beside the package config, by consumers of gapstiff::dem.
if(NOT TARGET SuiteSparse::CHOLMOD)
  find_package(CHOLMOD CONFIG QUIET)
endif()
if(NOT TARGET SuiteSparse::CHOLMOD)
  find_library(GAPSTIFF_CHOLMOD_LIBRARY cholmod)
  find_path(GAPSTIFF_CHOLMOD_INCLUDE cholmod.h PATH_SUFFIXES suitesparse)
  mark_as_advanced(GAPSTIFF_CHOLMOD_LIBRARY GAPSTIFF_CHOLMOD_INCLUDE)
  if(GAPSTIFF_CHOLMOD_LIBRARY AND GAPSTIFF_CHOLMOD_INCLUDE)
    add_library(SuiteSparse::CHOLMOD UNKNOWN IMPORTED GLOBAL)
    set_target_properties(SuiteSparse::CHOLMOD PROPERTIES
      IMPORTED_LOCATION "${GAPSTIFF_CHOLMOD_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${GAPSTIFF_CHOLMOD_INCLUDE}")
  endif()
endif()
if(TARGET SuiteSparse::CHOLMOD)
  # visible to a project that embeds gapstiff with add_subdirectory and links gapstiff::dem
  set_target_properties(SuiteSparse::CHOLMOD PROPERTIES IMPORTED_GLOBAL TRUE)
  set(GAPSTIFF_CHOLMOD_FOUND TRUE)
else()
  set(GAPSTIFF_CHOLMOD_FOUND FALSE)
endif()
