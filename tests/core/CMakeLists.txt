set_property(DIRECTORY PROPERTY LABELS core)
find_package(Threads REQUIRED)
gapstiff_add_catch_test(core_tests
  SOURCES test_phase.cpp test_presets.cpp test_model.cpp test_types.cpp test_errors.cpp
          test_properties.cpp test_error_types.cpp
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

# The alternative void-ratio functions and mixture laws of the model comparison.
gapstiff_add_catch_test(model_tests SOURCES test_void_ratio_functions.cpp test_mixture_laws.cpp
                        LIBS gapstiff::core)

# elasticity.hpp: the FE tangent and the hypoelastic update (ceres::Jet derivatives where Ceres is
# found, header-only use).
gapstiff_add_catch_test(elasticity_tests SOURCES test_elasticity.cpp LIBS gapstiff::core)
if(Ceres_FOUND)
  target_compile_definitions(elasticity_tests PRIVATE GAPSTIFF_HAVE_CERES=1)
  target_include_directories(elasticity_tests PRIVATE
    $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)
endif()
