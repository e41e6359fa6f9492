bt_test(identify_test SOURCES identify_test.cc DEPS bt_identify LABEL identify)
