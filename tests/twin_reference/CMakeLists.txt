# The twin's CVODE reference integrator: analytic systems (reference_integrator_test.cc), and
# agreement with the fast integrator on the twin itself (twin_agreement_test.cc).
bt_test(twin_reference_test
        SOURCES reference_integrator_test.cc twin_agreement_test.cc
        DEPS bt_twin bt_signal)
