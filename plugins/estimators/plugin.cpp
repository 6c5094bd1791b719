// The estimators plugin library: Jacobian estimators of the paper's Section
// III-A (broyden, least_squares, fixed) and beyond it (rls, sliding_window,
// ensemble).
#include "estimators/broyden_estimator.hpp"
#include "estimators/ensemble_estimator.hpp"
#include "estimators/fixed_estimator.hpp"
#include "estimators/least_squares_estimator.hpp"
#include "estimators/rls_estimator.hpp"
#include "estimators/sliding_window_estimator.hpp"

#include <softservo/plugin.hpp>

using namespace softservo;
using namespace softservo::estimators;

SOFTSERVO_PLUGIN(softservo_estimators,
                 describe<BroydenEstimator>("broyden", "1.1.0",
                                            "online Broyden update of the deformation Jacobian (eq. 9) with filters, a "
                                            "noise-aware dead zone and the Appendix initialisation",
                                            BroydenEstimator::params()),
                 describe<RlsEstimator>("rls", "1.0.0",
                                        "recursive least squares with exponential forgetting and covariance wind-up "
                                        "protection (beyond the paper)",
                                        RlsEstimator::params()),
                 describe<SlidingWindowEstimator>(
                     "sliding_window", "1.0.0", "least squares over the last N informative samples (beyond the paper)",
                     SlidingWindowEstimator::params()),
                 describe<EnsembleEstimator>("ensemble", "1.0.0",
                                             "runs several online estimators and uses the one whose recent prediction "
                                             "error is lowest (beyond the paper)",
                                             EnsembleEstimator::params()),
                 describe<FixedEstimator>("fixed", "1.0.0", "a constant Jacobian from the config",
                                          FixedEstimator::params(), {"static"}),
                 describe<LeastSquaresEstimator>("least_squares", "1.0.0",
                                                 "offline polynomial least squares (eqs. 5-8), Â = ∂(W b̂)/∂x",
                                                 LeastSquaresEstimator::params(), {"needs-data"}))
