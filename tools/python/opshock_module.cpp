// _opshock: the compiled half of the Python package `opshock` (tools/python/opshock/), a thin
// binding over the functions `opshock` itself runs (tools/: run_case, solve_fly, the subcommands
// of command_line.hpp). The package's Python half turns these into Case, run, fly, sweep, ...
// (docs/python.md). Computations run with the GIL released; the callbacks into Python take it.

#include "core/config.hpp"
#include "core/config_error.hpp"
#include "core/config_schema.hpp"
#include "solvers/analysis/case_setup.hpp"
#include "tools/heap_reuse.hpp"
#include "solvers/memory_limit.hpp"
#include "tools/cli_options.hpp"
#include "tools/command_line.hpp"
#include "tools/fly_case.hpp"
#include "tools/run_case.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace py = pybind11;

namespace opshock::python {

namespace {

// A 1-D or 2-D array of doubles owning `values` (moved, not copied).
py::array_t<double> owning_array(std::vector<double>&& values, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<double>(std::move(values));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  std::vector<py::ssize_t> strides(shape.size(), static_cast<py::ssize_t>(sizeof(double)));
  for (std::size_t k = shape.size(); k-- > 1;) strides[k - 1] = strides[k] * shape[k];
  return py::array_t<double>(shape, strides, owned->data(), owner);
}

py::array_t<double> owning_array(std::vector<double>&& values) {
  const auto n = static_cast<py::ssize_t>(values.size());
  return owning_array(std::move(values), {n});
}

// The configuration of a case: the file at `path` (empty: the default case) or `text` (named
// `source_name` in messages), then `overrides` ("section.key=value", as --set), validated and
// checked as every subcommand checks its case (config_from_options).
Config load_case(const std::optional<std::string>& path, const std::optional<std::string>& text,
                 const std::string& source_name, const std::vector<std::string>& overrides) {
  Config config = text ? load_config_from_text(*text, source_name, overrides)
                       : load_config(path ? std::optional<std::filesystem::path>(*path)
                                          : std::nullopt,
                                     overrides);
  cli::check_case_inputs(config);
  return config;
}

// One computation at a time in this process (run, fly and the subcommands): two shock runs in
// two threads at once have given a history that differs from the same run alone (one thread of
// two, in one of three trials), so the libraries underneath are not all safe to use
// concurrently. Other Python threads still run meanwhile (the GIL is released while waiting
// and computing). A computation started from a callback of another (which would wait for
// itself) is refused.
class OneComputation {
 public:
  OneComputation() {
    if (inside_) throw std::logic_error("an opshock computation cannot start inside another's "
                                        "callback");
    mutex().lock();
    inside_ = true;
  }
  ~OneComputation() {
    inside_ = false;
    mutex().unlock();
  }
  OneComputation(const OneComputation&) = delete;
  OneComputation& operator=(const OneComputation&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static inline thread_local bool inside_ = false;
};

// An exception raised in a callback into Python, kept (with the GIL) until the computation
// returns, and the callbacks' Python objects; destroyed with the GIL held.
struct PendingPython {
  py::object exception;  // None until a callback raised
  bool raised() const { return !exception.is_none(); }
  void keep(py::error_already_set& error) {
    error.restore();
    PyObject *type = nullptr, *value = nullptr, *traceback = nullptr;
    PyErr_Fetch(&type, &value, &traceback);
    PyErr_NormalizeException(&type, &value, &traceback);
    if (traceback != nullptr) PyException_SetTraceback(value, traceback);
    Py_XDECREF(type);
    Py_XDECREF(traceback);
    exception = py::reinterpret_steal<py::object>(value);
  }
};

// How long a run without a progress callback goes without looking for a signal (Ctrl-C).
constexpr std::chrono::milliseconds kSignalCheckInterval{20};

// The run of `config` (run_case): with `out`, into that results folder as `opshock run --out`;
// `progress(time_s, end_time_s, step_s, wall_time_s)` after each accepted step. A signal handler
// of Python that raises (KeyboardInterrupt on SIGINT) or a progress callback that raises stops
// the run after the step in which it is seen; the exception is then returned as "exception"
// with the result up to there.
py::dict run(const Config& config, const std::optional<std::string>& out, py::object progress) {
  cli::check_grid_memory(config);
  PendingPython pending{py::none()};
  cli::RunCaseControls controls;
  if (!progress.is_none())
    controls.progress = [&](const ShockRunProgress& p) {
      py::gil_scoped_acquire gil;
      if (pending.raised()) return;
      try {
        progress(p.time_s, p.end_time_s, p.step_s, p.wall_time_s);
      } catch (py::error_already_set& error) {
        pending.keep(error);
      }
    };
  // Python's signal handlers run when the GIL is taken to check them: after every step when a
  // progress callback takes it anyway, else at most every kSignalCheckInterval, so a busy Python
  // thread (which keeps the GIL for its switch interval, 5 ms) does not hold up every step.
  const bool every_step = !progress.is_none();
  auto last_check = std::chrono::steady_clock::now();
  controls.stop = [&, every_step] {
    const auto now = std::chrono::steady_clock::now();
    if (!every_step && now - last_check < kSignalCheckInterval) return false;
    last_check = now;
    py::gil_scoped_acquire gil;
    if (!pending.raised() && PyErr_CheckSignals() != 0) {
      py::error_already_set error;
      pending.keep(error);
    }
    return pending.raised();
  };
  controls.stop_cause = [&] {
    py::gil_scoped_acquire gil;
    return std::string(py::str(pending.exception.get_type().attr("__name__")));
  };
  std::optional<cli::RunOptions> files;
  if (out) {
    files.emplace();
    files->out_dir = *out;
    files->quiet = true;
  }
  cli::RunCaseResult result;
  {
    py::gil_scoped_release released;
    const OneComputation one;
    result = cli::run_case(config, files, controls);
  }
  const ShockRunResult& r = result.run;
  const std::vector<std::string> columns = cli::history_columns(
      config.slider.points_of_interest_m.size(), config.suspension.limiters);
  // One (columns, rows) array: each column's values contiguous, the row of history.csv.
  const std::size_t rows = r.history.size();
  std::vector<double> values(columns.size() * rows);
  for (std::size_t row = 0; row < rows; ++row) {
    const std::vector<double> v = cli::history_values(r.history[row]);
    for (std::size_t c = 0; c < columns.size(); ++c) values[c * rows + row] = v[c];
  }
  py::dict d;
  d["columns"] = columns;
  d["history"] = owning_array(std::move(values), {static_cast<py::ssize_t>(columns.size()),
                                                  static_cast<py::ssize_t>(rows)});
  d["summary_json"] = cli::summary_json(r, {}).dump();
  d["completed"] = r.completed;
  d["interrupted"] = r.interrupted;
  d["message"] = r.message;
  d["folder"] = result.folder.empty() ? py::object(py::none()) : py::str(result.folder.string());
  d["exception"] = pending.exception;
  return d;
}

// The steady air bearing of `config` (solve_fly): steady.json's dictionary (as JSON text), and
// the fields on the grid's cells as (ny, nx) arrays with the cell centres and faces.
py::dict fly(const Config& config, const cli::FlyAttitude& attitude) {
  cli::check_fly_attitude(attitude);
  cli::check_grid_memory(config);
  py::dict d;
  std::optional<SteadySolution> solution;
  std::optional<AirBearingCase> air_bearing;
  std::vector<double> pressure, gauge, gap, depth;
  {
    py::gil_scoped_release released;
    const OneComputation one;
    air_bearing.emplace(air_bearing_params(config));
    const HeadDiskContact contact(contact_params(config), air_bearing->reynolds);
    try {
      solution = cli::solve_fly(config, *air_bearing, contact, attitude);
    } catch (const MemoryLimitExceeded& refusal) {
      cli::throw_grid_too_large(config, refusal);
    }
    const ReynoldsModel& reynolds = air_bearing->reynolds;
    const TensorGrid& g = reynolds.grid();
    const double pa = reynolds.air().ambient_pressure_Pa;
    const Eigen::VectorXd gaps = reynolds.cell_gaps_m(solution->attitude);
    const std::vector<double> depths = reynolds.slider().cell_depths_m(g);
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const int c = g.index(i, j);
        pressure.push_back(solution->pressure[c] * pa);
        gauge.push_back(solution->pressure[c] * pa - pa);
        gap.push_back(gaps[c]);
        depth.push_back(depths[static_cast<std::size_t>(c)]);
      }
  }
  const SteadySolution& s = *solution;
  const TensorGrid& g = air_bearing->reynolds.grid();
  const std::vector<py::ssize_t> shape{g.ny(), g.nx()};
  d["steady_json"] =
      cli::steady_json(s, air_bearing->reynolds, attitude.fixed.empty()).dump();
  d["x_m"] = owning_array(std::vector<double>(g.x.centers.begin(), g.x.centers.end()));
  d["y_m"] = owning_array(std::vector<double>(g.y.centers.begin(), g.y.centers.end()));
  d["x_faces_m"] = owning_array(std::vector<double>(g.x.faces.begin(), g.x.faces.end()));
  d["y_faces_m"] = owning_array(std::vector<double>(g.y.faces.begin(), g.y.faces.end()));
  d["pressure_Pa"] = owning_array(std::move(pressure), shape);
  d["gauge_pressure_Pa"] = owning_array(std::move(gauge), shape);
  d["gap_m"] = owning_array(std::move(gap), shape);
  d["recess_depth_m"] = owning_array(std::move(depth), shape);
  std::vector<double> k, kc;
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) {
      k.push_back(s.stiffness(row, col));
      kc.push_back(s.contact_stiffness(row, col));
    }
  d["stiffness"] = owning_array(std::move(k), {3, 3});
  d["contact_stiffness"] = owning_array(std::move(kc), {3, 3});
  d["attitude"] = py::dict(py::arg("z_m") = s.attitude.z_m,
                           py::arg("pitch_rad") = s.attitude.pitch_rad,
                           py::arg("roll_rad") = s.attitude.roll_rad,
                           py::arg("nominal_fly_height_m") = s.nominal_fly_height_m);
  d["converged"] = s.converged;
  d["message"] = s.message;
  return d;
}

// One subcommand of `opshock` run in this process, as the command line `args` (without the
// program's name) asks: its exit status and what it wrote to std::cerr (captured, not shown).
// Bad input throws ConfigError, a failure std::exception, as the subcommands do. One at a time
// (OneComputation): the stop signals and std::cerr are the process's too.
py::tuple command(const std::vector<std::string>& args) {
  int status = 0;
  std::ostringstream errors;
  {
    py::gil_scoped_release released;
    const OneComputation one;
    CLI::App app{"opshock"};
    const std::vector<cli::Command> commands = cli::add_commands(app);
    std::vector<std::string> reversed(args.rbegin(), args.rend());
    try {
      app.parse(reversed);
    } catch (const CLI::ParseError& error) {
      throw ConfigError({error.what()});
    }
    const cli::Command* chosen = cli::parsed_command(commands);
    if (chosen == nullptr) throw ConfigError({"no subcommand"});
    std::streambuf* const shown = std::cerr.rdbuf(errors.rdbuf());
    try {
      status = chosen->run();
    } catch (...) {
      std::cerr.rdbuf(shown);
      throw;
    }
    std::cerr.rdbuf(shown);
  }
  return py::make_tuple(status, errors.str());
}

}  // namespace

}  // namespace opshock::python

