find_package(Threads REQUIRED)
gapstiff_add_catch_test(core_tests
  SOURCES test_phase.cpp test_presets.cpp test_model.cpp test_types.cpp test_errors.cpp
          test_properties.cpp
  LIBS gapstiff::core Threads::Threads)
# The quad-precision reference (reference.hpp) uses GCC's libquadmath where available.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_link_libraries(core_tests PRIVATE quadmath)
endif()
# ceres::Jet is header-only here: only its include directory is needed.
find_package(Ceres 2.1 QUIET)
if(Ceres_FOUND)
  target_compile_definitions(core_tests PRIVATE GAPSTIFF_TEST_WITH_CERES)
  target_include_directories(core_tests PRIVATE
    $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)
endif()
