set_property(DIRECTORY PROPERTY LABELS package)
# Packaging: install into a fresh prefix, then build consumers of every component (core, dem,
# calibration) with find_package, and others (core, dem) that embed the source tree with
# add_subdirectory.
set(prefix "${CMAKE_CURRENT_BINARY_DIR}/prefix")
set(gen -G "${CMAKE_GENERATOR}")
add_test(NAME package:install
  COMMAND ${CMAKE_COMMAND} -E rm -rf "${prefix}" "${CMAKE_CURRENT_BINARY_DIR}/consumer"
          "${CMAKE_CURRENT_BINARY_DIR}/subdirectory")
add_test(NAME package:install-into-prefix
  COMMAND ${CMAKE_COMMAND} --install "${PROJECT_BINARY_DIR}" --prefix "${prefix}")
add_test(NAME package:find_package-configure
  COMMAND ${CMAKE_COMMAND} ${gen} -S "${CMAKE_CURRENT_SOURCE_DIR}/consumer"
          -B "${CMAKE_CURRENT_BINARY_DIR}/consumer" -DCMAKE_PREFIX_PATH=${prefix}
          -DCMAKE_BUILD_TYPE=Release)
add_test(NAME package:find_package-build
  COMMAND ${CMAKE_COMMAND} --build "${CMAKE_CURRENT_BINARY_DIR}/consumer")
add_test(NAME package:find_package-run COMMAND "${CMAKE_CURRENT_BINARY_DIR}/consumer/consumer")
add_test(NAME package:find_package-run-dem
  COMMAND "${CMAKE_CURRENT_BINARY_DIR}/consumer/consumer_dem")
add_test(NAME package:find_package-run-calibration
  COMMAND "${CMAKE_CURRENT_BINARY_DIR}/consumer/consumer_calibration")
add_test(NAME package:add_subdirectory-configure
  COMMAND ${CMAKE_COMMAND} ${gen} -S "${CMAKE_CURRENT_SOURCE_DIR}/subdirectory"
          -B "${CMAKE_CURRENT_BINARY_DIR}/subdirectory" -DGAPSTIFF_SOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DCMAKE_BUILD_TYPE=Release)
add_test(NAME package:add_subdirectory-build
  COMMAND ${CMAKE_COMMAND} --build "${CMAKE_CURRENT_BINARY_DIR}/subdirectory"
          --target consumer consumer_dem)
add_test(NAME package:add_subdirectory-run
  COMMAND "${CMAKE_CURRENT_BINARY_DIR}/subdirectory/consumer")
add_test(NAME package:add_subdirectory-run-dem
  COMMAND "${CMAKE_CURRENT_BINARY_DIR}/subdirectory/consumer_dem")
set_tests_properties(package:install PROPERTIES FIXTURES_SETUP package_clean)
set_tests_properties(package:install-into-prefix PROPERTIES FIXTURES_REQUIRED package_clean
                     FIXTURES_SETUP package_prefix)
set_tests_properties(package:find_package-configure PROPERTIES FIXTURES_REQUIRED package_prefix
                     FIXTURES_SETUP consumer_configured)
set_tests_properties(package:find_package-build PROPERTIES FIXTURES_REQUIRED consumer_configured
                     FIXTURES_SETUP consumer_built)
set_tests_properties(package:find_package-run package:find_package-run-dem
  package:find_package-run-calibration PROPERTIES FIXTURES_REQUIRED consumer_built)
set_tests_properties(package:add_subdirectory-configure PROPERTIES FIXTURES_REQUIRED package_clean
                     FIXTURES_SETUP embedding_configured)
set_tests_properties(package:add_subdirectory-build PROPERTIES FIXTURES_REQUIRED embedding_configured
                     FIXTURES_SETUP embedding_built)
set_tests_properties(package:add_subdirectory-run package:add_subdirectory-run-dem
  PROPERTIES FIXTURES_REQUIRED embedding_built)
set_tests_properties(package:install package:install-into-prefix package:find_package-configure
  package:find_package-build package:find_package-run package:find_package-run-dem
  package:find_package-run-calibration package:add_subdirectory-configure
  package:add_subdirectory-build package:add_subdirectory-run package:add_subdirectory-run-dem
  PROPERTIES RESOURCE_LOCK package)
