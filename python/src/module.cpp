// gecco_bench._core: the library as a Python extension. Every rule (overrides, trial keys, the
// episode, terminations, the runner, results files, summaries, the gate) is the library's; this
// file converts between Python and the library's types and holds the GIL only while it must.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "gecco/core/error.hpp"
#include "gecco/core/fs_query.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/eval/contract.hpp"
#include "gecco/eval/episode.hpp"
#include "gecco/eval/flat_walk.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/results_writer.hpp"
#include "gecco/eval/run_header.hpp"
#include "gecco/eval/run_record.hpp"
#include "gecco/eval/runner.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/eval/trace.hpp"
#include "gecco/policy/check.hpp"
#include "gecco/policy/onnx_policy.hpp"
#include "gecco/policy/policy.hpp"
#include "gecco/report/compare.hpp"
#include "gecco/report/report.hpp"
#include "gecco/report/summary.hpp"
#include "gecco/robot/config.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;
using namespace gecco;

namespace {

// ---------------------------------------------------------------------------------------------
// A Python callable as the policy module's Policy.

/// The callable, shared by every clone (one per worker thread). Python references change only
/// with the GIL held, so the last owner, wherever it dies, takes the GIL to drop it.
struct Callable {
  py::object fn;
  std::string repr;
  ~Callable() {
    if (!Py_IsInitialized()) return;
    py::gil_scoped_acquire gil;
    fn = py::object();
  }
};

/// What went wrong with a run's Python policies, by policy name (first failure each). Once a policy
/// failed, its every later call answers NaN without calling Python: its remaining trials end as
/// invalid_action, as a network's NaN does, and the other policies go on.
struct Failures {
  std::mutex mutex;
  std::map<std::string, std::string> messages;
  std::atomic<bool> interrupted{false};  // KeyboardInterrupt inside the callable: stop the run
  void add(const std::string& policy, const std::string& message) {
    std::lock_guard<std::mutex> lock(mutex);
    messages.emplace(policy, message);
  }
};

class PythonPolicy final : public policy::Policy {
 public:
  PythonPolicy(std::shared_ptr<Callable> fn, std::shared_ptr<Failures> failures, std::shared_ptr<std::atomic<bool>> failed,
               std::string name, int n_obs, int n_act)
      : fn_(std::move(fn)), failures_(std::move(failures)), failed_(std::move(failed)), name_(std::move(name)),
        n_(n_obs), m_(n_act) {}

  int inputSize() const override { return n_; }
  int outputSize() const override { return m_; }
  int maxBatch() const override { return std::numeric_limits<int>::max(); }
  std::unique_ptr<policy::Policy> clone() const override { return std::make_unique<PythonPolicy>(*this); }
  std::string describe() const override { return "python callable " + fn_->repr; }

  void act(const MatX& obs, MatX& actions) override {
    const Eigen::Index rows = obs.rows();
    actions.setConstant(rows, m_, std::numeric_limits<double>::quiet_NaN());
    if (failed_->load() || (failures_ && failures_->interrupted.load())) return;
    // float32, row-major, converted outside the GIL: the array the callable sees.
    in_.resize(static_cast<std::size_t>(rows * n_));
    for (Eigen::Index i = 0; i < rows; ++i)
      for (int j = 0; j < n_; ++j) in_[static_cast<std::size_t>(i * n_ + j)] = static_cast<float>(obs(i, j));
    out_.assign(static_cast<std::size_t>(rows * m_), 0.0);
    std::string problem;
    {
      py::gil_scoped_acquire gil;
      try {
        py::array_t<float> a({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(n_)});
        std::memcpy(a.mutable_data(), in_.data(), in_.size() * sizeof(float));
        py::object r = fn_->fn(a);
        problem = readActions(r, rows);
      } catch (py::error_already_set& e) {
        if (e.matches(PyExc_KeyboardInterrupt)) {
          if (failures_) failures_->interrupted = true;
          return;
        }
        problem = std::string("act raised ") + e.what();
      }
    }
    if (!problem.empty()) {
      failed_->store(true);
      if (failures_) failures_->add(name_, "policy '" + name_ + "': " + problem);
      return;
    }
    for (Eigen::Index i = 0; i < rows; ++i)
      for (int j = 0; j < m_; ++j) actions(i, j) = out_[static_cast<std::size_t>(i * m_ + j)];
  }

 private:
  // With the GIL held: out_ from the callable's answer, or why it is not one.
  std::string readActions(const py::object& r, Eigen::Index rows) {
    py::array arr;
    try {
      arr = py::array::ensure(r);
    } catch (py::error_already_set&) {
    }
    if (!arr) return "act returned " + std::string(py::str(py::type::of(r).attr("__name__"))) +
                     ", expected an array of shape (" + std::to_string(rows) + ", " + std::to_string(m_) + ")";
    if (arr.dtype().kind() != 'f')
      return "act returned dtype " + std::string(py::str(arr.dtype())) +
             ", expected a floating-point array (float32 or float64)";
    if (arr.ndim() != 2 || arr.shape(0) != rows || arr.shape(1) != m_) {
      std::string shape = "(";
      for (py::ssize_t k = 0; k < arr.ndim(); ++k) shape += (k ? ", " : "") + std::to_string(arr.shape(k));
      shape += arr.ndim() == 1 ? ",)" : ")";
      return "act returned shape " + shape + ", expected (" + std::to_string(rows) + ", " + std::to_string(m_) +
             ") (batch, n_actions)";
    }
    auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(arr);
    std::memcpy(out_.data(), d.data(), out_.size() * sizeof(double));
    return {};
  }

