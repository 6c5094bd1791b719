// softservo._softservo: the Python face of libsoftservo-host
// (softservo/host.hpp). The package softservo (__init__.py) wraps it in
// Run, DataFrames and keyword arguments; this file only crosses the
// language boundary: data as dicts, lists and numpy arrays, errors as the
// package's exceptions (softservo/_errors.py), a run with the GIL released.
#include "interruptible_run.hpp"
#include "softservo/host.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

namespace py = pybind11;
using namespace pybind11::literals;

namespace {

// A row-major rows × columns array that owns the vector it views.
py::array_t<double> matrix_of(std::vector<double>&& values, std::size_t columns) {
  auto* owned = new std::vector<double>(std::move(values));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  const auto c = static_cast<py::ssize_t>(columns);
  const auto rows = c == 0 ? py::ssize_t{0} : static_cast<py::ssize_t>(owned->size()) / c;
  return py::array_t<double>({rows, c}, {c * py::ssize_t{sizeof(double)}, py::ssize_t{sizeof(double)}}, owned->data(),
                             free_when_done);
}

py::dict record_dict(softservo::Record&& r) {
  py::list columns;
  for (const auto& c : r.columns)
    columns.append(py::dict("name"_a = c.name, "group"_a = c.group, "i"_a = c.i, "j"_a = c.j, "unit"_a = c.unit,
                            "meaning"_a = c.meaning));
  const std::size_t width = r.columns.size();
  return py::dict("columns"_a = columns, "values"_a = matrix_of(std::move(r.values), width));
}

softservo::Host host_of(const std::vector<std::string>& plugin_paths) {
  return softservo::Host(softservo::HostOptions{plugin_paths});
}

py::dict validate(const std::string& config, const std::vector<std::string>& overrides,
                  const std::vector<std::string>& plugin_paths) {
  softservo::Validation v;
  std::vector<std::string> warnings;
  std::string task;
  {
    py::gil_scoped_release nogil;  // scanning plugins takes a while
    const auto pipeline = host_of(plugin_paths).load(config, overrides);
    v = pipeline.validate();
    warnings = pipeline.warnings();
    task = pipeline.task_name();
  }
  return py::dict("task"_a = task, "m"_a = v.m, "n"_a = v.n, "feature_blocks"_a = v.feature_blocks,
                  "robots"_a = v.robots, "points"_a = v.points, "warnings"_a = warnings);
}

py::dict result_dict(softservo::RunResult&& r) {
  return py::dict("summary_json"_a = r.summary_json, "config_toml"_a = r.config_toml,
                  "stop"_a = softservo::to_string(r.stop), "output_error"_a = r.output_error,
                  "record"_a = record_dict(std::move(r.record)));
}

py::dict run(const std::string& config, const std::vector<std::string>& overrides,
             const std::vector<std::string>& plugin_paths, const std::string& out, bool force,
             const std::string& clock) {
  softservo::RunSettings settings;
  settings.out_dir = out;
  settings.force = force;
  settings.clock = clock == "wall" ? softservo::RunClock::Wall : softservo::RunClock::Virtual;
  std::optional<softservo::Pipeline> pipeline;
  {
    py::gil_scoped_release nogil;
    pipeline.emplace(host_of(plugin_paths).load(config, overrides));
  }
  return result_dict(softservo::python::run_interruptibly(*pipeline, settings));
}

py::tuple listing(const std::vector<std::string>& plugin_paths) {
  std::string json;
  std::vector<std::string> warnings;
  {
    py::gil_scoped_release nogil;
    const auto host = host_of(plugin_paths);
    json = softservo::to_json(host.plugins());
    warnings = host.warnings();
  }
  return py::make_tuple(json, warnings);
}

std::string inspect(const std::string& name, const std::vector<std::string>& plugin_paths) {
  py::gil_scoped_release nogil;
  return softservo::to_json(host_of(plugin_paths).inspect(name));
}

py::dict read_run(const std::string& dir) {
  auto run = softservo::read_run(dir);
  return py::dict("summary_json"_a = run.summary_json, "config_toml"_a = run.config_toml,
                  "record"_a = record_dict(std::move(run.record)));
}

py::list read_study(const std::string& dir) {
  py::list out;
  for (auto& c : softservo::read_study_results(dir)) {
    using T = softservo::TableColumn::Type;
    const char* type = c.type == T::Text ? "text" : c.type == T::Bool ? "bool" : "number";
    py::object values =
        c.type == T::Text
            ? py::object(py::cast(c.texts))
            : py::object(py::array_t<double>(static_cast<py::ssize_t>(c.numbers.size()), c.numbers.data()));
    out.append(py::make_tuple(c.name, type, values));
  }
  return out;
}

// softservo's errors as the package's own exceptions.
void register_errors(py::module_& m) {
  py::module_ errors = py::module_::import("softservo._errors");
  // Held for the interpreter's life (released, never destroyed after it).
  static PyObject* config_error = py::object(errors.attr("ConfigError")).release().ptr();
  static PyObject* plugin_error = py::object(errors.attr("PluginError")).release().ptr();
  static PyObject* error = py::object(errors.attr("Error")).release().ptr();
  m.attr("ConfigError") = py::handle(config_error);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const softservo::PipelineError& e) {
      py::object exc = py::reinterpret_borrow<py::object>(config_error)(e.message(), e.file(), e.line(), e.column());
      PyErr_SetObject(config_error, exc.ptr());
    } catch (const softservo::PluginError& e) {
      PyErr_SetString(plugin_error, e.what());
    } catch (const softservo::Error& e) {
      PyErr_SetString(error, e.what());
    }
  });
}

}  // namespace

PYBIND11_MODULE(_softservo, m) {
  m.doc() = "softservo's host (libsoftservo-host); use the package softservo, not this module";
  register_errors(m);
  m.def("validate", &validate, "config"_a, "overrides"_a, "plugin_paths"_a);
  m.def("run", &run, "config"_a, "overrides"_a, "plugin_paths"_a, "out"_a, "force"_a, "clock"_a);
  m.def("plugins", &listing, "plugin_paths"_a);
  m.def("inspect", &inspect, "name"_a, "plugin_paths"_a);
  m.def("read_run", &read_run, "dir"_a);
  m.def("read_study", &read_study, "dir"_a);
  m.def("program_path", &softservo::program_path);
  m.attr("__version__") = softservo::version();
}
