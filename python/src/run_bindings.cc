// Training runs, trained policies and studies for Python: the same library
// calls as `qpole train`, `eval`, `render`, `sweep`, `aggregate` and
// `reproduce`, so the same arguments give the same files, byte for byte.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "bindings.h"
#include "core/error.h"
#include "studies/aggregate.h"
#include "run/run.h"
#include "jobs/job.h"
#include "jobs/policy_job.h"
#include "jobs/reproduce_job.h"
#include "jobs/sweep_job.h"
#include "jobs/train_job.h"
#include "jobs/tune_job.h"

namespace qpole::python {
namespace {
namespace fs = std::filesystem;

// A string as Python writes it (repr), for messages that show a call.
std::string PyRepr(const std::string& s) { return py::repr(py::str(s)).cast<std::string>(); }

py::dict RunTrain(TrainRequest r, bool forward_stderr) {
  r.keep_going = InterruptKeepGoing;
  // Called by the job on RunInterruptible's worker thread: repr needs the GIL.
  r.resume_hint = [](const fs::path& dir) {
    py::gil_scoped_acquire gil;
    return "qpole.train(resume=True, out=" + PyRepr(dir.string()) + ")";
  };
  TrainOutcome o;
  RunInterruptible([&] { o = Train(r, FrontEnd::kPython); }, forward_stderr);
  py::dict d;
  d["dir"] = o.run.dir.string();
  d["episodes"] = o.run.episodes;
  d["total_steps"] = o.run.total_steps;
  d["finished"] = o.run.finished;
  d["wall_seconds"] = o.run.wall_seconds;
  return d;
}

class PyPolicy {
 public:
  PyPolicy(const fs::path& run_dir, bool final)
      : run_(run_dir, final ? PolicyChoice::kFinal : PolicyChoice::kKept),
        policy_(&run_.policy()) {}

  using ObsArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

  static Observation Row(const float* p) { return {p[0], p[1], p[2], p[3]}; }

  // One observation (4,) -> int; a batch (N, 4) -> int64 array (N,).
  py::object Act(ObsArray obs) {
    RequireNoNan(obs);
    if (IsSingle(obs)) return py::int_(policy_->Act(Row(obs.data())));
    const int64_t n = BatchSize(obs);
    py::array_t<int64_t> out(n);
    int64_t* o = out.mutable_data();
    const float* p = obs.data();
    {
      py::gil_scoped_release release;
      for (int64_t i = 0; i < n; ++i) o[i] = policy_->Act(Row(p + 4 * i));
    }
    return out;
  }

  // (4,) -> (num_actions,); (N, 4) -> (N, num_actions), float64.
  py::array_t<double> QValues(ObsArray obs) {
    const int a = policy_->num_actions();
    RequireNoNan(obs);
    if (IsSingle(obs)) {
      py::array_t<double> out(a);
      policy_->QValues(Row(obs.data()), out.mutable_data());
      return out;
    }
    const int64_t n = BatchSize(obs);
    py::array_t<double> out({n, static_cast<int64_t>(a)});
    double* o = out.mutable_data();
    const float* p = obs.data();
    {
      py::gil_scoped_release release;
      for (int64_t i = 0; i < n; ++i) policy_->QValues(Row(p + 4 * i), o + a * i);
    }
    return out;
  }

  // Greedy evaluation as `qpole eval`: the run's eval settings unless given.
  py::dict Evaluate(std::optional<int64_t> episodes, std::optional<int64_t> seed) {
    EvalOutcome o;
    {
      py::gil_scoped_release release;
      o = qpole::Evaluate(run_, EvalRequest{episodes, seed}, FrontEnd::kPython);
    }
    const EvalResult& r = o.result;
    py::dict d;
    d["episodes"] = r.episodes;
    d["seed"] = o.seed;
    d["mean"] = r.mean;
    d["std"] = r.std;
    d["min"] = r.min;
    d["max"] = r.max;
    d["returns"] = r.returns;
    return d;
  }

