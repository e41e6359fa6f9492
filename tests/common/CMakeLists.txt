bt_test(common_test SOURCES common_test.cc DEPS bt_common LABEL common)
bt_test(common_parallel_test SOURCES parallel_test.cc DEPS bt_common LABEL common)
bt_test(common_robust_stats_test SOURCES robust_stats_test.cc DEPS bt_common LABEL common)
