// A learning step allocates nothing: every malloc, calloc and realloc of the process is counted
// while steps run (Eigen allocates with malloc, not operator new, so counting operator new alone
// would miss it). In a plain build the test defines the three functions over glibc's own
// (__libc_malloc, ...); under AddressSanitizer it installs the sanitizer's allocation hook. The
// per-trial records grow by amortised doubling; that is what the bound of 0.01 per step allows.
#include "hbac/Config.hpp"
#include "hbac/Records.hpp"
#include "hbac/Run.hpp"

#include <QtTest>

#include <atomic>
#include <cstddef>
#include <cstdlib>

#if defined(__SANITIZE_ADDRESS__)
#define HBAC_COUNT_WITH_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HBAC_COUNT_WITH_SANITIZER 1
#endif
#endif

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};

void count()
{
    if (counting.load(std::memory_order_relaxed))
        allocations.fetch_add(1, std::memory_order_relaxed);
}
} // namespace

#ifdef HBAC_COUNT_WITH_SANITIZER
// Declared here: GCC does not ship compiler-rt's allocator_interface.h; its runtime has the hook.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*)(const volatile void*, std::size_t),
                                                        void (*)(const volatile void*));
namespace {
void onMalloc(const volatile void*, std::size_t)
{
    count();
}
void onFree(const volatile void*) {}
const bool hooked = __sanitizer_install_malloc_and_free_hooks(onMalloc, onFree) != 0;
} // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);

void* malloc(std::size_t n)
{
    count();
    return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size)
{
    count();
    return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n)
{
    count();
    return __libc_realloc(p, n);
}
}
namespace {
const bool hooked = true;
} // namespace
#endif

namespace {
/// Allocations per step over `steps` steps of the run as it is.
double allocationsPerStep(hbac::Run& run, int steps)
{
    allocations = 0;
    counting = true;
    int done = 0;
    for (; done < steps && !run.finished(); ++done)
        run.step();
    counting = false;
    if (done < steps)
        return -1.0; // finished early: the measurement is not of `steps` steps
    return static_cast<double>(allocations.load()) / done;
}
} // namespace

class TestNoAlloc : public QObject {
    Q_OBJECT
private slots:
    void counterSeesMallocAndNew()
    {
        // Each way the core can allocate is seen: malloc itself, operator new, and Eigen.
        QVERIFY(hooked);
        auto counted = [](auto&& allocate) {
            allocations = 0;
            counting = true;
            allocate();
            counting = false;
            return allocations.load();
        };
        void* volatile p = nullptr;
        QVERIFY(counted([&] { p = std::malloc(64); }) >= 1);
        std::free(p);
        std::vector<int>* volatile v = nullptr;
        QVERIFY(counted([&] { v = new std::vector<int>(100); }) >= 1);
        delete v;
        Eigen::VectorXd e;
        QVERIFY(counted([&] { e = Eigen::VectorXd::Zero(1000); }) >= 1);
        QCOMPARE(e.size(), Eigen::Index(1000));
    }

    void learningStepsDoNotAllocate_data()
    {
        QTest::addColumn<QString>("preset");   // empty: the defaults
        QTest::addColumn<QString>("architecture");
        QTest::addColumn<int>("levels");
        QTest::addColumn<int>("phase");        // 0-based phase to measure
        QTest::newRow("single level, Indirect") << "" << "indirect" << 1 << 0;
        QTest::newRow("single level, Direct") << "" << "direct" << 1 << 0;
        QTest::newRow("two levels, Indirect, phase II") << "" << "indirect" << 2 << 1;
        QTest::newRow("two levels, Indirect, phase IV") << "" << "indirect" << 2 << 3;
        QTest::newRow("two levels, Direct, phase I") << "" << "direct" << 2 << 0;
        QTest::newRow("two levels, Direct, phase II") << "" << "direct" << 2 << 1;
        QTest::newRow("response induction, phase II") << "ri-indirect.json" << "indirect" << 2 << 1;
        QTest::newRow("response induction, phase IV") << "ri-indirect.json" << "indirect" << 2 << 3;
        QTest::newRow("two plans, diversity term, phase II") << "ri-two-plans.json" << "indirect" << 2 << 1;
    }

    void learningStepsDoNotAllocate()
    {
        QFETCH(QString, preset);
        QFETCH(QString, architecture);
        QFETCH(int, levels);
        QFETCH(int, phase);
        hbac::Config c = preset.isEmpty()
            ? hbac::Config{}
            : hbac::loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/" + preset.toStdString());
        hbac::setParameter(c, "architecture", architecture.toStdString());
        hbac::setParameter(c, "hierarchy.levels", std::to_string(levels));
        // Long enough that the measured stretch stays in its phase.
        c.experiment.max_trials = 1000000;
        c.experiment.success_steps = 1000000000;
        c.phases.top_max_trials = 1000000;
        c.phases.control_budget_trials = 1000000;
        c.phases.control_budget_steps = 1000000000;
        c.phases.switching = hbac::PhaseSwitching::Budget;
        if (levels > 1) { // model phases end when the test advances them
            c.levels[0].model.train_steps = 100000000;
            c.levels[1].model.train_steps = 100000000;
        }
        auto run = hbac::makeRun(c, 1);
        run->finishPretraining(); // its own check below
        for (int p = 0; p < phase; ++p) {
            for (int i = 0; i < 3000; ++i)
                run->step();
            QVERIFY(run->advancePhase());
        }
        QCOMPARE(run->phaseIndex(), phase);
        QCOMPARE(run->currentPhase().kind, hbac::PhaseKind::Control);
        for (int i = 0; i < 2000; ++i) // the first trials outside the count
            run->step();
        const int trialsBefore = run->totalTrials();
        const double perStep = allocationsPerStep(*run, 30000);
        QVERIFY2(perStep >= 0.0, "the run finished before the measurement did");
        QCOMPARE(run->phaseIndex(), phase);
        QVERIFY(run->totalTrials() > trialsBefore); // trials ended and restarted inside the count
        QVERIFY2(perStep < 0.01, qPrintable(QString("%1 allocations per step").arg(perStep)));
    }

    void pretrainingStepsDoNotAllocate()
    {
        // The single level's model pretraining, run step by step: its buffers are made when the
        // run is, and neither a sample nor a model update allocates.
        hbac::Config c;
        auto run = hbac::makeRun(c, 1);
        const std::int64_t left = run->pretrainingLeft();
        QCOMPARE(left, std::int64_t(c.levels[0].model.train_steps) * (1 + c.levels[0].model.epochs));
        const double perStep = allocationsPerStep(*run, 20000); // samples, then updates
        QCOMPARE(run->pretrainingLeft(), left - 20000);
        QCOMPARE(run->totalSteps(), std::int64_t(0));
        QVERIFY2(perStep == 0.0, qPrintable(QString("%1 allocations per step").arg(perStep)));
    }
};

QTEST_GUILESS_MAIN(TestNoAlloc)
#include "tst_noalloc.moc"