  std::shared_ptr<Callable> fn_;
  std::shared_ptr<Failures> failures_;
  std::shared_ptr<std::atomic<bool>> failed_;
  std::string name_;
  int n_ = 0, m_ = 0;
  std::vector<float> in_;
  std::vector<double> out_;
};

/// gecco_bench.Policy: a policy file whose network is a Python callable.
struct PyPolicy {
  fs::path file;
  std::shared_ptr<Callable> fn;
  policy::PolicySpec spec;  // validated at construction: errors come where the object is made
};

/// The factory a run gives the library for one Python policy.
policy::PolicyFactory pythonFactory(const PyPolicy& p, const std::string& name, std::shared_ptr<Failures> failures) {
  auto failed = std::make_shared<std::atomic<bool>>(false);
  auto fn = p.fn;
  return [fn, failures, failed, name](const robot::Robot&, const policy::LoadedPolicy& lp) {
    return std::unique_ptr<policy::Policy>(
        std::make_unique<PythonPolicy>(fn, failures, failed, name, lp.observation.size(), lp.action_map.size()));
  };
}

// ---------------------------------------------------------------------------------------------
// Suites with the CLI's overrides.

/// gecco_bench.Suite: the suite file as loaded, the overrides given so far, and the Python
/// policies by name. The overrides are applied to the file's suite as one set (so run.json records
/// exactly what ran), once at load_suite to check them, and again for each run with its own.
struct PySuite {
  fs::path file;
  eval::Suite base;
  eval::SuiteOverrides overrides;
  std::map<std::string, PyPolicy> python;
  eval::Suite resolved;  // base with overrides, Python policies attached
};

struct OverrideArgs {
  py::object policies = py::none(), only = py::none(), checkpoints = py::none(), terrains = py::none();
  py::object trials = py::none(), seeds = py::none(), batch = py::none(), time_limit = py::none(), robot = py::none();
  py::object engine = py::none();  ///< "bullet" or "mujoco", as `run --engine`
};

std::vector<std::string> stringList(const py::object& o, const char* what) {
  if (py::isinstance<py::str>(o)) return {o.cast<std::string>()};
  try {
    return o.cast<std::vector<std::string>>();
  } catch (const py::cast_error&) {
    throw py::type_error(std::string(what) + ": expected a list of strings");
  }
}

std::string pathString(const py::handle& o) { return py::str(py::module_::import("os").attr("fspath")(o)); }

// Merges `a` into `s` (later calls add policies and checkpoints, replace the rest).
void mergeOverrides(PySuite& s, const OverrideArgs& a) {
  auto& o = s.overrides;
  if (!a.policies.is_none()) {
    if (!py::isinstance<py::dict>(a.policies))
      throw py::type_error("policies: expected a dict of name -> policy file or gecco_bench.Policy");
    for (auto kv : a.policies.cast<py::dict>()) {
      const std::string name = py::str(kv.first);
      if (py::isinstance<PyPolicy>(kv.second)) {
        const PyPolicy& p = kv.second.cast<const PyPolicy&>();
        o.policies.push_back(name + "=" + p.file.string());
        s.python[name] = p;
      } else {
        o.policies.push_back(name + "=" + pathString(kv.second));
        s.python.erase(name);
      }
    }
  }
  if (!a.only.is_none()) o.only = stringList(a.only, "only");
  if (!a.checkpoints.is_none()) {
    if (!py::isinstance<py::dict>(a.checkpoints)) throw py::type_error("checkpoints: expected a dict of name -> file");
    for (auto kv : a.checkpoints.cast<py::dict>())
      o.checkpoints.push_back(std::string(py::str(kv.first)) + "=" + pathString(kv.second));
  }
  if (!a.terrains.is_none()) o.terrains = stringList(a.terrains, "terrains");
  if (!a.trials.is_none()) o.trials_per_seed = a.trials.cast<int>();
  if (!a.seeds.is_none()) o.num_seeds = a.seeds.cast<int>();
  if (!a.batch.is_none()) o.batch_size = a.batch.cast<int>();
  if (!a.time_limit.is_none()) o.time_limit = a.time_limit.cast<double>();
  if (!a.robot.is_none()) o.robot = pathString(a.robot);
  if (!a.engine.is_none()) o.engine = a.engine.cast<std::string>();
}

// The suite as it will run: the file's, the overrides applied by the library, the Python policies
// attached (each run gets its own failure record).
eval::Suite resolve(const PySuite& s, std::shared_ptr<Failures> failures) {
  eval::Suite suite = s.base;
  eval::applyOverrides(suite, s.overrides);
  for (auto& p : suite.policies) {
    const auto it = s.python.find(p.name);
    if (it == s.python.end()) continue;
    if (!p.checkpoint.empty())
      throw Error("checkpoints: policy '" + p.name + "' is a Python callable (gecco_bench.Policy): it has no checkpoint to replace");
    p.make_policy = pythonFactory(it->second, p.name, failures);
    p.made_in_code = "python";
  }
  return suite;
}

PySuite loadSuite(const py::object& path, const OverrideArgs& a) {
  PySuite s;
  s.file = findProjectFile(pathString(path));
  s.base = eval::loadSuite(s.file);
  mergeOverrides(s, a);
  s.resolved = resolve(s, nullptr);
  return s;
}

PySuite withOverrides(const PySuite& in, const OverrideArgs& a) {
  PySuite s = in;
  mergeOverrides(s, a);
  s.resolved = resolve(s, nullptr);
  return s;
}

// ---------------------------------------------------------------------------------------------
// Results as columns (the Python side makes the structured array and the DataFrame).

py::dict trialColumns(const std::vector<eval::TrialResult>& v) {
  const auto n = static_cast<py::ssize_t>(v.size());
  py::list terrain, pol, outcome;
  py::array_t<std::uint32_t> seed(n), trial(n);
  py::array_t<std::uint64_t> key(n);
  py::array_t<bool> success(n);
  py::array_t<double> distance(n), time(n), err(n), step(n), leg(n);
  py::array_t<std::int32_t> stages(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto& r = v[static_cast<std::size_t>(i)];
    terrain.append(r.terrain);
    pol.append(r.policy);
    outcome.append(eval::outcomeName(r.outcome));
    seed.mutable_at(i) = r.seed_index;
    trial.mutable_at(i) = r.trial_index;
    key.mutable_at(i) = r.key;
    success.mutable_at(i) = r.success;
    distance.mutable_at(i) = r.distance;
    time.mutable_at(i) = r.time;
    stages.mutable_at(i) = r.stages_reached;
    err.mutable_at(i) = r.mean_tracking_error;
    step.mutable_at(i) = r.step_length;
    leg.mutable_at(i) = r.leg_contact;
  }
  py::dict d;
  d["terrain"] = terrain;
  d["policy"] = pol;
  d["seed"] = seed;
  d["trial"] = trial;
  d["key"] = key;
  d["success"] = success;
  d["outcome"] = outcome;
  d["distance"] = distance;
  d["time"] = time;
  d["stages_reached"] = stages;
  d["mean_tracking_error"] = err;
  d["step_length"] = step;
  d["leg_contact"] = leg;
  return d;
}

py::object jsonLoads(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

py::dict runSuite(const PySuite& in, const OverrideArgs& a, int threads, const py::object& out,
                  const py::object& progress) {
  PySuite ps = in;
  mergeOverrides(ps, a);
  auto failures = std::make_shared<Failures>();
  eval::Suite suite = resolve(ps, failures);
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  // As the CLI: everything loads before the output folder is opened.
  std::unique_ptr<eval::SuiteEnvironmentFactory> factory = std::make_unique<eval::SuiteEnvironmentFactory>(suite);
  const eval::RunHeader header = eval::runHeader(*factory, eval::Shard{});
  const std::string out_dir = out.is_none() ? std::string() : pathString(out);
  std::unique_ptr<eval::ResultsWriter> writer;
  if (!out_dir.empty()) {
    writer = std::make_unique<eval::ResultsWriter>(out_dir, header, false);
    eval::writeRunRecord(out_dir, {ps.file.string(), "", ps.overrides});
  }
  const auto todo = eval::enumerateTrials(suite);

  std::atomic<bool> stop{false};
  std::mutex m;
  std::condition_variable cv;
  bool finished = false;
  std::exception_ptr error;
  std::vector<eval::TrialResult> results;
  std::size_t done = 0, successes = 0;
  std::string progress_error;
  eval::RunnerOptions ro;
  ro.threads = threads;
  ro.batch_size = suite.batch_size;
  ro.stop = &stop;
  ro.on_result = [&](const eval::TrialResult& r) {
    if (writer) writer->append(r);
    std::lock_guard<std::mutex> lock(m);
    ++done;
    successes += r.success ? 1 : 0;
    cv.notify_all();
  };
  std::vector<eval::TrialResult> ran;
  const auto t0 = std::chrono::steady_clock::now();
  {
    // The runner works without the GIL; this thread takes it back only to report progress and to
    // see Ctrl-C, which Python delivers to the main thread alone.
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        ran = eval::runTrials(todo, *factory, ro);
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(m);
      finished = true;
      cv.notify_all();
    });
    std::size_t reported = 0;
    for (;;) {
      std::unique_lock<std::mutex> lock(m);
      cv.wait_for(lock, std::chrono::milliseconds(100), [&] { return finished || done != reported; });
      const bool fin = finished;
      const std::size_t d = done, k = successes;
      lock.unlock();
      {
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) {
          PyErr_Clear();
          failures->interrupted = true;
        }
        if (!progress.is_none() && d != reported && progress_error.empty()) {
          try {
            progress(d, todo.size(), k);
          } catch (py::error_already_set& e) {
            progress_error = e.what();
            if (e.matches(PyExc_KeyboardInterrupt)) failures->interrupted = true;
          }
        }
      }
      reported = d;
      if (failures->interrupted) stop = true;
      if (fin) break;
    }
    worker.join();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (writer) writer->close();
  factory.reset();  // drops the Python callables' last C++ references while the GIL is held
  if (error) std::rethrow_exception(error);
  if (failures->interrupted) {
    PyErr_SetString(PyExc_KeyboardInterrupt,
                    out_dir.empty() ? "gecco_bench.run interrupted"
                                    : ("gecco_bench.run interrupted: finished trials are kept in " + out_dir).c_str());
    throw py::error_already_set();
  }
  if (!progress_error.empty()) throw Error("progress callback raised " + progress_error);
  if (!out_dir.empty()) {
    eval::sortResultsFile(out_dir);
    report::RunReportOptions rro;
    rro.suite_file = ps.file.string();
    report::writeRunReport(out_dir, {}, rro);
  }
  const report::Summary summary = report::summarize(header, ran);
  py::dict d;
  d["trials"] = trialColumns(ran);
  d["summary"] = jsonLoads(report::summaryToJson(summary));
  d["markdown"] = report::reportMarkdown(summary);
  py::dict errors;
  for (const auto& kv : failures->messages) errors[py::str(kv.first)] = kv.second;
  d["errors"] = errors;
  d["out"] = out_dir.empty() ? py::object(py::none()) : py::object(py::str(out_dir));
  d["wall_seconds"] = wall;
  d["threads"] = threads;
  d["header"] = jsonLoads(eval::headerToJson(header));
  return d;
}

