// The learning step allocates nothing: global operator new is counted while steps run.
#include "hbac/Experiment.hpp"

#include <QtTest>

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
} // namespace

void* operator new(std::size_t n)
{
    if (counting.load(std::memory_order_relaxed))
        allocations.fetch_add(1, std::memory_order_relaxed);
    if (void* p = std::malloc(n ? n : 1))
        return p;
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

class TestNoAlloc : public QObject {
    Q_OBJECT
private slots:
    void counterWorks()
    {
        allocations = 0;
        counting = true;
        auto* v = new std::vector<int>(100);
        counting = false;
        delete v;
        QVERIFY(allocations.load() >= 1);
    }

    void stepDoesNotAllocate_data()
    {
        QTest::addColumn<QString>("architecture");
        QTest::newRow("indirect") << "indirect";
        QTest::newRow("direct") << "direct";
    }

    void stepDoesNotAllocate()
    {
        QFETCH(QString, architecture);
        hbac::Config c;
        hbac::setParameter(c, "architecture", architecture.toStdString());
        hbac::Experiment e(c, 1);
        e.step(); // first step outside the count
        allocations = 0;
        counting = true;
        int steps = 0;
        for (; steps < 20000 && !e.finished(); ++steps)
            e.step();
        counting = false;
        QVERIFY(steps > 1000);
        QVERIFY(e.trial() > 1); // trials ended and restarted inside the counted region
        QCOMPARE(allocations.load(), 0L);
    }
};

QTEST_GUILESS_MAIN(TestNoAlloc)
#include "tst_noalloc.moc"
