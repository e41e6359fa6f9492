add_executable(bench_ingest_csv csv_bench.cc)
target_link_libraries(bench_ingest_csv PRIVATE bt_ingest benchmark::benchmark)
target_compile_definitions(bench_ingest_csv PRIVATE BT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