// ---------------------------------------------------------------------------------------------
// compare / gate

report::Summary summaryOf(const py::object& o) {
  if (py::hasattr(o, "_summary_json")) {
    return report::parseSummaryJson(o.attr("_summary_json")().cast<std::string>(), "<gecco_bench.Results>");
  }
  return report::loadSummary(pathString(o));
}

std::string label(const py::object& o) {
  return py::hasattr(o, "_summary_json") ? std::string("gecco_bench.Results") : pathString(o);
}

py::dict gateResult(const report::GateResult& r, const std::string& md) {
  py::list cells;
  for (const auto& c : r.cells) {
    py::dict d;
    d["terrain"] = c.terrain;
    d["policy"] = c.policy;
    d["paired"] = c.paired;
    d["n_ref"] = c.n_ref;
    d["n_cand"] = c.n_cand;
    d["k_ref"] = c.k_ref;
    d["k_cand"] = c.k_cand;
    d["shared"] = c.shared;
    d["b"] = c.b;
    d["c"] = c.c;
    d["ref_rate"] = c.ref_rate;
    d["cand_rate"] = c.cand_rate;
    d["delta"] = c.delta;
    d["p"] = c.p;
    d["verdict"] = report::verdictName(c.verdict);
    d["min_detectable"] = c.min_detectable;
    cells.append(d);
  }
  py::dict d;
  d["regression"] = r.regression();
  d["regressions"] = r.regressions();
  d["cells"] = cells;
  d["untested"] = r.untested;
  d["notes"] = r.notes;
  d["markdown"] = md;
  d["exit_code"] = r.regression() ? 1 : 0;
  return d;
}

