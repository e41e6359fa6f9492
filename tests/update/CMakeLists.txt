bt_test(update_test SOURCES residual_test.cc DEPS bt_update LABELS update)

# Undeclared effects in twin data: about a minute on one core.
bt_test(update_hidden_effects_test SOURCES hidden_effects_test.cc DEPS bt_update
        LABELS "update;slow")

# Real CWRU, XJTU-SY and FEMTO records (skipped when the data root or a file is missing).
bt_test(update_real_data_test SOURCES real_data_test.cc DEPS bt_update LABELS "update;data;slow")

bt_test(update_cli_test SOURCES cli_test.cc LABELS "update;cli")
if(TARGET update)
  add_dependencies(update_cli_test update)
endif()
