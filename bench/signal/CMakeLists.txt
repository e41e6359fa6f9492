add_executable(signal_bench envelope_bench.cc)
target_link_libraries(signal_bench PRIVATE bt_signal benchmark::benchmark)

# Not a benchmark: regenerates the CWRU diagnosis table of docs/signal.md.
add_executable(signal_cwru_table cwru_table.cc)
target_link_libraries(signal_cwru_table PRIVATE bt_signal bt_ingest)