py::dict compare(const py::object& reference, const py::object& candidate, double tolerance, double alpha,
                 const std::vector<std::string>& policies) {
  const report::Summary ref = summaryOf(reference), cand = summaryOf(candidate);
  report::GateOptions opt;
  opt.tolerance = tolerance;
  opt.alpha = alpha;
  opt.policies = policies;
  const report::GateResult r = report::compareSummaries(ref, cand, opt);
  return gateResult(r, report::gateMarkdown(r, label(reference), ref, label(candidate), cand));
}

py::dict gate(const py::object& reference, const py::object& candidate, const std::vector<std::string>& roles,
              double tolerance, double alpha) {
  const report::Summary ref = summaryOf(reference), cand_run = summaryOf(candidate);
  report::GateOptions opt;
  opt.tolerance = tolerance;
  opt.alpha = alpha;
  report::Summary cand;
  const report::GateResult r = report::gateByRole(ref, cand_run, roles, opt, &cand);
  return gateResult(r, report::gateMarkdown(r, label(reference), ref, label(candidate), cand));
}

// ---------------------------------------------------------------------------------------------
// trace

py::array_t<double> vec3s(const std::vector<Vec3>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t(3)});
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) a.mutable_at(static_cast<py::ssize_t>(i), k) = v[i][k];
  return a;
}

