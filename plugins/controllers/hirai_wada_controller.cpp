#include "controllers/hirai_wada_controller.hpp"

#include "controllers/lattice_model.hpp"
#include "controllers/law_params.hpp"
#include "controllers/static_law.hpp"

#include <algorithm>
#include <cmath>

namespace softservo::controllers {

namespace {

struct HiraiWadaSettings {
  double gain;
  Ints cells;
  double spring_constant;
  double spacing;
  std::vector<int> fixed_nodes;
  std::vector<int> grasped_nodes;
  std::vector<int> positioned_nodes;
  double camera_scale;
  double camera_roll_deg;
  bool camera_flip_v;
  LawLimits limits;

  static const SettingsSpec<HiraiWadaSettings>& spec() {
    using S = HiraiWadaSettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.field("gain", &S::gain).def(1.0).above(0.0).unit("1/s").doc("λ of the iterative law u = −λ J⁻¹ Δη");
      s.field("cells", &S::cells)
          .def(Ints{2, 2})
          .size(2)
          .range(1, 20)
          .doc(
              "lattice size in cells (columns, rows); nodes are numbered row by row from the "
              "bottom-left, (cells[0]+1)·(cells[1]+1) of them");
      s.field("spring_constant", &S::spring_constant)
          .def(0.5)
          .above(0.0)
          .doc("stiffness of every lattice spring (edges and diagonals); the paper's comparison uses 0.5");
      s.field("spacing", &S::spacing).def(0.01).above(0.0).unit("x unit").doc("lattice cell size, in the units of x");
      s.field("fixed_nodes", &S::fixed_nodes)
          .def(Ints{0, 1, 2})
          .at_least(0)
          .doc("clamped lattice nodes (default: the bottom row of the 2×2 lattice)");
      s.field("grasped_nodes", &S::grasped_nodes)
          .def(Ints{7})
          .at_least(0)
          .doc("nodes moved by the robot; x stacks their (x, y) displacements (default: top middle)");
      s.field("positioned_nodes", &S::positioned_nodes)
          .def(Ints{4})
          .at_least(0)
          .doc("nodes whose image points form η (point features, in this order; default: the centre)");
      s.field("camera_scale", &S::camera_scale)
          .def(2000.0)
          .above(0.0)
          .unit("px / x unit")
          .doc("fixed camera model: image scale");
      s.field("camera_roll_deg", &S::camera_roll_deg)
          .def(0.0)
          .range(-180.0, 180.0)
          .unit("deg")
          .doc(
              "fixed camera model: rotation of the image about the optical axis as the model "
              "believes it (0 = calibrated for an unrolled camera)");
      s.field("camera_flip_v", &S::camera_flip_v)
          .def(false)
          .doc(
              "fixed camera model: true when image v grows opposite to the model's y (camera "
              "looking at the plane from the other side)");
      s.include(&S::limits, LawLimits::spec());
      return s;
    }();
    return spec;
  }
};

}  // namespace

std::vector<ParamSpec> HiraiWadaController::params() { return HiraiWadaSettings::spec().params(); }

HiraiWadaController::HiraiWadaController(const Context& ctx) {
  const auto c = ctx.params.as<HiraiWadaSettings>();
  gain_ = c.gain;
  const int m = ctx.task_dim, n = ctx.robot_coordinates();
  limit_ = VelocityLimit(c.limits.max_velocity.expand(std::max(n, 0), "max_velocity"));
  if (m <= 0 || n <= 0 || n > m) throw ConfigError("gain", "hirai_wada needs 0 < n ≤ m");
  solver_ = RobustSolver(m, n, c.limits.max_condition);
  effort_ = Vector::Zero(m);
  LatticeSpec spec;
  spec.columns = static_cast<int>(c.cells.at(0)) + 1;
  spec.rows = static_cast<int>(c.cells.at(1)) + 1;
  spec.spacing = c.spacing;
  spec.edge_stiffness = spec.diagonal_stiffness = c.spring_constant;
  spec.fixed = c.fixed_nodes;
  spec.grasped = c.grasped_nodes;
  spec.positioned = c.positioned_nodes;
  // The model maps the grasped nodes' motion (the robots' n coordinates) to
  // the positioned nodes' (the m values of η): 2P × 2G, m ≥ n.
  if (2 * static_cast<int>(spec.grasped.size()) != n)
    throw ConfigError("grasped_nodes", "hirai_wada: 2 × grasped_nodes must equal the robots' n = " + std::to_string(n));
  if (2 * static_cast<int>(spec.positioned.size()) != m)
    throw ConfigError("positioned_nodes", "hirai_wada: 2 × positioned_nodes must equal m = " + std::to_string(m));
  Matrix object;
  try {
    object = LatticeModel(spec).jacobian();
  } catch (const ConfigError&) {
    throw;
  } catch (const Error& e) {
    throw ConfigError("cells", std::string("hirai_wada: ") + e.what());
  }

  const double roll = c.camera_roll_deg * M_PI / 180.0;
  Eigen::Matrix2d S;
  S << std::cos(roll), -std::sin(roll), std::sin(roll), std::cos(roll);
  if (c.camera_flip_v) S.col(1) *= -1.0;
  S *= c.camera_scale;
  jacobian_.resize(m, n);
  for (int i = 0; i < m / 2; ++i) jacobian_.block(2 * i, 0, 2, n) = S * object.block(2 * i, 0, 2, n);
  if (condition_number(jacobian_) > c.limits.max_condition)
    throw ConfigError("positioned_nodes",
                      "hirai_wada: the model Jacobian is (nearly) singular for these nodes: the grasped "
                      "nodes cannot move the positioned ones independently");
}

void HiraiWadaController::reset(int m) {
  if (m != jacobian_.rows())
    throw Error("hirai_wada configured for m = " + std::to_string(jacobian_.rows()) +
                ", reset with m = " + std::to_string(m));
  effort_.setZero();
}

void HiraiWadaController::update(const ControlInput& in, ControlOutput& out) {
  // The model's Jacobian, never the estimator's: this baseline does not adapt.
  static_law_update(gain_, jacobian_, in, out, solver_, effort_, limit_);
}

}  // namespace softservo::controllers
