# Twin cost benchmarks (bench/twin/RESULTS.md). Run everything with bench/twin/run.sh.
add_executable(twin_bench twin_bench.cc)
target_link_libraries(twin_bench PRIVATE bt_twin benchmark::benchmark)
