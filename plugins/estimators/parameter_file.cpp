#include "estimators/parameter_file.hpp"

#include <softservo/error.hpp>

#include <toml++/toml.h>

#include <fstream>
#include <iomanip>
#include <sstream>

namespace softservo::estimators {

void write_parameter_file(const std::string& path, const PolynomialRegressor& regressor, const FitResult& fit) {
  std::ofstream out(path);
  if (!out) throw Error("cannot write least-squares parameters to '" + path + "'");
  out << "# softservo least-squares parameters b (eqs. 5-8), written by `softservo identify`\n";
  out << "degrees = [";
  const auto& deg = regressor.degrees();
  for (std::size_t i = 0; i < deg.size(); ++i) {
    out << (i ? ", " : "") << "[";
    for (std::size_t j = 0; j < deg[i].size(); ++j) out << (j ? ", " : "") << deg[i][j];
    out << "]";
  }
  out << "]\n";
  out << std::setprecision(17) << "parameters = [";
  for (Eigen::Index k = 0; k < fit.b.size(); ++k) out << (k ? ", " : "") << fit.b(k);
  out << "]\n";
  out << "samples = " << fit.samples << "\n";
  out << "regularised = " << (fit.regularised ? "true" : "false") << "\n";
  if (std::isfinite(fit.condition))
    out << "condition = " << fit.condition << "\n";
  else
    out << "condition = inf\n";
  out << "residual_rms = " << fit.residual_rms << "\n";
  if (!out) throw Error("cannot write least-squares parameters to '" + path + "'");
}

ParameterFile read_parameter_file(const std::string& path) {
  toml::table table;
  try {
    table = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << path << ":" << e.source().begin.line << ":" << e.source().begin.column << ": " << e.description();
    throw Error(os.str());
  }
  ParameterFile file;
  const auto* degrees = table["degrees"].as_array();
  const auto* params = table["parameters"].as_array();
  if (!degrees || !params) throw Error(path + ": needs `degrees` and `parameters` arrays");
  for (const auto& row : *degrees) {
    const auto* r = row.as_array();
    if (!r) throw Error(path + ": `degrees` must be an array of arrays of integers");
    std::vector<int> out_row;
    for (const auto& d : *r) {
      auto v = d.value<std::int64_t>();
      if (!v) throw Error(path + ": `degrees` must hold integers");
      out_row.push_back(static_cast<int>(*v));
    }
    file.degrees.push_back(std::move(out_row));
  }
  file.parameters.resize(static_cast<Eigen::Index>(params->size()));
  for (std::size_t k = 0; k < params->size(); ++k) {
    auto v = (*params)[k].value<double>();
    if (!v || !std::isfinite(*v)) throw Error(path + ": `parameters` must hold finite numbers");
    file.parameters(static_cast<Eigen::Index>(k)) = *v;
  }
  const PolynomialRegressor check(file.degrees);  // validates the shape
  if (file.parameters.size() != check.parameter_count())
    throw Error(path + ": " + std::to_string(file.parameters.size()) + " parameters, but the degrees need " +
                std::to_string(check.parameter_count()));
  return file;
}

}  // namespace softservo::estimators
