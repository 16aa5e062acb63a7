cmake_minimum_required(VERSION 3.21)
project(gapstiff VERSION 0.1.0 DESCRIPTION "Small-strain stiffness of gap-graded granular soils"
        LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(GAPSTIFF_BUILD_CALIBRATION "Build the Ceres-based calibration component" ON)
option(GAPSTIFF_BUILD_DEM "Build the DEM component" ON)
option(GAPSTIFF_BUILD_EXAMPLES "Build the example programs" ${PROJECT_IS_TOP_LEVEL})
option(GAPSTIFF_BUILD_BENCHMARKS "Build the benchmarks (examples/bench) with the examples" ON)
option(GAPSTIFF_INSTALL "Generate install rules" ${PROJECT_IS_TOP_LEVEL})
option(GAPSTIFF_WARNINGS_AS_ERRORS "Treat compiler warnings as errors in tests and examples" OFF)
option(GAPSTIFF_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
option(GAPSTIFF_WITH_OPENMP "The DEM component uses OpenMP when it is found" ON)
option(GAPSTIFF_WITH_CHOLMOD "The DEM's static probe uses CHOLMOD when it is found" ON)
option(GAPSTIFF_BUILD_PYTHON
       "Build the Python module (examples/adapters/python) when pybind11, the Python headers and numpy are found"
       ON)

if(PROJECT_IS_TOP_LEVEL)
  # Explicit -std=c++17 on every compile line (compile_commands.json feeds clang-tidy, whose
  # default standard differs from GCC's).
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GapstiffWarnings)

if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
endif()

# --- gapstiff::core: the model equations (header-only, Eigen only) ---------------------------
add_library(gapstiff_core INTERFACE)
add_library(gapstiff::core ALIAS gapstiff_core)
set_target_properties(gapstiff_core PROPERTIES EXPORT_NAME core)
target_compile_features(gapstiff_core INTERFACE cxx_std_17)
target_include_directories(gapstiff_core INTERFACE
  "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_link_libraries(gapstiff_core INTERFACE Eigen3::Eigen)

# --- gapstiff::dem: the DEM kernel (header-only, Eigen + OpenMP when found) ------------------
# nlohmann-json for the probe's JSON report (dem/probe_report.hpp), zlib for gzip-compressed
# LAMMPS data files. Optional: OpenMP (threads
# over contacts and bodies) and CHOLMOD (the static probe's direct solver); a consumer of the installed package finds the same ones (gapstiffConfig.cmake).
set(GAPSTIFF_DEM_OPENMP OFF)
set(GAPSTIFF_DEM_CHOLMOD OFF)
if(GAPSTIFF_BUILD_DEM)
  add_library(gapstiff_dem INTERFACE)
  add_library(gapstiff::dem ALIAS gapstiff_dem)
  set_target_properties(gapstiff_dem PROPERTIES EXPORT_NAME dem)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(ZLIB REQUIRED)  # gzip-compressed LAMMPS data files (io/gzip_file.hpp)
  target_link_libraries(gapstiff_dem INTERFACE gapstiff_core nlohmann_json::nlohmann_json
                                               ZLIB::ZLIB)
  if(GAPSTIFF_WITH_OPENMP)
    find_package(OpenMP COMPONENTS CXX)
    if(OpenMP_CXX_FOUND)
      # visible to a project that embeds gapstiff with add_subdirectory
      set_target_properties(OpenMP::OpenMP_CXX PROPERTIES IMPORTED_GLOBAL TRUE)
      target_link_libraries(gapstiff_dem INTERFACE OpenMP::OpenMP_CXX)
      set(GAPSTIFF_DEM_OPENMP ON)
    endif()
  endif()
  if(GAPSTIFF_WITH_CHOLMOD)
    include(GapstiffCholmod)
    if(GAPSTIFF_CHOLMOD_FOUND)
      target_link_libraries(gapstiff_dem INTERFACE SuiteSparse::CHOLMOD)
      target_compile_definitions(gapstiff_dem INTERFACE GAPSTIFF_HAVE_CHOLMOD=1)
      set(GAPSTIFF_DEM_CHOLMOD ON)
    endif()
  endif()
  message(STATUS "gapstiff: DEM component (OpenMP ${GAPSTIFF_DEM_OPENMP}, CHOLMOD ${GAPSTIFF_DEM_CHOLMOD})")
endif()

# --- gapstiff::calibration: fits with Ceres (header-only, links Ceres) -----------------------
if(GAPSTIFF_BUILD_CALIBRATION)
  find_package(Ceres 2.1 REQUIRED)
  # the JSON report (calibration/report.hpp)
  find_package(nlohmann_json 3 REQUIRED)
  add_library(gapstiff_calibration INTERFACE)
  add_library(gapstiff::calibration ALIAS gapstiff_calibration)
  set_target_properties(gapstiff_calibration PROPERTIES EXPORT_NAME calibration)
  target_link_libraries(gapstiff_calibration INTERFACE gapstiff_core Ceres::ceres
                        nlohmann_json::nlohmann_json)
  # Under AddressSanitizer Eigen stops assuming that malloc is 16-byte aligned and switches to its
  # own aligned allocator; Debian's libceres was built without ASan and frees Eigen storage with
  # plain free() ("attempting free on address which was not malloc()-ed"). ASan's malloc is
  # 16-byte aligned on x86-64 glibc, so restore Eigen's default to match libceres (build tree only).
  option(GAPSTIFF_SANITIZED "The build uses AddressSanitizer (set by the sanitize preset)" OFF)
  if(GAPSTIFF_SANITIZED OR CMAKE_CXX_FLAGS MATCHES "-fsanitize=[a-z,]*address")
    target_compile_definitions(gapstiff_calibration INTERFACE
      $<BUILD_INTERFACE:EIGEN_MALLOC_ALREADY_ALIGNED=1>)
  endif()
endif()

if(GAPSTIFF_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(PROJECT_IS_TOP_LEVEL)
  include(CTest)
  if(GAPSTIFF_BUILD_FUZZERS)
    add_subdirectory(tests/fuzz)
  elseif(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
endif()

# --- install + package config ----------------------------------------------------------------
if(GAPSTIFF_INSTALL)
  set(GAPSTIFF_CMAKE_DIR "${CMAKE_INSTALL_DATADIR}/cmake/gapstiff")
  install(DIRECTORY include/ DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
  install(TARGETS gapstiff_core EXPORT gapstiffTargets)
  install(EXPORT gapstiffTargets NAMESPACE gapstiff:: DESTINATION "${GAPSTIFF_CMAKE_DIR}")
  if(TARGET gapstiff_dem)
    install(TARGETS gapstiff_dem EXPORT gapstiffDemTargets)
    install(EXPORT gapstiffDemTargets NAMESPACE gapstiff:: DESTINATION "${GAPSTIFF_CMAKE_DIR}")
  endif()
  if(TARGET gapstiff_calibration)
    install(TARGETS gapstiff_calibration EXPORT gapstiffCalibrationTargets)
    install(EXPORT gapstiffCalibrationTargets NAMESPACE gapstiff::
            DESTINATION "${GAPSTIFF_CMAKE_DIR}")
  endif()
  configure_package_config_file(cmake/gapstiffConfig.cmake.in
    "${PROJECT_BINARY_DIR}/gapstiffConfig.cmake" INSTALL_DESTINATION "${GAPSTIFF_CMAKE_DIR}")
  write_basic_package_version_file("${PROJECT_BINARY_DIR}/gapstiffConfigVersion.cmake"
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES "${PROJECT_BINARY_DIR}/gapstiffConfig.cmake"
                "${PROJECT_BINARY_DIR}/gapstiffConfigVersion.cmake"
                "${PROJECT_SOURCE_DIR}/cmake/GapstiffCholmod.cmake"
          DESTINATION "${GAPSTIFF_CMAKE_DIR}")
endif()

# --- coverage report (the "coverage" preset) -------------------------------------------------
option(GAPSTIFF_COVERAGE "Add the coverage-report target (build with --coverage)" OFF)
if(GAPSTIFF_COVERAGE)
  find_program(LCOV lcov REQUIRED)
  add_custom_target(coverage-report
    COMMAND ${LCOV} --quiet --capture --directory "${PROJECT_BINARY_DIR}" --output-file all.info
    COMMAND ${LCOV} --quiet --extract all.info "${PROJECT_SOURCE_DIR}/include/*" --output-file include.info
    COMMAND ${LCOV} --list include.info
    COMMAND ${LCOV} --summary include.info
    WORKING_DIRECTORY "${PROJECT_BINARY_DIR}"
    COMMENT "Line coverage of include/ by the test suite"
    VERBATIM USES_TERMINAL)
endif()
