// A minimal parallel loop over [0, n) in contiguous chunks, one per thread; the first exception
// thrown by any chunk is re-thrown in the caller after every thread has joined.
#pragma once

#include <algorithm>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace bogie {

inline int resolve_thread_count(int requested, long long work_items) {
    int threads = requested > 0 ? requested : static_cast<int>(std::thread::hardware_concurrency());
    threads = std::max(threads, 1);
    return static_cast<int>(std::min<long long>(threads, std::max<long long>(work_items, 1)));
}

// body(begin, end) handles items [begin, end).
template <class Body>
void parallel_for(long long n, int requested_threads, Body body) {
    const int threads = resolve_thread_count(requested_threads, n);
    if (threads == 1 || n < 2) {
        body(0LL, n);
        return;
    }
    std::exception_ptr failure;
    std::mutex failure_mutex;
    std::vector<std::thread> pool;
    pool.reserve(threads);
    for (int t = 0; t < threads; ++t) {
        const long long begin = n * t / threads, end = n * (t + 1) / threads;
        pool.emplace_back([&, begin, end] {
            try {
                body(begin, end);
            } catch (...) {
                std::lock_guard<std::mutex> lock(failure_mutex);
                if (!failure) failure = std::current_exception();
            }
        });
    }
    for (auto& worker : pool) worker.join();
    if (failure) std::rethrow_exception(failure);
}

}  // namespace bogie
