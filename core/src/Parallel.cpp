#include "hbac/Parallel.hpp"

#include <algorithm>
#include <atomic>
#include <string>
#include <vector>
#include <thread>
#include <new>
#include <stdexcept>
#include <exception>
#include <mutex>

namespace hbac {

void parallelFor(std::size_t n, int jobs, const std::function<void(std::size_t)>& task)
{
    std::atomic<std::size_t> next{0};
    // A task that throws (out of memory included) stops the others from starting more and is
    // rethrown here, on the caller's thread, once every worker has stopped: never an abort.
    std::mutex failedLock;
    std::exception_ptr failed;
    auto worker = [&] {
        for (std::size_t i = next.fetch_add(1); i < n; i = next.fetch_add(1)) {
            try {
                task(i);
            } catch (...) {
                const std::lock_guard<std::mutex> hold(failedLock);
                if (!failed)
                    failed = std::current_exception();
                next = n;
            }
        }
    };
    const int threads = std::max(1, std::min<int>(jobs, static_cast<int>(n)));
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t)
        pool.emplace_back(worker);
    worker();
    for (auto& th : pool)
        th.join();
    if (failed) {
        try {
            std::rethrow_exception(failed);
        } catch (const std::bad_alloc&) {
            throw std::runtime_error("out of memory while running experiments (" + std::to_string(n)
                                     + " in all): run fewer at once (--jobs, a narrower grid or --shard)");
        }
    }
}

} // namespace hbac
