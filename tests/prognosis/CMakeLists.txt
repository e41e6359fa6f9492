bt_test(prognosis_test SOURCES prognosis_test.cc DEPS bt_prognosis LABEL prognosis)
bt_test(prognosis_cli_test SOURCES prognosis_cli_test.cc DEPS bt_prognosis LABEL prognosis)
add_dependencies(prognosis_cli_test predict calibrate)