py::dict traceDict(const eval::TrialTrace& tr) {
  const std::size_t T = tr.steps.size();
  const std::size_t F = tr.foot_names.size();
  const py::ssize_t J = static_cast<py::ssize_t>(tr.joint_names.size());
  py::array_t<double> time(T), progress(T), lateral(T), th(T);
  py::array_t<std::int32_t> stage(T);
  py::array_t<bool> body(T);
  py::array_t<double> quat({py::ssize_t(T), py::ssize_t(4)}), q({py::ssize_t(T), J}), qd({py::ssize_t(T), J});
  py::array_t<double> fp({py::ssize_t(T), py::ssize_t(F), py::ssize_t(3)}), ft({py::ssize_t(T), py::ssize_t(F), py::ssize_t(3)});
  py::array_t<bool> fc({py::ssize_t(T), py::ssize_t(F)}), fs({py::ssize_t(T), py::ssize_t(F)});
  py::array_t<double> fn({py::ssize_t(T), py::ssize_t(F)}), fl({py::ssize_t(T), py::ssize_t(F)});
  std::vector<Vec3> p, rpy, v, w, cmd;
  for (std::size_t i = 0; i < T; ++i) {
    const auto& s = tr.steps[i];
    const auto t = static_cast<py::ssize_t>(i);
    time.mutable_at(t) = s.time;
    stage.mutable_at(t) = s.stage;
    progress.mutable_at(t) = s.progress;
    lateral.mutable_at(t) = s.lateral;
    th.mutable_at(t) = s.terrain_height;
    body.mutable_at(t) = s.body_contact;
    quat.mutable_at(t, 0) = s.q_WB.w();
    quat.mutable_at(t, 1) = s.q_WB.x();
    quat.mutable_at(t, 2) = s.q_WB.y();
    quat.mutable_at(t, 3) = s.q_WB.z();
    for (py::ssize_t j = 0; j < J; ++j) {
      q.mutable_at(t, j) = j < s.q.size() ? s.q[j] : std::nan("");
      qd.mutable_at(t, j) = j < s.q_des.size() ? s.q_des[j] : std::nan("");
    }
    for (std::size_t f = 0; f < F && f < s.feet.size(); ++f) {
      const auto& ff = s.feet[f];
      const auto fi = static_cast<py::ssize_t>(f);
      for (int k = 0; k < 3; ++k) {
        fp.mutable_at(t, fi, k) = ff.p_W[k];
        ft.mutable_at(t, fi, k) = ff.target_W[k];
      }
      fc.mutable_at(t, fi) = ff.contact;
      fs.mutable_at(t, fi) = ff.satisfied;
      fn.mutable_at(t, fi) = ff.normal_force;
      fl.mutable_at(t, fi) = ff.leg_force;
    }
    p.push_back(s.p_WB);
    rpy.push_back(s.rpy);
    v.push_back(s.v_B);
    w.push_back(s.w_B);
    cmd.push_back(s.command);
  }
  py::dict d;
  d["time"] = time;
  d["stage"] = stage;
  d["progress"] = progress;
  d["lateral"] = lateral;
  d["p_WB"] = vec3s(p);
  d["rpy"] = vec3s(rpy);
  d["q_WB"] = quat;
  d["v_B"] = vec3s(v);
  d["w_B"] = vec3s(w);
  d["terrain_height"] = th;
  d["command"] = vec3s(cmd);
  d["q"] = q;
  d["q_des"] = qd;
  d["body_contact"] = body;
  d["foot_p_W"] = fp;
  d["foot_contact"] = fc;
  d["foot_normal_force"] = fn;
  d["foot_leg_force"] = fl;
  d["foot_target_W"] = ft;
  d["foot_satisfied"] = fs;
  d["joint_names"] = tr.joint_names;
  d["foot_names"] = tr.foot_names;
  d["policy_dt"] = tr.policy_dt;
  d["record"] = jsonLoads(eval::trialToJson(tr.result));
  std::ostringstream csv;
  eval::writeTraceCsv(tr, csv);
  d["csv"] = csv.str();
  return d;
}

py::dict trace(const PySuite& in, const std::string& terrain, const std::string& policy_name, int seed, int trial,
               const py::object& time_limit) {
  OverrideArgs a;
  a.terrains = py::cast(std::vector<std::string>{terrain});
  a.only = py::cast(std::vector<std::string>{policy_name});
  a.time_limit = time_limit;
  PySuite ps = in;
  mergeOverrides(ps, a);
  auto failures = std::make_shared<Failures>();
  eval::Suite suite = resolve(ps, failures);
  const eval::TrialSpec spec =
      eval::findTrial(suite, suite.terrains.front().name, suite.policies.front().name, seed, trial);
  eval::TrialTrace tr;
  {
    eval::SuiteEnvironmentFactory factory(suite);
    py::gil_scoped_release release;
    tr = eval::traceTrial(factory, spec);
  }
  py::dict d = traceDict(tr);
  py::dict errors;
  for (const auto& kv : failures->messages) errors[py::str(kv.first)] = kv.second;
  d["errors"] = errors;
  return d;
}

