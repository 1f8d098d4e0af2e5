cmake_minimum_required(VERSION 3.25)
project(softik VERSION 0.1.0 DESCRIPTION "Soft-robot IK, simulation, rendering and reports" LANGUAGES C CXX)

# Options (common prefix SOFTIK_)
option(SOFTIK_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SOFTIK_BUILD_BENCHMARKS "Build the Google Benchmark targets (not run by ctest)" ON)
option(SOFTIK_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

add_compile_options(-Wall -Wextra)
if(SOFTIK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Dependencies: all from Debian packages (.ci/packages.txt)
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# Version and git revision, baked into the binary
find_package(Git QUIET)
set(SOFTIK_GIT_REVISION "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE _rev OUTPUT_STRIP_TRAILING_WHITESPACE
    RESULT_VARIABLE _rev_rc ERROR_QUIET)
  if(_rev_rc EQUAL 0)
    set(SOFTIK_GIT_REVISION "${_rev}")
  endif()
endif()
configure_file(cmake/version.hpp.in ${CMAKE_BINARY_DIR}/generated/softik/version.hpp @ONLY)

include(cmake/embed.cmake)

# Layers: app -> report -> media -> core and app -> render -> media (assets is data, used by
# render, report and app). media (render/media) holds images, PNG files, the atomic file writer
# and the manifest of a run's files: report reads and writes PNGs without linking GL.
add_subdirectory(assets)
add_subdirectory(core)
add_subdirectory(render/media)
add_subdirectory(render)
add_subdirectory(report)
add_subdirectory(app)

if(SOFTIK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