  // Records greedy episodes as `qpole render` (an animation when `out` is
  // not empty). Returns a list of dicts with states (T+1, 4), actions (T,),
  // returns (T,).
  py::list Record(int episodes, std::optional<int64_t> seed, const std::string& out, int fps) {
    std::vector<RecordedEpisode> eps;
    {
      py::gil_scoped_release release;
      eps = qpole::Record(run_, RecordRequest{episodes, seed, out, fps}, FrontEnd::kPython);
    }
    py::list result;
    for (const RecordedEpisode& ep : eps) {
      py::array_t<double> states({static_cast<int64_t>(ep.states.size()), int64_t{4}});
      std::memcpy(states.mutable_data(), ep.states.data(), ep.states.size() * sizeof(State));
      py::dict d;
      d["states"] = states;
      d["actions"] = py::array_t<int64_t>(py::cast(std::vector<int64_t>(ep.actions.begin(), ep.actions.end())));
      d["returns"] = py::array_t<double>(py::cast(ep.returns));
      d["terminated"] = ep.terminated;
      result.append(d);
    }
    return result;
  }

  RunPolicy run_;
  Policy* policy_;  // run_'s

 private:
  static bool IsSingle(const ObsArray& obs) { return obs.ndim() == 1 && obs.shape(0) == 4; }
  // Every policy refuses NaN, as the tabular one's discretiser does: a
  // network would return an arbitrary action for it.
  static void RequireNoNan(const ObsArray& obs) {
    const float* p = obs.data();
    for (py::ssize_t i = 0; i < obs.size(); ++i) {
      if (std::isnan(p[i])) {
        const py::ssize_t row = i / 4;
        throw Error("observation " + (obs.ndim() == 1 ? std::string() : std::to_string(row) + " ") +
                    "component " + std::to_string(i % 4) + " is NaN: a policy needs a real observation");
      }
    }
  }
  // N of an (N, 4) batch; throws Error naming the shape otherwise.
  static int64_t BatchSize(const ObsArray& obs) {
    if (obs.ndim() != 2 || obs.shape(1) != 4) {
      throw Error("observations have shape " +
                  std::string(py::str(py::object(obs.attr("shape")))) +
                  ", must be (4,) or (N, 4)");
    }
    return obs.shape(0);
  }
};

py::dict SweepResultDict(const SweepResult& r) {
  py::dict d;
  d["selected"] = r.selected;
  d["skipped"] = r.skipped;
  d["trained"] = r.trained;
  d["failed"] = r.failed;
  d["stopped"] = r.stopped;
  d["aggregated"] = r.aggregated;
  d["wall_seconds"] = r.wall_seconds;
  return d;
}

// qpole.train, the config helpers and trained policies.
void BindTrain(py::module_& m) {
  py::class_<TrainRequest>(m, "TrainRequest")
      .def(py::init<>())
      .def_readwrite("config", &TrainRequest::config)
      .def_readwrite("sets", &TrainRequest::sets)
      .def_readwrite("seed", &TrainRequest::seed)
      .def_readwrite("out", &TrainRequest::out)
      .def_readwrite("resume", &TrainRequest::resume)
      .def_readwrite("progress", &TrainRequest::progress);
  m.def("train", &RunTrain, py::arg("request"), py::arg("forward_stderr"));
  m.def("config_keys", [] {
    BoundRunConfig bound;
    return bound.schema().HelpText();
  });
  m.def("resolved_config", [](const std::string& config, const std::vector<std::string>& sets) {
    BoundRunConfig bound;
    bound.Load(config, sets);
    return bound.ResolvedToml();
  });
  py::class_<PyPolicy>(m, "Policy")
      .def(py::init<const fs::path&, bool>(), py::arg("run_dir"), py::arg("final") = false)
      .def("act", &PyPolicy::Act, py::arg("obs"))
      .def("q_values", &PyPolicy::QValues, py::arg("obs"))
      .def("evaluate", &PyPolicy::Evaluate, py::arg("episodes") = py::none(),
           py::arg("seed") = py::none())
      .def("record", &PyPolicy::Record, py::arg("episodes"), py::arg("seed"), py::arg("out"),
           py::arg("fps"))
      .def_property_readonly("num_actions", [](const PyPolicy& p) { return p.policy_->num_actions(); })
      .def_property_readonly("which", [](const PyPolicy& p) { return p.policy_->which(); });
}

// qpole.sweep, qpole.tune and qpole.aggregate.
void BindStudies(py::module_& m) {
  py::class_<SweepRequest>(m, "SweepRequest")
      .def(py::init<>())
      .def_readwrite("study", &SweepRequest::study)
      .def_readwrite("out", &SweepRequest::out)
      .def_readwrite("jobs", &SweepRequest::jobs)
      .def_readwrite("seeds", &SweepRequest::seeds)
      .def_readwrite("quick", &SweepRequest::quick)
      .def_readwrite("index", &SweepRequest::index)
      .def_readwrite("decide", &SweepRequest::decide)
      .def_readwrite("max_seeds", &SweepRequest::max_seeds)
      .def_readwrite("claims", &SweepRequest::claims)
      .def_readwrite("progress", &SweepRequest::progress);
  m.def(
      "sweep",
      [](SweepRequest r, bool forward_stderr) {
        r.keep_going = InterruptKeepGoing;
        SweepOutcome o;
        RunInterruptible([&] { o = Sweep(r, FrontEnd::kPython); }, forward_stderr);
        py::dict d = SweepResultDict(o.sweep);
        if (r.decide) {
          d["seeds"] = o.seeds;
          d["looks_run"] = o.looks_run;
        }
        ThrowIfRunsFailed(o.sweep.failed);
        d["dir"] = o.dir.string();
        return d;
      },
      py::arg("request"), py::arg("forward_stderr"));
  py::class_<TuneRequest>(m, "TuneRequest")
      .def(py::init<>())
      .def_readwrite("space", &TuneRequest::space)
      .def_readwrite("out", &TuneRequest::out)
      .def_readwrite("jobs", &TuneRequest::jobs)
      .def_readwrite("trials", &TuneRequest::trials)
      .def_readwrite("progress", &TuneRequest::progress);
  m.def(
      "tune",
      [](TuneRequest request, bool forward_stderr) {
        request.keep_going = InterruptKeepGoing;
        std::optional<TuneOutcome> o;
        RunInterruptible([&] { o.emplace(Tune(request, FrontEnd::kPython)); }, forward_stderr);
        const TuneResult& r = o->result;
        py::dict d;
        d["dir"] = request.out.string();
        d["stopped"] = r.stopped;
        d["best"] = r.best_id;
        d["runs_trained"] = r.runs_trained;
        d["runs_skipped"] = r.runs_skipped;
        d["failed"] = r.failed;
        d["wall_seconds"] = r.wall_seconds;
        return d;
      },
      py::arg("request"), py::arg("forward_stderr"));
  m.def("aggregate", [](const fs::path& dir) {
    AggregateResult r;
    {
      py::gil_scoped_release release;
      r = AggregateStudy(dir);
    }
    py::dict d;
    d["points"] = r.points;
    d["runs_planned"] = r.runs_planned;
    d["runs_finished"] = r.runs_finished;
    return d;
  });
}

// qpole.reproduce.
void BindReproduce(py::module_& m) {
  py::class_<ReproduceRequest>(m, "ReproduceRequest")
      .def(py::init<>())
      .def_readwrite("out", &ReproduceRequest::out)
      .def_readwrite("studies", &ReproduceRequest::studies)
      .def_readwrite("seeds", &ReproduceRequest::seeds)
      .def_readwrite("jobs", &ReproduceRequest::jobs)
      .def_readwrite("quick", &ReproduceRequest::quick)
      .def_readwrite("only", &ReproduceRequest::only)
      .def_readwrite("claims", &ReproduceRequest::claims)
      .def_readwrite("decide", &ReproduceRequest::decide)
      .def_readwrite("max_seeds", &ReproduceRequest::max_seeds)
      .def_readwrite("report", &ReproduceRequest::report)
      .def_readwrite("command", &ReproduceRequest::command)
      .def_readwrite("progress", &ReproduceRequest::progress);
  m.def(
      "reproduce",
      [](ReproduceRequest r, bool forward_stderr) {
        r.keep_going = InterruptKeepGoing;
        ReproduceOutcome o;
        RunInterruptible([&] { o = Reproduce(r, FrontEnd::kPython); }, forward_stderr);
        ThrowIfRunsFailed(o.run.failed, o.report.has_value());
        py::dict d;
        d["dir"] = o.dir.string();
        d["stopped"] = o.run.stopped;
        d["wall_seconds"] = o.run.wall_seconds;
        d["report"] = o.report ? o.report->html.string() : std::string();
        py::list studies_out;
        for (const StudyOutcome& s : o.run.studies) {
          py::dict sd = SweepResultDict(s.sweep);
          sd["name"] = s.name;
          sd["dir"] = s.dir.string();
          studies_out.append(sd);
        }
        d["studies"] = studies_out;
        return d;
      },
      py::arg("request"), py::arg("forward_stderr"));
}

}  // namespace

void BindRuns(py::module_& m) {
  BindTrain(m);
  BindStudies(m);
  BindReproduce(m);
}

}  // namespace qpole::python
