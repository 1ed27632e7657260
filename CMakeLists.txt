cmake_minimum_required(VERSION 3.22)
project(flocktrack VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(FLOCKTRACK_DDS "both" CACHE STRING "DDS backends to build: fastdds, cyclonedds, both or none (in-process only)")
set_property(CACHE FLOCKTRACK_DDS PROPERTY STRINGS fastdds cyclonedds both none)
if(NOT FLOCKTRACK_DDS MATCHES "^(fastdds|cyclonedds|both|none)$")
  message(FATAL_ERROR "FLOCKTRACK_DDS must be fastdds, cyclonedds, both or none, got '${FLOCKTRACK_DDS}'")
endif()

# Build options every flocktrack target links PRIVATE.
# -ffp-contract=off: no fused multiply-add, so the engine, every agent
# process and every container compute bit-identical trajectories whatever
# CPU flags they were built for.
add_library(flocktrack_options INTERFACE)
target_compile_options(flocktrack_options INTERFACE -Wall -Wextra -ffp-contract=off)
add_library(flocktrack::options ALIAS flocktrack_options)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Protobuf REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)

# Every program in one folder, so the launcher finds its siblings.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

enable_testing()

add_subdirectory(common)
add_subdirectory(target)
add_subdirectory(idl)
add_subdirectory(io)
add_subdirectory(transport)
add_subdirectory(world)
add_subdirectory(agent)
add_subdirectory(tools)
add_subdirectory(bench)

# `cmake --install <build> --prefix P`: the three programs in P/bin, side by
# side as the launcher needs them, and an export set so another CMake project
# can find them (find_package(flocktrack) -> flocktrack::flocktrack, ...). The
# libraries are static and linked in, so they are not installed.
include(GNUInstallDirs)
install(TARGETS flocktrack flocktrack-world flocktrack-agent EXPORT flocktrackTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT flocktrackTargets NAMESPACE flocktrack:: FILE flocktrackConfig.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flocktrack)
option(FLOCKTRACK_BUILD_TESTS "Build the tests" ON)
if(FLOCKTRACK_BUILD_TESTS)
  add_subdirectory(tests)
endif()
