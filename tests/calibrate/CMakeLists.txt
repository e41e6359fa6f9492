bt_test(calibrate_test SOURCES calibrate_test.cc DEPS bt_calibrate LABEL calibrate)
bt_test(calibrate_cli_test SOURCES calibrate_cli_test.cc DEPS bt_calibrate LABEL calibrate)
add_dependencies(calibrate_cli_test calibrate generate)
