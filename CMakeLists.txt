cmake_minimum_required(VERSION 3.20)
project(mars VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Planning and reactive plan repair")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "Build out of source: cmake -S . -B build")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MARS_WERROR "Treat warnings as errors" OFF)
add_compile_options(-Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports `"literal" + std::string` as a memcpy overlap (GCC bug 105329).
  add_compile_options(-Wno-restrict)
endif()
if(MARS_WERROR)
  add_compile_options(-Werror)
endif()

find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# Where the benchmark PDDL lives; tests and bench/ read it from here and skip with a
# plain message when it is absent. It is not ours to ship.
set(MARS_BENCHMARKS_DIR "${CMAKE_SOURCE_DIR}/../shared/benchmarks" CACHE PATH
    "Directory of the benchmark PDDL (not shipped with mars)")

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(MarsLibrary)

# Dependencies run one way: cli -> reactive -> planner -> sas -> parser -> core.
add_subdirectory(core)
add_subdirectory(parser)
add_subdirectory(sas)
add_subdirectory(planner)
add_subdirectory(validate)
add_subdirectory(reactive)
add_subdirectory(cli)

# The Mars rover example (domain, problems, observed states) for `mars` on the PATH.
include(GNUInstallDirs)
install(DIRECTORY domains/mars DESTINATION ${CMAKE_INSTALL_DATADIR}/mars/domains)
install(DIRECTORY problems/mars DESTINATION ${CMAKE_INSTALL_DATADIR}/mars/problems
        PATTERN "*.py" EXCLUDE)

include(CTest)
if(BUILD_TESTING)
  find_package(Catch2 2 REQUIRED)
  add_subdirectory(tests)
endif()
