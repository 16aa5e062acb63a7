# Uses an installed gapstiff through find_package.
cmake_minimum_required(VERSION 3.21)
project(gapstiff_consumer LANGUAGES CXX)
find_package(gapstiff 0.1 CONFIG REQUIRED COMPONENTS core)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE gapstiff::core)
