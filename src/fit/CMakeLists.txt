bt_library(fit
  SOURCES fpt.cc fit_degradation.cc internal/initial_guess.cc
  DEPS bt_common Ceres::ceres NLopt::nlopt Eigen3::Eigen)
