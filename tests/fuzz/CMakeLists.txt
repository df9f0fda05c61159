# libFuzzer targets, one per reader (-DMARS_FUZZ=ON with clang; the libraries are then built
# with coverage instrumentation and ASan + UBSan). tests/fuzz/run.sh seeds the corpora from
# the shipped files and runs each for a bounded time; .ci/run calls it.
foreach(name pddl sas plan state ts)
  add_executable(fuzz_${name} ${name}_fuzz.cpp)
  target_link_libraries(fuzz_${name} PRIVATE mars_repair mars_validate)
  target_compile_definitions(fuzz_${name} PRIVATE MARS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