PYBIND11_MODULE(_opshock, m) {
  using namespace opshock;
  m.doc() = "The compiled part of the opshock package; use `import opshock`.";
  // As `opshock` does: freed factorizations stay in the heap for the next one.
  (void)keep_freed_heap_memory();

  static py::exception<ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  static py::exception<std::runtime_error> computation_error(m, "ComputationError",
                                                             PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const ConfigError& error) {
      py::object e = py::handle(config_error.ptr())(py::str(error.what()));
      e.attr("problems") = py::cast(error.problems());
      PyErr_SetObject(config_error.ptr(), e.ptr());
    } catch (const py::error_already_set&) {
      throw;
    } catch (const py::builtin_exception&) {
      throw;
    } catch (const std::exception& error) {
      PyErr_SetString(computation_error.ptr(), error.what());
    }
  });

  py::class_<Config>(m, "Config", "A validated configuration (opshock::Config).")
      .def("to_toml", &config_to_toml, "The configuration as a commented TOML file.")
      .def("__eq__", [](const Config& a, const Config& b) { return a == b; });

  m.def("load_case", &python::load_case, py::arg("path"), py::arg("text"), py::arg("source_name"),
        py::arg("overrides"),
        "The configuration of a file (or None: the default case) or of TOML text, with "
        "'section.key=value' overrides as --set, validated.");
  m.def("key_names", [] {
    std::vector<std::string> names;
    for (const KeySpec& spec : config_keys()) names.push_back(spec.name());
    return names;
  }, "Every configuration key, 'section.key', in print order.");
  m.def("key_allowed", [](const std::string& name) -> std::optional<std::string> {
    const auto dot = name.find('.');
    if (dot == std::string::npos) return std::nullopt;
    const KeySpec* spec = find_config_key(name.substr(0, dot), name.substr(dot + 1));
    if (spec == nullptr) return std::nullopt;
    return spec->allowed();
  }, py::arg("name"), "What a key allows, in words; None for no such key.");
  m.def("key_doc", [](const std::string& name) -> std::optional<std::string> {
    const auto dot = name.find('.');
    if (dot == std::string::npos) return std::nullopt;
    const KeySpec* spec = find_config_key(name.substr(0, dot), name.substr(dot + 1));
    if (spec == nullptr) return std::nullopt;
    return std::string(spec->doc);
  }, py::arg("name"), "A key's one-line documentation (with its unit); None for no such key.");
  m.def("with_shock_level", &cli::with_shock_level, py::arg("config"), py::arg("shock_g"),
        "The configuration with shock.amplitude_G set (--shock-g of opshock run).");
  m.def("run", &python::run, py::arg("config"), py::arg("out"), py::arg("progress"),
        "The shock run of a configuration (opshock run).");
  m.def("fly", [](const Config& config, std::vector<double> fixed, std::vector<double> start) {
    cli::FlyAttitude attitude;
    attitude.fixed = std::move(fixed);
    attitude.start = std::move(start);
    return python::fly(config, attitude);
  }, py::arg("config"), py::arg("fixed"), py::arg("start"),
        "The steady air bearing (opshock fly).");
  m.attr("executable") = OPSHOCK_EXECUTABLE_PATH;
  m.attr("version") = OPSHOCK_VERSION;
  m.def("command", &python::command, py::arg("args"),
        "Runs one subcommand of opshock in this process: (exit status, its standard error).");
}