// ---------------------------------------------------------------------------------------------
// policy_walk

struct LoadedFor {
  robot::Robot robot;
  policy::LoadedPolicy lp;
};

LoadedFor loadForRobot(const py::object& policy_obj, const py::object& robot_file, int decimation,
                       const std::shared_ptr<Failures>& failures) {
  LoadedFor out;
  out.robot = robot::loadRobot(findProjectFile(pathString(robot_file)));
  policy::LoadOptions opt;
  const eval::EpisodeSettings es;
  opt.run = policy::RunSettings{es.world.dt * decimation, es.world.gravity};
  if (py::isinstance<PyPolicy>(policy_obj)) {
    const PyPolicy& p = policy_obj.cast<const PyPolicy&>();
    opt.make_policy = pythonFactory(p, p.spec.name.empty() ? p.file.stem().string() : p.spec.name, failures);
    out.lp = policy::loadPolicy(p.file, out.robot, opt);
  } else {
    out.lp = policy::loadPolicy(findProjectFile(pathString(policy_obj)), out.robot, opt);
  }
  return out;
}

py::dict policyWalk(const py::object& policy_obj, double seconds, std::vector<double> command, double yaw_deg,
                    int decimation, const py::object& robot_file, const std::string& engine) {
  if (command.size() != 3) throw Error("command takes three numbers: vx vy wz");
  auto failures = std::make_shared<Failures>();
  LoadedFor l = loadForRobot(policy_obj, robot_file, decimation, failures);
  eval::FlatWalkOptions o;
  const auto e = sim::engineFromName(engine);
  if (!e) throw Error("engine '" + engine + "': unknown engine (known: bullet, mujoco)");
  o.world.engine = *e;
  o.seconds = seconds;
  o.spawn_yaw = yaw_deg * M_PI / 180.0;
  o.decimation = decimation;
  o.command = Vec3(command[0], command[1], command[2]);
  eval::FlatWalkResult r;
  {
    py::gil_scoped_release release;
    r = eval::runFlatWalk(l.robot, l.lp, o);
  }
  l.lp.policy.reset();
  // The CLI's acceptance and its verdict line (policy walk): one rule, eval::judge.
  const eval::FlatWalkAcceptance acc = eval::FlatWalkAcceptance::forRobot(l.robot.config, o);
  const eval::FlatWalkVerdict verdict = eval::judge(r, acc);
  py::dict d;
  py::array_t<double> t(r.samples.size()), yaw(r.samples.size()), mz(r.samples.size());
  std::vector<Vec3> p;
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    t.mutable_at(static_cast<py::ssize_t>(i)) = r.samples[i].t;
    yaw.mutable_at(static_cast<py::ssize_t>(i)) = r.samples[i].yaw;
    mz.mutable_at(static_cast<py::ssize_t>(i)) = r.samples[i].min_origin_z;
    p.push_back(r.samples[i].p_WB);
  }
  d["t"] = t;
  d["p_WB"] = vec3s(p);
  d["yaw"] = yaw;
  d["min_origin_z_per_step"] = mz;
  d["distance_along_heading"] = r.distance_along_heading;
  d["lateral_drift"] = r.lateral_drift;
  d["forward_speed_last_half"] = r.forward_speed_last_half;
  d["yaw_change"] = r.yaw_change;
  d["min_origin_z"] = r.min_origin_z;
  d["min_shape_z_no_feet"] = r.min_shape_z_no_feet;
  d["invalid_action"] = r.invalid_action;
  d["actuator"] = r.actuator;
  d["world"] = r.world;
  d["accepted"] = verdict.accepted;
  d["verdict"] = std::string(verdict.accepted ? "ACCEPTED" : "NOT ACCEPTED") + ": " + acc.describe();
  d["failures"] = verdict.failures;
  d["min_base_z"] = r.min_base_z;
  py::dict errors;
  for (const auto& kv : failures->messages) errors[py::str(kv.first)] = kv.second;
  d["errors"] = errors;
  return d;
}

py::array_t<double> vecArray(const VecX& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) a.mutable_at(i) = v[i];
  return a;
}

