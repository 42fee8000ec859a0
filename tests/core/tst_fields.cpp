// Field lists (hbac/Fields.hpp): every state type's JSON form, its reading with the path of every
// error, and its comparison come from the one list each type declares. Checked on the states of
// real runs, key by key from the lists themselves, so a field added to a list is covered here.
#include "hbac/Fields.hpp"
#include "hbac/HierarchicalBac.hpp"

#include <nlohmann/json.hpp>

#include <QtTest>

#include <string>
#include <vector>

using namespace hbac;
using nlohmann::json;

namespace {
Config preset(const char* name)
{
    return loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/" + name);
}

struct Key {
    std::string key;
    bool mayBeAbsent = false;
};

/// The keys of a type's field list, in its order.
template <class T>
std::vector<Key> keysOf()
{
    T s{};
    std::vector<Key> keys;
    T::fields(s, [&keys](const char* key, auto& v, const auto&... tags) {
        using V = std::decay_t<decltype(v)>;
        keys.push_back({key, fields::IsOptional<V>::value || fields::has<fields::Optional, decltype(tags)...>
                                 || fields::has<fields::MayBeAbsent, decltype(tags)...>});
    });
    return keys;
}

/// The path of the StateError that reading `j` as a T throws, or "" when it reads.
template <class T>
std::string errorPath(const json& j)
{
    T s{};
    try {
        fields::fromJson(j, s);
    } catch (const StateError& e) {
        return e.path();
    }
    return "";
}

/// For every key of T's list in the JSON form of `s`: removing it is an error naming it (unless
/// it may be absent, when the rest reads), and a value of the wrong type is an error within it;
/// reading the whole gives `s` back exactly.
template <class T>
void checkEveryKey(const T& s, const char* what)
{
    const json j = fields::toJson(s);
    T back{};
    fields::fromJson(j, back);
    QVERIFY2(fields::firstDifference(s, back).empty(),
             (std::string(what) + ": reading changed " + fields::firstDifference(s, back)).c_str());
    int checked = 0;
    for (const Key& k : keysOf<T>()) {
        const auto at = fields::pointer(k.key);
        const std::string where = std::string(what) + " " + k.key;
        if (!j.contains(at)) {
            QVERIFY2(k.mayBeAbsent, (where + ": a required field is not written").c_str());
            continue;
        }
        json without = j;
        without[at.parent_pointer()].erase(at.back());
        if (k.mayBeAbsent)
            QVERIFY2(errorPath<T>(without).empty(), (where + ": may be absent, but is required").c_str());
        else
            QCOMPARE(errorPath<T>(without), k.key);
        json wrong = j;
        wrong[at] = json::array({json::object()});
        const std::string path = errorPath<T>(wrong);
        QVERIFY2(path.rfind(k.key, 0) == 0, (where + ": the error names \"" + path + "\"").c_str());
        ++checked;
    }
    QVERIFY2(checked > 0, what);
}
} // namespace

class TestFields : public QObject {
    Q_OBJECT
private slots:
    void everyKeyOfAHierarchysStateIsWrittenReadAndNamed()
    {
        // Inside phase I of Table 2's Indirect hierarchy (model samples kept), and in phase II of
        // RI with two plan components and held exploration noise (hold_left written).
        Config erl = preset("table2-indirect-erl.json");
        HierarchicalBac a(erl, 4);
        while (a.runState().train.size() < 10 && a.phaseIndex() == 0)
            for (int i = 0; i < 1000; ++i)
                a.step();
        QCOMPARE(a.phaseIndex(), 0);
        Config ri = preset("ri-two-plans.json");
        ri.levels[0].noise_hold = 5;
        HierarchicalBac b(ri, 2);
        while (!b.finished() && (b.phaseIndex() < 1 || b.totalTrials() < 3 || b.level(0).bac->state().holdLeft == 0))
            b.step();
        RunState s = b.runState();
        QVERIFY(!b.finished());
        QVERIFY(s.levels[0].bac.holdLeft > 0);
        checkEveryKey(a.runState(), "phase I");
        checkEveryKey(s, "phase II");
        checkEveryKey(s.levels[0], "level 1");
        checkEveryKey(s.levels[0].bac, "level 1's BAC");
        checkEveryKey(s.levels[0].bac.action, "level 1's action network");
        checkEveryKey(s.phases[0], "phase I's record");
    }

    void everyKeyOfASingleLevelsStateIsWrittenReadAndNamed()
    {
        Config c = preset("table1-case1-indirect-50hz.json");
        c.levels[0].model.train_steps = 400;
        HierarchicalBac e(c, 5);
        for (int i = 0; i < 2000; ++i)
            e.step();
        checkEveryKey(e.runState(), "single level");
        checkEveryKey(e.runState().levels[0].bac, "single level's BAC");
        checkEveryKey(*e.runState().levels[0].bac.model, "single level's model network");
    }

    void aDifferenceIsNamedWhereItIs()
    {
        Config c = preset("ri-indirect.json");
        HierarchicalBac h(c, 7);
        for (int i = 0; i < 500; ++i)
            h.step();
        const RunState s = h.runState();
        QCOMPARE(fields::firstDifference(s, s), std::string());
        RunState t = s;
        t.levels[1].bac.critic.weights.V(0, 2) += 1e-15;
        QCOMPARE(fields::firstDifference(s, t), std::string("/levels/1/bac/critic/V/data/2"));
        t = s;
        ++t.trackedInRow;
        QCOMPARE(fields::firstDifference(s, t), std::string("/tracking/in_row"));
        t = s;
        t.noiseRng.next();
        QVERIFY(fields::firstDifference(s, t).rfind("/rng/noise/words/", 0) == 0);
        t = s;
        t.trialDiversity.push_back(std::numeric_limits<double>::quiet_NaN());
        QCOMPARE(fields::firstDifference(s, t), std::string("/trial_diversity/" + std::to_string(s.trialDiversity.size())));
    }

    void nestedKeysAreObjectsAndTheirAbsenceIsNamed()
    {
        Config c = preset("ri-indirect.json");
        HierarchicalBac h(c, 7);
        h.step();
        json j = fields::toJson(h.runState());
        QVERIFY(j["tracking"].is_object());
        QVERIFY(j["tracking"].contains("visits"));
        j.erase("tracking");
        QCOMPARE(errorPath<RunState>(j), std::string("tracking"));
        j["tracking"] = 3;
        QCOMPARE(errorPath<RunState>(j), std::string("tracking"));
    }
};

QTEST_APPLESS_MAIN(TestFields)
#include "tst_fields.moc"
