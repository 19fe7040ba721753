// esv._esv: the compiled half of the Python module. It holds no logic of its own: the commands
// run through the same CLI11 app as the esv executable (cli/cli_app.h), and the few values the
// package needs besides their files come from the engine's own functions.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bounds/guarantee.h"
#include "bounds/guarantee_json.h"
#include "cli/cli_app.h"
#include "control/progress_listener.h"
#include "core/delay_profile.h"
#include "core/input_error.h"
#include "io/campaign_file.h"
#include "io/campaign_toml.h"
#include "results/counterexample.h"
#include "sim/loop_spec.h"

namespace py = pybind11;

namespace {

// `esv ARGS...` with the GIL released; `progress(done, total)` is called with the GIL held.
int command(const std::vector<std::string>& args, std::optional<py::function> progress) {
  if (progress) {
    esv::set_progress_listener([cb = *progress](std::int64_t done, std::int64_t total) {
      const py::gil_scoped_acquire gil;
      try {
        cb(done, total);
      } catch (py::error_already_set& e) {
        e.discard_as_unraisable("esv progress callback");
      }
    });
  }
  struct Unset {
    ~Unset() { esv::set_progress_listener({}); }
  } unset;
  const py::gil_scoped_release nogil;
  return esv::cli::run_cli(args);
}

std::string bounds_json(const std::string& path, std::optional<double> epsilon) {
  const esv::CampaignSpec spec = esv::load_campaign(path);
  return esv::to_json(esv::compute_guarantee(spec, epsilon), false).dump();
}

// B_i(t) of the guarantee (NaN where there is none) and ΔD(t) of the case `esv simulate` runs:
// the campaign's nominal case, or the counterexample's.
py::tuple case_curves(const std::string& path, double epsilon, const std::string& replay,
                      py::array_t<double, py::array::c_style | py::array::forcecast> t) {
  const esv::CampaignSpec spec = esv::load_campaign(path);
  const esv::Case c =
      replay.empty() ? esv::nominal_case(spec) : esv::read_counterexample(replay).drawn;
  const esv::Guarantee g = esv::compute_guarantee(spec, epsilon);
  const esv::LoopSpec loop = esv::make_loop_spec(spec, epsilon);
  const Eigen::VectorXd start = (g.U * (c.theta_hat0 - c.theta_star)).cwiseAbs();
  esv::DelayProfile delay(c.delay, loop.rho, loop.dt, spec.source_file);
  const auto times = t.unchecked<1>();
  const py::ssize_t m = times.shape(0);
  py::array_t<double> B({static_cast<py::ssize_t>(loop.n), m});
  py::array_t<double> dD(m);
  auto b = B.mutable_unchecked<2>();
  auto d = dD.mutable_unchecked<1>();
  for (py::ssize_t k = 0; k < m; ++k) {
    for (int i = 0; i < loop.n; ++i) b(i, k) = g.feasible ? g.envelope(i, times(k), start(i)) : NAN;
    d(k) = delay(times(k));
  }
  return py::make_tuple(B, dD);
}

}  // namespace

PYBIND11_MODULE(_esv, m) {
  m.doc() = "esv's engine and commands (use the package esv, not this module)";
  // esv.InputError (defined in the package) carries file, key and reason.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const esv::InputError& e) {
      const py::object cls = py::module_::import("esv").attr("InputError");
      const py::object err = cls(e.file(), e.key(), e.reason());
      PyErr_SetObject(cls.ptr(), err.ptr());
    }
  });
  m.def("command", &command, py::arg("args"), py::arg("progress") = py::none(),
        "Runs `esv ARGS...` in this process; returns its exit status");
  m.def("bounds_json", &bounds_json, py::arg("path"), py::arg("epsilon") = py::none());
  m.def("campaign_toml", [](const std::string& json_text, const std::string& where) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(json_text);
    } catch (const nlohmann::json::exception& e) {
      throw esv::InputError(where, "", std::string("not a campaign table: ") + e.what());
    }
    return esv::campaign_toml_from_json(j, where);
  });
  m.def("case_curves", &case_curves, py::arg("path"), py::arg("epsilon"), py::arg("replay"),
        py::arg("t"));
}
