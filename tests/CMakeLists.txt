# One test executable per source folder (tests mirror the source layout; tests/reactive/
# has a folder per room, one executable for all of them). Each links only the library it
# tests (and what that pulls in); CLI tests run the built `mars` binary.
include(Catch)

add_library(mars_test_main OBJECT support/catch_main.cpp support/test_support.cpp)
target_link_libraries(mars_test_main PUBLIC Catch2::Catch2 mars_core)
target_compile_options(mars_test_main PRIVATE -O1)  # Catch's runner: -O3 buys nothing here
target_include_directories(mars_test_main PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(mars_test_main PUBLIC
  MARS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MARS_DEFAULT_BENCHMARKS_DIR="${MARS_BENCHMARKS_DIR}"
  MARS_BINARY="$<TARGET_FILE:mars>")

function(mars_test_suite folder)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(tests_${folder} ${sources})
  target_link_libraries(tests_${folder} PRIVATE mars_test_main ${ARGN})
  # Test code is assertions and set-up around calls into the optimised libraries: -O1
  # compiles in half the time of -O3. The headers every test file includes are
  # precompiled once (tests/support/pch.h) and shared by all test executables.
  target_compile_options(tests_${folder} PRIVATE -O1)
  if(folder STREQUAL "core")
    target_precompile_headers(tests_core PRIVATE support/pch.h)
  else()
    target_precompile_headers(tests_${folder} REUSE_FROM tests_core)
  endif()
  if(MARS_WERROR)
    target_compile_options(tests_${folder} PRIVATE -Werror)
  endif()
  add_dependencies(tests_${folder} mars)
  # Exit code 77: the test said it skipped (tests/support/catch_main.cpp). Labels: `ctest -L
  # unit` runs the tests on our own inputs, `ctest -L benchmark` those over the benchmark
  # PDDL (Catch tag [benchmarks]), discovered only in a folder whose sources have that tag:
  # an empty set would warn that the executable "contains no tests".
  catch_discover_tests(tests_${folder} TEST_SPEC "~[benchmarks]~[.]"
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 LABELS unit)
  set(has_benchmarks FALSE)
  foreach(source IN LISTS sources)
    file(STRINGS ${source} tagged REGEX "\\[benchmarks\\]")
    if(tagged)
      set(has_benchmarks TRUE)
    endif()
  endforeach()
  if(has_benchmarks)
    catch_discover_tests(tests_${folder} TEST_SPEC "[benchmarks]"
                         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 LABELS benchmark)
  endif()
endfunction()

mars_test_suite(core mars_core)
mars_test_suite(parser mars_parser)
mars_test_suite(sas mars_sas)
mars_test_suite(planner mars_planner mars_validate)
mars_test_suite(validate mars_validate)
mars_test_suite(reactive mars_control)
mars_test_suite(cli mars_core)
# `mars run` with the reference executor of examples/executor/ as processes (tests/run).
mars_test_suite(run mars_validate)
if(TARGET mars_net)
  # A broker of the test's own (tests/support/broker.h), for any suite that talks MQTT.
  add_library(mars_test_broker OBJECT support/broker.cpp)
  target_link_libraries(mars_test_broker PUBLIC mars_test_main)
  mars_test_suite(net mars_net mars_test_broker)
  # Real runs of `mars simulate` and `mars agent` processes over a broker (tests/fleet).
  mars_test_suite(fleet mars_net mars_test_broker)
endif()

# A run's events log replayed apart from the simulator, its worlds checked against the
# task's mutex groups (tests/reactive/world_replay.h): bench/failures.py runs it.
add_executable(replay_check tools/replay_check.cpp reactive/world_replay.cpp)
target_link_libraries(replay_check PRIVATE mars_control)
if(MARS_WERROR)
  target_compile_options(replay_check PRIVATE -Werror)
endif()

# The README's examples, run as printed from an installed share/mars/
# (tests/readme/run_examples.sh).
add_test(NAME readme_examples
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme/run_examples.sh ${CMAKE_COMMAND}
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(readme_examples PROPERTIES SKIP_RETURN_CODE 77 LABELS unit TIMEOUT 300)

# Dependencies between folders and between the rooms of reactive/ run one way: every
# include and every link points down (scripts/check_layers.py).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME layers COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py
                             ${PROJECT_SOURCE_DIR})
set_tests_properties(layers PROPERTIES LABELS unit)

# scripts/test.sh's summary of CTest's output counts the skipped tests apart from the passed
# (a recorded CTest output with one test of each outcome).
add_test(NAME ctest_summary
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/ctest_summary.py
                 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/ctest_output.txt)
set_tests_properties(ctest_summary PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "\n3 tests: 1 passed, 1 skipped, 1 failed\n"
  FAIL_REGULAR_EXPRESSION "% tests passed")
