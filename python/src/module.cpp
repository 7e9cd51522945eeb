// The extension module retractbench._core: thin bindings over EnvCore, VecCore and the suite's
// external-policy evaluation. The Python package (python/retractbench/) builds the gymnasium API
// on top. rb::Error (bad input) becomes ValueError; misuse (step before reset) RuntimeError.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <nlohmann/json.hpp>

#include "env_core.h"
#include "retractbench/common/error.h"
#include "retractbench/suite/external_run.h"
#include "retractbench/task/external_policy.h"
#include "vec_core.h"

namespace py = pybind11;
using rb::py::EnvCore;
using rb::py::EnvOptions;
using rb::py::StepOutcome;
using rb::py::VecCore;

namespace {

EnvOptions MakeOptions(const std::string& backend, const std::string& scene,
                       const std::string& parameters, int max_episode_steps, bool measure_exposure) {
  EnvOptions o;
  o.backend = backend;
  o.scene = scene;
  o.parameters = parameters;
  o.max_episode_steps = max_episode_steps;
  o.measure_exposure = measure_exposure;
  return o;
}

py::array_t<double> Observation(const rb::TaskState& s) {
  py::array_t<double> a(12);
  std::memcpy(a.mutable_data(), s.data(), sizeof(double) * 12);
  return a;
}

// The mask "_key" of a key every environment has.
py::array_t<bool> AllTrue(py::ssize_t n) {
  py::array_t<bool> a(n);
  std::fill(a.mutable_data(), a.mutable_data() + n, true);
  return a;
}

// "exposure" only once measured: a NaN placeholder would never equal itself, and gymnasium's
// check_env would find two identical episodes' infos different.
py::dict Info(const StepOutcome& o) {
  py::dict d;
  d["grasped"] = o.grasped;
  d["grasped_now"] = o.grasped_now;
  d["slipped"] = o.slipped;
  d["tear"] = o.tear;
  d["success"] = o.success;
  if (o.exposure) d["exposure"] = *o.exposure;
  d["max_strain"] = o.max_strain;
  d["steps"] = o.steps;
  d["tip_mm"] = py::make_tuple(o.tip_mm[0], o.tip_mm[1], o.tip_mm[2]);
  return d;
}

// What gymnasium's SyncVectorEnv (VectorEnv._add_info) makes of the N infos of Info(): per key
// an array over the environments and a mask "_key" of those that have it; "exposure" only if
// some environment measured it, 0.0 where it did not.
py::dict VecInfo(const std::vector<StepOutcome>& outs) {
  const py::ssize_t n = static_cast<py::ssize_t>(outs.size());
  py::array_t<bool> grasped(n), grasped_now(n), slipped(n), tear(n), success(n), measured(n);
  py::array_t<double> exposure(n), max_strain(n);
  py::array_t<std::int64_t> steps(n);
  py::array_t<double> tip({n, static_cast<py::ssize_t>(3)});
  bool any_measured = false;
  for (py::ssize_t i = 0; i < n; ++i) {
    const StepOutcome& o = outs[i];
    grasped.mutable_at(i) = o.grasped;
    grasped_now.mutable_at(i) = o.grasped_now;
    slipped.mutable_at(i) = o.slipped;
    tear.mutable_at(i) = o.tear;
    success.mutable_at(i) = o.success;
    measured.mutable_at(i) = o.exposure.has_value();
    exposure.mutable_at(i) = o.exposure.value_or(0.0);
    any_measured = any_measured || o.exposure.has_value();
    max_strain.mutable_at(i) = o.max_strain;
    steps.mutable_at(i) = o.steps;
    for (int k = 0; k < 3; ++k) tip.mutable_at(i, k) = o.tip_mm[k];
  }
  py::dict d;
  const auto put = [&](const char* key, const py::object& values) {
    d[key] = values;
    d[(std::string("_") + key).c_str()] = AllTrue(n);
  };
  put("grasped", grasped);
  put("grasped_now", grasped_now);
  put("slipped", slipped);
  put("tear", tear);
  put("success", success);
  if (any_measured) {
    d["exposure"] = exposure;
    d["_exposure"] = measured;
  }
  put("max_strain", max_strain);
  put("steps", steps);
  put("tip_mm", tip);
  return d;
}

py::tuple VecResult(const std::vector<StepOutcome>& outs) {
  const py::ssize_t n = static_cast<py::ssize_t>(outs.size());
  py::array_t<double> obs({n, static_cast<py::ssize_t>(12)});
  py::array_t<double> reward(n);
  py::array_t<bool> terminated(n), truncated(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    std::memcpy(obs.mutable_data(i, 0), outs[i].observation.data(), sizeof(double) * 12);
    reward.mutable_at(i) = outs[i].reward;
    terminated.mutable_at(i) = outs[i].terminated;
    truncated.mutable_at(i) = outs[i].truncated;
  }
  return py::make_tuple(obs, reward, terminated, truncated, VecInfo(outs));
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "retractbench's C++ core (use the retractbench package, not this module)";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const rb::Error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  m.def("backend_names", &rb::BackendNames);

  py::class_<EnvCore>(m, "EnvCore")
      .def(py::init([](const std::string& backend, const std::string& scene, const std::string& parameters,
                       int max_episode_steps, bool measure_exposure) {
             return std::make_unique<EnvCore>(
                 MakeOptions(backend, scene, parameters, max_episode_steps, measure_exposure));
           }),
           py::arg("backend"), py::arg("scene"), py::arg("parameters"), py::arg("max_episode_steps"),
           py::arg("measure_exposure"), py::call_guard<py::gil_scoped_release>())
      .def("reset",
           [](EnvCore& e, std::optional<std::uint64_t> seed, std::optional<std::array<double, 3>> start_mm) {
             std::optional<Eigen::Vector3d> start;
             if (start_mm) start = Eigen::Vector3d((*start_mm)[0], (*start_mm)[1], (*start_mm)[2]) * 1e-3;
             StepOutcome o;
             {
               py::gil_scoped_release release;
               o = e.Reset(seed, start);
             }
             return py::make_tuple(Observation(o.observation), Info(o));
           },
           py::arg("seed"), py::arg("start_mm"))
      .def("step",
           [](EnvCore& e, int a0, int a1, int a2) {
             StepOutcome o;
             {
               py::gil_scoped_release release;
               o = e.Step({a0, a1, a2});
             }
             return py::make_tuple(Observation(o.observation), o.reward, o.terminated, o.truncated, Info(o));
           })
      .def("render",
           [](EnvCore& e) {
             cv::Mat rgb;
             {
               py::gil_scoped_release release;
               rgb = e.RenderRgb();
             }
             py::array_t<std::uint8_t> a({rgb.rows, rgb.cols, 3});
             for (int r = 0; r < rgb.rows; ++r) std::memcpy(a.mutable_data(r, 0, 0), rgb.ptr(r), rgb.cols * 3);
             return a;
           })
      .def("expert_action", &EnvCore::ExpertAction)
      .def("needs_reset", &EnvCore::needs_reset)
      .def("get_state", &EnvCore::GetState)
      .def("set_state", &EnvCore::SetState, py::call_guard<py::gil_scoped_release>())
      .def("observation_bounds", [](EnvCore& e) { return EnvCore::ObservationBounds(e.scene()); })
      .def("max_episode_steps", [](EnvCore& e) { return e.scene().task.max_steps; })
      .def("render_size", [](EnvCore& e) {
        return std::make_pair(e.scene().camera.height, e.scene().camera.width);
      });

  py::class_<VecCore>(m, "VecCore")
      .def(py::init([](const std::string& backend, const std::string& scene, const std::string& parameters,
                       int max_episode_steps, bool measure_exposure, int num_envs, int num_threads) {
             return std::make_unique<VecCore>(
                 MakeOptions(backend, scene, parameters, max_episode_steps, measure_exposure), num_envs,
                 num_threads);
           }),
           py::call_guard<py::gil_scoped_release>())
      .def("size", &VecCore::size)
      .def("threads", &VecCore::threads)
      .def("reset",
           [](VecCore& v, std::optional<std::uint64_t> seed, std::vector<std::array<double, 3>> starts_mm) {
             std::vector<Eigen::Vector3d> starts;
             for (const auto& s : starts_mm) starts.push_back(Eigen::Vector3d(s[0], s[1], s[2]) * 1e-3);
             std::vector<StepOutcome> outs;
             {
               py::gil_scoped_release release;
               v.Reset(seed, starts, &outs);
             }
             py::tuple r = VecResult(outs);
             return py::make_tuple(r[0], r[4]);
           })
      .def("step", [](VecCore& v, py::array_t<std::int64_t, py::array::c_style | py::array::forcecast> actions) {
        std::vector<int> branches(static_cast<size_t>(actions.size()));
        for (py::ssize_t k = 0; k < actions.size(); ++k) branches[k] = static_cast<int>(actions.data()[k]);
        std::vector<StepOutcome> outs;
        std::vector<char> autoreset;
        {
          py::gil_scoped_release release;
          v.Step(branches, &outs, &autoreset);
        }
        py::tuple r = VecResult(outs);
        py::array_t<bool> reset(static_cast<py::ssize_t>(autoreset.size()));
        for (size_t i = 0; i < autoreset.size(); ++i) reset.mutable_at(i) = autoreset[i] != 0;
        py::dict info = r[4];
        info["autoreset"] = reset;
        info["_autoreset"] = AllTrue(reset.size());
        return r;
      });

  // evaluate(): the suite's grid evaluation of a Python callable, written as an external run.
  m.def("evaluate",
        [](const std::function<std::vector<double>(py::array_t<double>)>& policy, const std::string& out,
           const std::string& name, const std::string& backend, const std::string& grid, int episode_steps,
           std::uint64_t seed, long long train_steps, const std::string& scene, const std::string& details) {
          rb::ExternalRunOptions o;
          o.out = out;
          o.name = name;
          o.backend = backend;
          o.grid = grid;
          o.episode_steps = episode_steps;
          o.seed = seed;
          o.train_steps = train_steps;
          o.scene = scene;
          o.details = nlohmann::json::parse(details);
          std::string why;
          if (!o.IsValid(&why)) throw rb::Error(why);
          rb::CallbackPolicy p([&](const rb::TaskState& s) { return policy(Observation(s)); });
          const rb::GridEvaluation e = rb::EvaluateExternalPolicy(p, o);
          return rb::WriteExternalRun(o, e).dump();
        });
}
