# SPDX-License-Identifier: MIT
# Regression: small cases whose summary.json and time series are stored here and compared with
# a tolerance. Regenerate (with the reason) by tests/regression/regenerate.sh "why".
ratchet_add_tests(regression_tests LABEL regression DEALII LIBS ratchet_jobs
  SOURCES test_regression.cc)