py::dict policyCheck(const py::object& policy_obj, const py::object& reference, double tolerance,
                     const py::object& robot_file) {
  auto failures = std::make_shared<Failures>();
  LoadedFor l = loadForRobot(policy_obj, robot_file, 4, failures);
  policy::PolicyCheck c;
  {
    py::gil_scoped_release release;
    c = policy::checkPolicy(l.lp, eval::resetObservation(l.robot, l.lp),
                            reference.is_none() ? fs::path() : fs::path(pathString(reference)), tolerance);
  }
  l.lp.policy.reset();
  py::dict d;
  d["observation"] = vecArray(c.observation);
  d["action"] = vecArray(c.action);
  d["q_des"] = vecArray(c.q_des);
  d["action_finite"] = c.action_finite;
  d["reference"] = c.reference.empty() ? py::object(py::none()) : py::object(py::str(c.reference.string()));
  py::list cases;
  for (const auto& rc : c.cases) {
    py::dict x;
    x["name"] = rc.name;
    x["max_abs_diff"] = rc.max_abs_diff;
    cases.append(x);
  }
  d["cases"] = cases;
  d["worst"] = c.worst;
  d["tolerance"] = c.tolerance;
  d["ok"] = c.ok();
  py::dict errors;
  for (const auto& kv : failures->messages) errors[py::str(kv.first)] = kv.second;
  d["errors"] = errors;
  return d;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "gecco-bench's library as a Python extension (use the gecco_bench package, not this module)";

  static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
  static py::exception<ConfigError> config_error(m, "ConfigError", error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      config_error(e.what());
    } catch (const Error& e) {
      error(e.what());
    }
  });

  py::class_<PyPolicy>(m, "Policy", R"doc(A policy file whose network is a Python callable.

Policy(policy_file, act=callable): the file gives the observation layout, joint order, action map,
actuator, joint dynamics and delays (and an ONNX checkpoint's metadata when it names one), validated
here with the CLI's file:line:key errors. act(obs) gets float32 (batch, n_obs) and returns
(batch, n_actions), float32 or float64. Worker threads call it once per policy step per batch,
with the GIL held only for the call.)doc")
      .def(py::init([](const py::object& file, const py::object& act) {
             if (!PyCallable_Check(act.ptr())) throw py::type_error("act: expected a callable, obs -> actions");
             PyPolicy p;
             p.file = findProjectFile(pathString(file));
             p.spec = policy::loadPolicySpec(p.file);
             p.fn = std::make_shared<Callable>();
             p.fn->fn = act;
             p.fn->repr = py::repr(act).cast<std::string>();
             return p;
           }),
           py::arg("policy_file"), py::kw_only(), py::arg("act"))
      .def_property_readonly("file", [](const PyPolicy& p) { return p.file.string(); })
      .def_property_readonly("name", [](const PyPolicy& p) { return p.spec.name; })
      .def_property_readonly("n_obs", [](const PyPolicy& p) { return p.spec.layout.size(); })
      .def_property_readonly("act", [](const PyPolicy& p) { return p.fn->fn; })
      .def("__repr__", [](const PyPolicy& p) { return "gecco_bench.Policy(" + p.file.string() + ", act=" + p.fn->repr + ")"; });

  py::class_<PySuite>(m, "Suite", "A suite file with the CLI's run overrides applied (gecco_bench.load_suite).")
      .def_property_readonly("file", [](const PySuite& s) { return s.file.string(); })
      .def_property_readonly("name", [](const PySuite& s) { return s.resolved.name; })
      .def_property_readonly("terrains", [](const PySuite& s) {
        std::vector<std::string> v;
        for (const auto& t : s.resolved.terrains) v.push_back(t.name);
        return v;
      })
      .def_property_readonly("policies", [](const PySuite& s) {
        std::vector<std::string> v;
        for (const auto& p : s.resolved.policies) v.push_back(p.name);
        return v;
      })
      .def_property_readonly("python_policies", [](const PySuite& s) {
        std::vector<std::string> v;
        for (const auto& p : s.resolved.policies)
          if (s.python.count(p.name)) v.push_back(p.name);
        return v;
      })
      .def_property_readonly("seeds", [](const PySuite& s) { return s.resolved.num_seeds; })
      .def_property_readonly("trials_per_seed", [](const PySuite& s) { return s.resolved.trials_per_seed; })
      .def_property_readonly("batch_size", [](const PySuite& s) { return s.resolved.batch_size; })
      .def_property_readonly("time_limit", [](const PySuite& s) { return s.resolved.time_limit; })
      .def_property_readonly("total_trials", [](const PySuite& s) { return eval::totalTrials(s.resolved); })
      .def_property_readonly("digest", [](const PySuite& s) { return s.resolved.digest(); });

  m.def("load_suite",
        [](const py::object& path, py::object policies, py::object only, py::object checkpoints, py::object terrains,
           py::object trials, py::object seeds, py::object batch, py::object time_limit, py::object robot, py::object engine) {
          return loadSuite(path, OverrideArgs{policies, only, checkpoints, terrains, trials, seeds, batch, time_limit, robot, engine});
        },
        py::arg("path"), py::kw_only(), py::arg("policies") = py::none(), py::arg("only") = py::none(),
        py::arg("checkpoints") = py::none(), py::arg("terrains") = py::none(), py::arg("trials") = py::none(),
        py::arg("seeds") = py::none(), py::arg("batch") = py::none(), py::arg("time_limit") = py::none(),
        py::arg("robot") = py::none(), py::arg("engine") = py::none());
  m.def("with_overrides",
        [](const PySuite& s, py::object policies, py::object only, py::object checkpoints, py::object terrains,
           py::object trials, py::object seeds, py::object batch, py::object time_limit, py::object robot, py::object engine) {
          return withOverrides(s, OverrideArgs{policies, only, checkpoints, terrains, trials, seeds, batch, time_limit, robot, engine});
        },
        py::arg("suite"), py::kw_only(), py::arg("policies") = py::none(), py::arg("only") = py::none(),
        py::arg("checkpoints") = py::none(), py::arg("terrains") = py::none(), py::arg("trials") = py::none(),
        py::arg("seeds") = py::none(), py::arg("batch") = py::none(), py::arg("time_limit") = py::none(),
        py::arg("robot") = py::none(), py::arg("engine") = py::none());
  m.def("run",
        [](const PySuite& s, int threads, py::object out, py::object progress, py::object policies, py::object only,
           py::object checkpoints, py::object terrains, py::object trials, py::object seeds, py::object batch,
           py::object time_limit, py::object robot, py::object engine) {
          return runSuite(s, OverrideArgs{policies, only, checkpoints, terrains, trials, seeds, batch, time_limit, robot, engine},
                          threads, out, progress);
        },
        py::arg("suite"), py::kw_only(), py::arg("threads") = 0, py::arg("out") = py::none(),
        py::arg("progress") = py::none(), py::arg("policies") = py::none(), py::arg("only") = py::none(),
        py::arg("checkpoints") = py::none(), py::arg("terrains") = py::none(), py::arg("trials") = py::none(),
        py::arg("seeds") = py::none(), py::arg("batch") = py::none(), py::arg("time_limit") = py::none(),
        py::arg("robot") = py::none(), py::arg("engine") = py::none());
  m.def("compare", &compare, py::arg("reference"), py::arg("candidate"), py::kw_only(), py::arg("tolerance") = 0.05,
        py::arg("alpha") = 0.05, py::arg("policies") = std::vector<std::string>{});
  m.def("gate", &gate, py::arg("reference"), py::arg("candidate"), py::kw_only(),
        py::arg("roles") = std::vector<std::string>{}, py::arg("tolerance") = 0.05, py::arg("alpha") = 0.05);
  m.def("trace", &trace, py::arg("suite"), py::kw_only(), py::arg("terrain"), py::arg("policy"), py::arg("seed") = 0,
        py::arg("trial") = 0, py::arg("time_limit") = py::none());
  m.def("policy_walk", &policyWalk, py::arg("policy"), py::kw_only(), py::arg("seconds") = 10.0,
        py::arg("command") = std::vector<double>{1.0, 0.0, 0.0}, py::arg("yaw_deg") = 0.0, py::arg("decimation") = 4,
        py::arg("robot") = py::str("robots/anymal_c/robot.yaml"), py::arg("engine") = "bullet");

  m.def("policy_check", &policyCheck, py::arg("policy"), py::kw_only(), py::arg("reference") = py::none(),
        py::arg("tolerance") = 1e-5, py::arg("robot") = py::str("robots/anymal_c/robot.yaml"));

  // The project's own ONNX network (OpenCV DNN inside the policy module): the exact actions the CLI
  // computes, for a callable that must match it.
  py::class_<policy::OnnxPolicy, std::unique_ptr<policy::OnnxPolicy>>(m, "OnnxNetwork", R"doc(The project's ONNX network (OpenCV DNN), as the CLI evaluates it.

OnnxNetwork(checkpoint)(obs: float32 (batch, n_obs)) -> float32 (batch, n_actions): as act= of a
Policy it gives trial records identical to the CLI's run of the policy file.)doc")
      .def(py::init([](const py::object& file) { return policy::OnnxPolicy::load(pathString(file), -1, -1); }),
           py::arg("checkpoint"))
      .def_property_readonly("n_obs", &policy::OnnxPolicy::inputSize)
      .def_property_readonly("n_actions", &policy::OnnxPolicy::outputSize)
      .def("__call__", [](policy::OnnxPolicy& net, py::array_t<float, py::array::c_style | py::array::forcecast> obs) {
        if (obs.ndim() != 2 || obs.shape(1) != net.inputSize())
          throw py::value_error("OnnxNetwork: expected obs of shape (batch, " + std::to_string(net.inputSize()) + ")");
        MatX x(obs.shape(0), obs.shape(1)), y;
        for (py::ssize_t i = 0; i < obs.shape(0); ++i)
          for (py::ssize_t j = 0; j < obs.shape(1); ++j) x(i, j) = obs.at(i, j);
        net.act(x, y);
        py::array_t<float> out({static_cast<py::ssize_t>(y.rows()), static_cast<py::ssize_t>(y.cols())});
        for (Eigen::Index i = 0; i < y.rows(); ++i)
          for (Eigen::Index j = 0; j < y.cols(); ++j) out.mutable_at(i, j) = static_cast<float>(y(i, j));
        return out;
      }, py::arg("obs"));

  m.def("project_root", [] { return projectRoot().string(); });
  m.def("revision", [] { return gitRevision(); });
}
