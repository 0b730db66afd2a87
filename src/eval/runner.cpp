#include "gecco/eval/runner.hpp"

#include <exception>
#include <mutex>
#include <thread>

#include "gecco/core/error.hpp"

namespace gecco::eval {
namespace {

/// Trials of one policy, handed out one at a time to whichever worker asks.
struct PolicyQueue {
  int policy_index = 0;
  std::vector<std::size_t> positions;  // into the caller's `trials`
  std::atomic<std::size_t> next{0};
};

struct Shared {
  const std::vector<TrialSpec>* trials;
  EnvironmentFactory* factory;
  const RunnerOptions* options;
  std::vector<std::unique_ptr<PolicyQueue>> queues;
  std::vector<TrialResult> results;
  std::mutex result_mutex;
  std::mutex error_mutex;
  std::exception_ptr error;
  std::atomic<bool> failed{false};

  bool stopping() const {
    return failed.load(std::memory_order_relaxed) ||
           (options->stop && options->stop->load(std::memory_order_relaxed));
  }
};

struct Slot {
  std::unique_ptr<Environment> env;
  std::size_t position = 0;
};

/// Takes the queue's next trial into the empty `slot` unless the queue is empty or, near its end, this worker
/// already holds its share of what is left: a worker that holds `live` trials takes another only
/// while live < ceil((untaken + live) / workers). Otherwise the first worker to finish a batch takes
/// the whole last batch and the others wait for it, one batch's duration (about 8 % of a 2-thread
/// run of 24 batches of equal trials); with shares, the last trials run as smaller batches on every
/// worker. Results do not depend on it (every trial is its own, whatever batch it runs in).
bool refill(Shared& sh, PolicyQueue& q, Slot& slot, int live) {
  const std::size_t n = q.positions.size();
  const int workers = std::max(1, sh.options->threads);
  std::size_t i = q.next.load();
  do {
    if (i >= n) return false;
    const std::size_t share = (n - i + static_cast<std::size_t>(live) + workers - 1) / workers;
    if (static_cast<std::size_t>(live) >= share) return false;
  } while (!q.next.compare_exchange_weak(i, i + 1));
  slot.position = q.positions[i];
  slot.env = sh.factory->makeEnvironment((*sh.trials)[slot.position]);
  return true;
}

void runQueue(Shared& sh, PolicyQueue& q, int batch) {
  std::vector<Slot> slots(static_cast<std::size_t>(batch));
  std::vector<int> fresh;
  for (int s = 0; s < batch; ++s) {
    if (!refill(sh, q, slots[s], s)) break;
    fresh.push_back(s);
  }
  if (fresh.empty()) return;
  // Rows of the policy batch ARE slots, for the whole queue: policies that keep per-environment
  // state (recurrent networks, reference controllers) key it by row, so a trial keeps its row from
  // start to end. A slot whose trial ended and that has no new one is fed a copy of a live row and
  // its output is ignored (only at the tail of a queue).
  const int rows = static_cast<int>(fresh.size());
  std::unique_ptr<BatchPolicy> policy = sh.factory->makePolicy(q.policy_index);

  const int n_obs = slots[0].env->observationSize();
  MatX obs(rows, n_obs), actions;
  VecX row(n_obs);
  while (!sh.stopping()) {
    int live = -1;
    for (int s = 0; s < rows; ++s)
      if (slots[s].env) live = s;
    if (live < 0) break;
    if (!fresh.empty()) {
      policy->reset(fresh);
      fresh.clear();
    }
    for (int s = 0; s < rows; ++s) {
      if (slots[s].env) {
        slots[s].env->observe(row);
        obs.row(s) = row.transpose();
      }
    }
    for (int s = 0; s < rows; ++s) {
      if (!slots[s].env) obs.row(s) = obs.row(live);
    }
    policy->act(obs, actions);
    for (int s = 0; s < rows; ++s) {
      Slot& slot = slots[s];
      if (!slot.env) continue;
      slot.env->act(actions.row(s).transpose());
      if (slot.env->done()) {
        TrialResult res = slot.env->result();
        {
          std::lock_guard<std::mutex> lock(sh.result_mutex);
          sh.results[slot.position] = res;
          if (sh.options->on_result) sh.options->on_result(res);
        }
        slot.env.reset();
      }
    }
    // Ended slots take new trials, in row order; near the queue's end so do slots left empty before
    // (the share allowed then may have grown since another worker left the queue's end to us).
    int held = 0;
    for (int s = 0; s < rows; ++s)
      if (slots[s].env) ++held;
    for (int s = 0; s < rows && held < rows; ++s) {
      if (slots[s].env) continue;
      if (!refill(sh, q, slots[s], held)) break;
      fresh.push_back(s);
      ++held;
    }
  }
}

}  // namespace

std::vector<TrialResult> runTrials(const std::vector<TrialSpec>& trials, EnvironmentFactory& factory,
                                   const RunnerOptions& options) {
  Shared sh;
  sh.trials = &trials;
  sh.factory = &factory;
  sh.options = &options;
  sh.results.resize(trials.size());
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const int p = trials[i].policy_index;
    PolicyQueue* q = nullptr;
    for (auto& existing : sh.queues)
      if (existing->policy_index == p) q = existing.get();
    if (!q) {
      sh.queues.push_back(std::make_unique<PolicyQueue>());
      q = sh.queues.back().get();
      q->policy_index = p;
    }
    q->positions.push_back(i);
  }
  const int batch = std::max(1, options.batch_size);
  const int threads = std::max(1, options.threads);

  auto worker = [&sh, batch] {
    try {
      // Every worker walks the queues in the same order; a queue empties when all its trials are taken.
      for (auto& q : sh.queues) {
        if (sh.stopping()) break;
        runQueue(sh, *q, batch);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(sh.error_mutex);
      if (!sh.error) sh.error = std::current_exception();
      sh.failed = true;
    }
  };
  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (auto& th : pool) th.join();
  }
  if (sh.error) std::rethrow_exception(sh.error);
  return sh.results;
}

}  // namespace gecco::eval
