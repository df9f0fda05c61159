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

# A build of everything with AddressSanitizer and UndefinedBehaviorSanitizer (.ci/run runs
# the unit tests in it); MARS_FUZZ adds the libFuzzer targets of tests/fuzz (clang only).
option(MARS_SANITIZE "Build with ASan and UBSan" OFF)
option(MARS_FUZZ "Build the libFuzzer targets (clang; implies MARS_SANITIZE)" OFF)
if(MARS_FUZZ)
  set(MARS_SANITIZE ON)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MARS_FUZZ needs clang (libFuzzer): CXX=clang++ cmake ...")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(MARS_SANITIZE)
  # -O1 and line tables only: the usual sanitizer build, and half the compile time of -O2 -g.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -O1
                      $<IF:$<CXX_COMPILER_ID:Clang>,-gline-tables-only,-g1>)
  add_link_options(-fsanitize=address,undefined)
  set(MARS_STATIC_BINARY OFF CACHE BOOL "" FORCE)  # the sanitizers' runtimes are shared
endif()

# Linking the static mars and the test executables with GNU ld is most of an incremental
# rebuild (about 45 of 55 s after touching one reactive source); lld links them all in a
# few seconds. Used when the compiler can (Debian: apt-get install lld).
option(MARS_USE_LLD "Link with lld when it is there" ON)
if(MARS_USE_LLD)
  include(CheckLinkerFlag)
  check_linker_flag(CXX "-fuse-ld=lld" MARS_HAVE_LLD)
  if(MARS_HAVE_LLD)
    add_link_options(-fuse-ld=lld)
  endif()
endif()

find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# Agents as separate processes talk through an MQTT broker (net/). libmosquitto is optional:
# without it mars builds and runs as before, with the in-process bus only. Its header is
# used at build time (libmosquitto-dev); the library is loaded at run time, by the first
# MQTT client (net/mosquitto_api.h), so the commands that use no broker start without it.
option(MARS_MQTT "Talk MQTT through libmosquitto when it is found" ON)
set(MARS_HAVE_MQTT OFF)
if(MARS_MQTT)
  find_package(PkgConfig)
  if(PkgConfig_FOUND)
    pkg_check_modules(MOSQUITTO IMPORTED_TARGET libmosquitto)
  endif()
  if(MOSQUITTO_FOUND)
    set(MARS_HAVE_MQTT ON)
  endif()
endif()
if(MARS_HAVE_MQTT)
  message(STATUS "MQTT: on (libmosquitto ${MOSQUITTO_VERSION}, loaded at run time)")
elseif(MARS_MQTT)
  message(STATUS "MQTT: off (libmosquitto not found; apt-get install libmosquitto-dev)")
else()
  message(STATUS "MQTT: off (MARS_MQTT=OFF)")
endif()

# Where the benchmark PDDL lives; tests and bench/ read it from here and skip with a
# plain message when it is absent. It is not ours to ship.
set(MARS_BENCHMARKS_DIR "${CMAKE_SOURCE_DIR}/../shared/benchmarks" CACHE PATH
    "Directory of the benchmark PDDL (not shipped with mars)")

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(MarsLibrary)

# Dependencies run one way: cli -> net -> reactive (its rooms, reactive/CMakeLists.txt) ->
# validate, planner -> sas -> parser -> core. scripts/check_layers.py checks the includes.
add_subdirectory(core)
add_subdirectory(parser)
add_subdirectory(sas)
add_subdirectory(planner)
add_subdirectory(validate)
add_subdirectory(reactive)
if(MARS_HAVE_MQTT)
  add_subdirectory(net)
endif()
add_subdirectory(cli)

# The Mars rover example (domain, problems, observed states; classical and temporal) and the
# reference executor of `mars run`, so that the README's commands run from the installed
# share/mars/ as they are.
include(GNUInstallDirs)
install(DIRECTORY domains/mars domains/mars-temporal DESTINATION ${CMAKE_INSTALL_DATADIR}/mars/domains)
install(DIRECTORY problems/mars problems/mars-temporal
        DESTINATION ${CMAKE_INSTALL_DATADIR}/mars/problems PATTERN "*.py" EXCLUDE)
install(DIRECTORY examples/executor DESTINATION ${CMAKE_INSTALL_DATADIR}/mars/examples
        PATTERN "__pycache__" EXCLUDE)

include(CTest)
if(BUILD_TESTING)
  find_package(Catch2 2 REQUIRED)
  add_subdirectory(tests)
endif()
if(MARS_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
