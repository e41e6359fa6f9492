bt_test(fit_test
  SOURCES fpt_test.cc fit_degradation_test.cc
  DEPS bt_fit
  LABEL fit)
