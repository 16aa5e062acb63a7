# Embeds gapstiff's source tree with add_subdirectory.
cmake_minimum_required(VERSION 3.21)
project(gapstiff_embedding LANGUAGES CXX)
set(GAPSTIFF_BUILD_CALIBRATION OFF CACHE BOOL "")
add_subdirectory("${GAPSTIFF_SOURCE_DIR}" gapstiff)
add_executable(consumer ../consumer/main.cpp)
target_link_libraries(consumer PRIVATE gapstiff::core)
