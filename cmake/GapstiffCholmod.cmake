# gapstiff_use_cholmod(<target>): the static probe factorises with CHOLMOD (SuiteSparse, through
# Eigen's CholmodSupport) when it is found, and falls back to Eigen's SimplicialLDLT otherwise.
# Optional: the DEM component itself does not depend on SuiteSparse.
find_library(GAPSTIFF_CHOLMOD_LIBRARY cholmod)
find_path(GAPSTIFF_CHOLMOD_INCLUDE cholmod.h PATH_SUFFIXES suitesparse)
function(gapstiff_use_cholmod target)
  if(GAPSTIFF_CHOLMOD_LIBRARY AND GAPSTIFF_CHOLMOD_INCLUDE)
    target_compile_definitions(${target} PRIVATE GAPSTIFF_HAVE_CHOLMOD=1)
    target_include_directories(${target} PRIVATE ${GAPSTIFF_CHOLMOD_INCLUDE})
    target_link_libraries(${target} PRIVATE ${GAPSTIFF_CHOLMOD_LIBRARY})
  endif()
endfunction()
