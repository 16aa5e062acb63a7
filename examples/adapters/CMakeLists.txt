# The doors to other ecosystems, each in its own folder and target.
add_subdirectory(abaqus)
add_subdirectory(python)
