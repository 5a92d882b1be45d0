// A fixed set of worker threads that run one job on every worker and wait
// for all of them: the simulation's parallel step over dragonflies. Job
// dispatch costs a few microseconds; the simulation dispatches once per
// synchronisation block of many integration steps. A worker waiting for the
// next job, and run() waiting for the workers, first spin for a while
// (50 us) before they sleep: a thread woken from sleep is back only after the
// scheduler's latency, which the blocks of a swarm (a millisecond or two)
// would otherwise pay twice each.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace dragonfly {

// Starts a thread running `body` (std::thread's constructor by default;
// tests inject one that fails, as a process limit or a full address space
// makes std::thread throw).
using ThreadStarter = std::function<std::thread(std::function<void()>)>;

class WorkerPool {
public:
    // workers - 1 threads are started; the calling thread is worker 0. When
    // a thread cannot be started the pool keeps the ones it has (size()
    // tells how many): a run goes on with fewer threads, never hangs.
    explicit WorkerPool(int workers, const ThreadStarter& start = {});
    ~WorkerPool();
    WorkerPool(const WorkerPool&) = delete;
    WorkerPool& operator=(const WorkerPool&) = delete;

    int size() const { return workers_; }

    // Runs job(worker) for worker = 0 .. size()-1 and returns when all are done.
    void run(const std::function<void(int)>& job);

private:
    void loop(int worker);

    int workers_;
    std::vector<std::thread> threads_;
    std::mutex mutex_;
    std::condition_variable start_, done_;
    const std::function<void(int)>* job_ = nullptr;
    std::atomic<unsigned long> generation_{0};  // changed (under the mutex) for each job
    std::atomic<int> pending_{0};               // workers yet to finish this job
    bool stop_ = false;
};

}  // namespace dragonfly
