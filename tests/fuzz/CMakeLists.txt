# fuzzing: the targets' bodies (fuzz_targets.cpp) are a library the regression test links in
# every build; the libFuzzer binaries fuzz_<target> exist in a PLINTH_FUZZ build (make fuzz).
add_library(plinth_fuzz_targets STATIC fuzz_targets.cpp)
target_link_libraries(plinth_fuzz_targets PUBLIC plinth_engine PRIVATE plinth_warnings)
target_compile_definitions(plinth_fuzz_targets PRIVATE
  PLINTH_SWEEPS="${PROJECT_SOURCE_DIR}/datasets/sweeps")

# the seed corpus: plinth_fuzz_seeds DIR
add_executable(plinth_fuzz_seeds fuzz_seeds.cpp)
target_link_libraries(plinth_fuzz_seeds PRIVATE plinth_engine plinth_warnings)
target_compile_definitions(plinth_fuzz_seeds PRIVATE
  PLINTH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../data"
  PLINTH_SWEEPS="${PROJECT_SOURCE_DIR}/datasets/sweeps"
  PLINTH_ROBOTS="${PROJECT_SOURCE_DIR}/datasets/robots")

set(PLINTH_FUZZ_TARGETS load_model read_pcd sweep_spec cache_entry PARENT_SCOPE)
if(PLINTH_FUZZ)
  foreach(target load_model read_pcd sweep_spec cache_entry)
    add_executable(fuzz_${target} fuzz_main.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE PLINTH_FUZZ_TARGET="${target}")
    target_link_libraries(fuzz_${target} PRIVATE plinth_fuzz_targets TBB::tbb)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
