# Embeds gapstiff's source tree with add_subdirectory (core and the DEM, no Ceres).
cmake_minimum_required(VERSION 3.21)
project(gapstiff_embedding LANGUAGES CXX)
set(GAPSTIFF_BUILD_CALIBRATION OFF CACHE BOOL "")
add_subdirectory("${GAPSTIFF_SOURCE_DIR}" gapstiff)
add_executable(consumer ../consumer/main.cpp)
target_link_libraries(consumer PRIVATE gapstiff::core)
add_executable(consumer_dem ../consumer/dem.cpp)
target_link_libraries(consumer_dem PRIVATE gapstiff::dem)
