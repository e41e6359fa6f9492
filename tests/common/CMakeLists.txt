bt_test(common_test SOURCES common_test.cc DEPS bt_common LABEL common)
