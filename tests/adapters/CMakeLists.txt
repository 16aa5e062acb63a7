# The adapters of examples/adapters/, each tested through its own door.
set_property(DIRECTORY PROPERTY LABELS adapters)
if(TARGET gapstiff_umat)
  add_subdirectory(abaqus)
endif()
if(TARGET gapstiff_python AND TARGET gapstiff_evaluate)
  add_subdirectory(python)
endif()
