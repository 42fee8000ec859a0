#include "hbac/Sweep.hpp"

#include "hbac/Run.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>
#include <new>
#include <stdexcept>
#include <exception>
#include <mutex>

namespace hbac {

int SweepResult::successes() const
{
    int n = 0;
    for (const auto& r : runs)
        n += r.success ? 1 : 0;
    return n;
}

double SweepResult::meanTrialsToSuccess() const
{
    double sum = 0.0;
    int n = 0;
    for (const auto& r : runs)
        if (r.trialsToSuccess) {
            sum += *r.trialsToSuccess;
            ++n;
        }
    return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

double SweepResult::meanStepsToSuccess() const
{
    double sum = 0.0;
    int n = 0;
    for (const auto& r : runs)
        if (r.stepsToSuccess) {
            sum += static_cast<double>(*r.stepsToSuccess);
            ++n;
        }
    return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

SweepResult runSweep(const Config& config, const std::vector<std::uint64_t>& seeds, int jobs)
{
    SweepResult out;
    out.runs.resize(seeds.size());
    parallelFor(seeds.size(), jobs,
                [&](std::size_t i) { out.runs[i] = runAnyExperiment(config, seeds[i]); });
    return out;
}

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

nlohmann::json sweepToJson(const SweepResult& s, const std::string& preset, double wallSeconds)
{
    using nlohmann::json;
    json j;
    j["preset"] = preset;
    j["experiments"] = s.runs.size();
    j["successes"] = s.successes();
    auto num = [](double v) { return std::isnan(v) ? json(nullptr) : json(v); };
    j["mean_trials_to_success"] = num(s.meanTrialsToSuccess());
    j["mean_steps_to_success"] = num(s.meanStepsToSuccess());
    // Phase-wise means (Table 2 reports trials and steps per phase).
    json phases = json::array();
    if (!s.runs.empty()) {
        const auto& first = s.runs.front().phases;
        for (std::size_t k = 0; k < first.size(); ++k) {
            double trials = 0.0, steps = 0.0;
            int successes = 0;
            for (const auto& r : s.runs) {
                trials += r.phases[k].trials;
                steps += static_cast<double>(r.phases[k].steps);
                successes += r.phases[k].success ? 1 : 0;
            }
            const double n = static_cast<double>(s.runs.size());
            phases.push_back({{"name", first[k].name},
                              {"mean_trials", trials / n},
                              {"mean_steps", steps / n},
                              {"successes", successes}});
        }
    }
    j["phases"] = phases;
    json runs = json::array();
    for (const auto& r : s.runs) {
        json rj = resultToJson(r, preset, 0.0);
        rj.erase("wall_seconds");
        rj.erase("preset");
        runs.push_back(rj);
    }
    j["runs"] = runs;
    j["wall_seconds"] = wallSeconds;
    return j;
}

} // namespace hbac
