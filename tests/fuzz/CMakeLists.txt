# tests/fuzz/ — libFuzzer harnesses (configure with -DTILESHADE_FUZZ=ON; run with scripts/fuzz.sh).
# Every library of the build is compiled with -fsanitize=fuzzer-no-link,address,undefined (set at
# the top level); each harness links the fuzzer's main.
set(TILESHADE_FUZZERS fuzz_gbuffer_exr fuzz_float_exr fuzz_lights_json fuzz_blob fuzz_key)
foreach(name IN LISTS TILESHADE_FUZZERS)
  add_executable(${name} ${name}.cpp)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_gbuffer_exr PRIVATE ts_scene)
target_link_libraries(fuzz_float_exr PRIVATE ts_scene)
target_link_libraries(fuzz_lights_json PRIVATE ts_scene)
target_link_libraries(fuzz_blob PRIVATE ts_permutations)
target_link_libraries(fuzz_key PRIVATE ts_permutations)
add_custom_target(fuzzers DEPENDS ${TILESHADE_FUZZERS})
