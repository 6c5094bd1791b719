// The controllers plugin library: the paper's velocity laws and baselines.
#include "controllers/hirai_wada_controller.hpp"
#include "controllers/ibvs_controller.hpp"
#include "controllers/passivity_controllers.hpp"

#include <softservo/plugin.hpp>

using namespace softservo;
using namespace softservo::controllers;

SOFTSERVO_PLUGIN(
    softservo_controllers,
    describe<PassivityController>("passivity", "1.0.0", "energy-shaping dynamic-state feedback u = Â⁻¹p (eqs. 10-11)",
                                  PassivityController::params(), {"passive"}),
    describe<RobustPassivityController>("robust_passivity", "1.0.0",
                                        "robust passivity-based law u = Â⁻¹(p − c∂U/∂η), ISS (eq. 17)",
                                        RobustPassivityController::params(), {"passive"}),
    describe<IbvsController>("ibvs", "1.0.0", "classic static visual servoing u = −λÂ⁻¹Δη (Remark 4 baseline)",
                             IbvsController::params(), {"passive"}),
    describe<HiraiWadaController>("hirai_wada", "1.0.0",
                                  "model-based iterative baseline [9]: lattice-model Jacobian, fixed camera, "
                                  "no estimation (Fig. 10)",
                                  HiraiWadaController::params(), {"model-based"}))
