#include "worker_pool.hpp"

#include <chrono>
#include <system_error>

namespace dragonfly {

namespace {

// The spin before sleeping: up to 50 us (a scheduler's wake-up latency,
// which it saves; a small share of a block), the clock read every 64 pauses.
constexpr std::chrono::microseconds kSpin{50};

inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

// Spins until done() or kSpin has passed.
template <typename Done>
void spin(Done&& done) {
    const auto until = std::chrono::steady_clock::now() + kSpin;
    for (int i = 1; !done(); ++i) {
        relax();
        if (i % 64 == 0 && std::chrono::steady_clock::now() >= until) return;
    }
}

}  // namespace

WorkerPool::WorkerPool(int workers, const ThreadStarter& start) : workers_(1) {
    const int wanted = workers < 1 ? 1 : workers;
    threads_.reserve(static_cast<std::size_t>(wanted - 1));
    for (int w = 1; w < wanted; ++w) {
        // Worker w waits for jobs numbered below workers_ only once it is
        // counted, so a pool cut short has no worker waiting for a job it
        // will never be given.
        try {
            if (start) threads_.push_back(start([this, w] { loop(w); }));
            else threads_.emplace_back([this, w] { loop(w); });
        } catch (const std::system_error&) {
            break;  // no more threads (EAGAIN: a process limit, no memory for a stack)
        }
        workers_ = w + 1;
    }
}

WorkerPool::~WorkerPool() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    start_.notify_all();
    for (auto& t : threads_) t.join();
}

void WorkerPool::run(const std::function<void(int)>& job) {
    if (workers_ == 1) {
        job(0);
        return;
    }
    {
        std::lock_guard<std::mutex> lock(mutex_);
        job_ = &job;
        pending_.store(workers_ - 1, std::memory_order_relaxed);
        generation_.fetch_add(1, std::memory_order_release);  // publishes job_ to the spinning workers
    }
    start_.notify_all();
    job(0);
    spin([this] { return pending_.load(std::memory_order_acquire) == 0; });
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return pending_.load(std::memory_order_acquire) == 0; });
    job_ = nullptr;
}

void WorkerPool::loop(int worker) {
    unsigned long seen = 0;
    for (;;) {
        spin([&] { return generation_.load(std::memory_order_acquire) != seen; });
        const std::function<void(int)>* job;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            start_.wait(lock, [&] { return stop_ || generation_.load(std::memory_order_relaxed) != seen; });
            if (stop_) return;
            seen = generation_.load(std::memory_order_relaxed);
            job = job_;
        }
        (*job)(worker);
        // The last one out wakes run(), which may be asleep or about to be:
        // taking the mutex after the count reaches nothing orders the two.
        if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
            { std::lock_guard<std::mutex> lock(mutex_); }
            done_.notify_one();
        }
    }
}

}  // namespace dragonfly
