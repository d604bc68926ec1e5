# bench: Google Benchmark suites, one per stage (bench/<stage>_bench.cpp), registered by
# plinth_add_benchmark; `cmake --build build --target bench-run` (or `make bench`) runs them all
# and writes JSON to build/bench-results/.
set(PLINTH_BENCH_RESULTS ${CMAKE_BINARY_DIR}/bench-results)
set(PLINTH_BENCH_TARGETS "")

function(plinth_add_benchmark name)
  add_executable(${name} ${name}.cpp bench_models.cpp bench_main.cpp)
  target_link_libraries(${name} PRIVATE plinth_engine benchmark::benchmark TBB::tbb plinth_warnings)
  target_compile_definitions(${name} PRIVATE PLINTH_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  set(PLINTH_BENCH_TARGETS ${PLINTH_BENCH_TARGETS} ${name} PARENT_SCOPE)
endfunction()

plinth_add_benchmark(model_bench)
plinth_add_benchmark(cluster_bench)
plinth_add_benchmark(place_bench)
plinth_add_benchmark(reach_bench)
plinth_add_benchmark(sweep_bench)
plinth_add_benchmark(heatmap_bench)
target_compile_definitions(reach_bench PRIVATE PLINTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(place_bench PRIVATE embree)
# the peer: CGAL's VSA, in its own translation unit
target_sources(cluster_bench PRIVATE vsa_peer.cpp)
target_link_libraries(cluster_bench PRIVATE CGAL::CGAL)

# the clustering's memory per triangle (a plain program: one fresh heap per run)
add_executable(cluster_memory cluster_memory.cpp)
target_link_libraries(cluster_memory PRIVATE plinth_engine TBB::tbb plinth_warnings)

# the clustering call by call (bench/ab.sh alternates two builds of it, bench/variant.sh builds
# it with another kernel)
add_executable(cluster_calls cluster_calls.cpp bench_models.cpp)
target_link_libraries(cluster_calls PRIVATE plinth_engine TBB::tbb plinth_warnings)
target_compile_definitions(cluster_calls PRIVATE PLINTH_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
# (the generated mug needs no shared data; the sanitizer runs leave these out: they build only
# plinth and its tests)
add_test(NAME ClusterCalls.TimesTheCallsAndHashesTheClusters COMMAND cluster_calls mug_generated 2 4)
set_tests_properties(ClusterCalls.TimesTheCallsAndHashesTheClusters PROPERTIES
  PASS_REGULAR_EXPRESSION
  "mug_generated: 4188 faces, 2 threads, 2 calls kept of 4: median [0-9.]+ ms, mean [0-9.]+ ms, p99 [0-9.]+ ms; [1-9][0-9]* clusters, [0-9]+ merges, [0-9]+ pops, [0-9]+ fits; hash [0-9a-f]+")
add_test(NAME ClusterCalls.NamesAModelItCannotFind COMMAND cluster_calls no_such_model)
set_tests_properties(ClusterCalls.NamesAModelItCannotFind PROPERTIES
  PASS_REGULAR_EXPRESSION "cluster_calls: no_such_model: no such file, nor a model of bench/models.bench")

# how dear a line another core wrote is (the state of the machine the 2-thread figures depend on)
find_package(Threads REQUIRED)
add_executable(core_latency core_latency.cpp)
target_link_libraries(core_latency PRIVATE Threads::Threads plinth_warnings)

# the regression gate's workload (bench/gate.sh runs it under callgrind)
add_executable(plinth_gate gate.cpp)
target_link_libraries(plinth_gate PRIVATE plinth_engine TBB::tbb plinth_warnings)

add_custom_target(bench-run
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PLINTH_BENCH_RESULTS}
  COMMAND $<TARGET_FILE:model_bench> --benchmark_out=${PLINTH_BENCH_RESULTS}/model_bench.json
          --benchmark_out_format=json --benchmark_repetitions=3
          --benchmark_report_aggregates_only=true
  COMMAND $<TARGET_FILE:cluster_bench> --benchmark_out=${PLINTH_BENCH_RESULTS}/cluster_bench.json
          --benchmark_out_format=json --benchmark_repetitions=3
          --benchmark_report_aggregates_only=true
  COMMAND $<TARGET_FILE:place_bench> --benchmark_out=${PLINTH_BENCH_RESULTS}/place_bench.json
          --benchmark_out_format=json --benchmark_repetitions=3
          --benchmark_report_aggregates_only=true
  COMMAND $<TARGET_FILE:reach_bench> --benchmark_out=${PLINTH_BENCH_RESULTS}/reach_bench.json
          --benchmark_out_format=json --benchmark_repetitions=3
          --benchmark_report_aggregates_only=true
  COMMAND $<TARGET_FILE:sweep_bench> --benchmark_out=${PLINTH_BENCH_RESULTS}/sweep_bench.json
          --benchmark_out_format=json
  COMMAND $<TARGET_FILE:heatmap_bench> --benchmark_out=${PLINTH_BENCH_RESULTS}/heatmap_bench.json
          --benchmark_out_format=json
  DEPENDS ${PLINTH_BENCH_TARGETS}
  USES_TERMINAL)
# and their short Markdown table, where Python is there
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_custom_command(TARGET bench-run POST_BUILD
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/summarize.py ${PLINTH_BENCH_RESULTS}
            > ${PLINTH_BENCH_RESULTS}/summary.md
    COMMAND ${CMAKE_COMMAND} -E cat ${PLINTH_BENCH_RESULTS}/summary.md)
endif()
