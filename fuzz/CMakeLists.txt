# libFuzzer targets, one per parser (configure with clang and -DSHOAL_FUZZ=ON).
# Each runs in the test suite for a fixed seed and a capped time/run count
# from a fresh corpus seeded with the project's models.
add_custom_target(shoal_fuzzers)
set(SHOAL_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "shared/ reference folder")

# shoal_fuzzer(NAME SEED_DIRS [LIBRARY ...]): linked to shoal_des and the libraries named.
function(shoal_fuzzer name seeds)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE shoal_des ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(shoal_fuzzers ${name})
  add_test(NAME ${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:${name}> ${seeds})
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 120)
endfunction()

shoal_fuzzer(fuzz_yaml "${PROJECT_SOURCE_DIR}/models/des")
shoal_fuzzer(fuzz_gen "${SHOAL_SHARED_DIR}/reference/des/bench/classic/sf;${SHOAL_SHARED_DIR}/reference/des/libfaudes-examples")
shoal_fuzzer(fuzz_fsm "${CMAKE_CURRENT_SOURCE_DIR}/seeds/fsm")
shoal_fuzzer(fuzz_supremica "${SHOAL_SHARED_DIR}/reference/des/bench/ciolek/TL")
# The scenario reader, references resolved from the built-in copies only.
shoal_fuzzer(fuzz_scenario "${PROJECT_SOURCE_DIR}/scenarios" shoal_scenario)
# The command-line value parsers (numbers in ranges, seeds, integers, lists).
shoal_fuzzer(fuzz_cli_args "${CMAKE_CURRENT_SOURCE_DIR}/seeds/cli_args" shoal_cli_args)
