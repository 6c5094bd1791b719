# Cost of one control cycle of the paper's methods (features + Broyden +
# robust passivity law) for m = 2, 3, 4, 6, 8, with the law's fast
# path and forced to its SVD. Printed, never asserted.
softservo_add_bench(bench_methods_cycle SOURCES bench_cycle.cpp
  LIBRARIES features_impl estimators_impl controllers_impl)
