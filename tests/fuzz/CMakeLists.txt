# libFuzzer targets (clang only): configured by scripts/fuzz, not part of the normal build.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SYNERGY_FUZZ needs clang (scripts/fuzz sets CXX=clang++)")
endif()

# Each fuzzer links the one core module it exercises (and what that links), so `scripts/fuzz
# bvh` builds util and mocap only.
function(synergy_add_fuzzer name source module)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE synergy_${module})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()

synergy_add_fuzzer(fuzz_bvh fuzz_bvh.cpp mocap)
synergy_add_fuzzer(fuzz_asf_amc fuzz_asf_amc.cpp mocap)
synergy_add_fuzzer(fuzz_model fuzz_model.cpp model)
synergy_add_fuzzer(fuzz_scenario fuzz_scenario.cpp crowd)
target_compile_definitions(fuzz_scenario PRIVATE SYNERGY_RESOURCES_DIR="${CMAKE_SOURCE_DIR}/resources")
