bt_test(update_test SOURCES residual_test.cc DEPS bt_update LABEL update)

# Undeclared effects in twin data: about 4 min on one core (Release), the most of the update
# label; left out of the ASan/UBSan run, which covers the same code through the threads, job,
# late-life and fleet tests (docs/reliability.md §5).
bt_test(update_hidden_effects_test SOURCES hidden_effects_test.cc DEPS bt_update
        LABEL update TIMEOUT 300 SLOW_SANITIZE)

# Real records (skipped when the data root or a file is missing): late-life XJTU-SY and FEMTO
# snapshots, and the CWRU table (five updates on 10 s records, about 6 min on one core;
# slow_sanitize: left out of the ASan/UBSan run, docs/reliability.md).
bt_test(update_real_data_test SOURCES real_data_test.cc DEPS bt_update LABEL data)
bt_test(update_cwru_test SOURCES cwru_update_test.cc DEPS bt_update
        LABEL slow_sanitize TIMEOUT 1500)

# UpdateJob: each record at its own condition (the CWRU case is skipped without the data).
bt_test(update_job_test SOURCES job_test.cc DEPS bt_update LABEL update)

bt_test(update_cli_test SOURCES cli_test.cc LABEL cli)
if(TARGET update)
  add_dependencies(update_cli_test update)
endif()

# calibrate --close-loop: a calibrated twin-generated run with an undeclared 50 Hz line.
bt_test(update_close_loop_test SOURCES close_loop_test.cc DEPS bt_update LABEL update
        TIMEOUT 300 SLOW_SANITIZE)
if(TARGET calibrate)
  add_dependencies(update_close_loop_test calibrate)
endif()

# The independent impulse-model generator (issue 12) and the undeclared-effect cases on it.
# The cases are DISABLED_ known failures (docs/update.md §5.1); each is one seed, about 7 s of
# CPU in Release (slow_sanitize: left out of the ASan/UBSan run).
bt_test(update_impulse_model_test SOURCES impulse_model_test.cc impulse_model.cc LABEL update)
bt_test(update_independent_effects_test
        SOURCES independent_effects_test.cc impulse_model.cc DEPS bt_update LABEL slow_sanitize)

# UpdateOptions::jobs: the same result, byte for byte, on 1, 2 and 3 threads.
bt_test(update_threads_test SOURCES threads_test.cc DEPS bt_update LABEL update)
