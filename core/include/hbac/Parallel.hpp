#pragma once
// Runs tasks on a pool of threads. Each experiment a task runs owns all of its state and its
// generators, so results do not depend on the number of threads or on scheduling.

#include <cstddef>
#include <functional>

namespace hbac {

/// Calls task(i) for every i in [0, n) on up to `jobs` threads (this one included), each index
/// exactly once; returns when all are done. A task that throws stops the others from starting
/// more, and its exception is rethrown here once every thread has stopped (out of memory as a
/// std::runtime_error that says what to run fewer of).
void parallelFor(std::size_t n, int jobs, const std::function<void(std::size_t)>& task);

} // namespace hbac
