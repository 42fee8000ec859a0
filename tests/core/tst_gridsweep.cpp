// Sweeps over seeds and grid cells: grid expansion, shards, the statistics of each cell, and
// cancelling a running sweep.
#include "hbac/GridSweep.hpp"
#include "hbac/LearningCurve.hpp"
#include "hbac/Records.hpp"
#include "hbac/Run.hpp"
#include "hbac/Statistics.hpp"
#include "hbac/SweepReport.hpp"

#include <nlohmann/json.hpp>

#include <QtTest>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <thread>

using namespace hbac;
using nlohmann::json;

namespace {
GridSweepSpec spec(const char* preset, std::uint64_t last)
{
    GridSweepSpec s;
    s.preset = std::string(HBAC_SOURCE_DIR) + "/presets/" + preset;
    s.base = loadPreset(s.preset);
    s.firstSeed = 1;
    s.lastSeed = last;
    return s;
}

/// The outputs of `spec` run as shards 1..count of count, one job each.
std::vector<json> shardsOf(const GridSweepSpec& spec, int count)
{
    std::vector<json> shards;
    for (int k = 1; k <= count; ++k) {
        GridSweepSpec part = spec;
        part.shardIndex = k;
        part.shardCount = count;
        shards.push_back(runGridSweep(part, 1));
    }
    return shards;
}
} // namespace

class TestGridSweep : public QObject {
    Q_OBJECT
private slots:
    void gridExpansion()
    {
        const auto cells = expandGrid({parseGridAxis("ri.k1=0.2,0.35"), parseGridAxis("ri.k2=0.07,0.14,0.3")});
        QCOMPARE(cells.size(), std::size_t(6));
        QCOMPARE(cells[0][0].second, std::string("0.2"));
        QCOMPARE(cells[2][1].second, std::string("0.3"));
        QCOMPARE(cells[3][0].second, std::string("0.35"));
        QVERIFY_THROWS_EXCEPTION(ConfigError, parseGridAxis("ri.k1"));
        QVERIFY_THROWS_EXCEPTION(ConfigError, parseGridAxis("ri.k1=-3"));
        QCOMPARE(expandGrid({}).size(), std::size_t(1));
        // A key on two axes is refused, by name.
        QVERIFY_THROWS_EXCEPTION(ConfigError, checkGrid({parseGridAxis("ri.k1=0.2"), parseGridAxis("ri.k1=0.3")}));
        GridSweepSpec twice = spec("table1-case3-indirect-17hz.json", 1);
        twice.grid = {parseGridAxis("bac.gamma=0.9"), parseGridAxis("bac.gamma=0.95")};
        try {
            runGridSweep(twice, 1);
            QFAIL("a key on two axes ran");
        } catch (const ConfigError& e) {
            QVERIFY(std::string(e.what()).find("'bac.gamma' is on two axes") != std::string::npos);
        }
    }

    void shardsPartitionTheWork()
    {
        GridSweepSpec s = spec("table1-case3-indirect-17hz.json", 5);
        s.base.experiment.max_trials = 60;
        s.grid = {parseGridAxis("bac.gamma=0.9,0.95")};
        const json whole = runGridSweep(s, 2);
        std::vector<json> parts;
        int runs = 0;
        for (int i = 1; i <= 3; ++i) {
            s.shardIndex = i;
            s.shardCount = 3;
            parts.push_back(runGridSweep(s, 1));
            for (const auto& c : parts.back()["cells"])
                runs += static_cast<int>(c["runs"].size());
        }
        QCOMPARE(runs, 10); // every (cell, seed) once
        QCOMPARE(mergeSweeps(parts).dump(), whole.dump());
        QCOMPARE(whole["cells"][1]["runs"][4]["seed"].get<int>(), 5);
    }

    void controlsAndFrozenEvaluationAreReportedAndMerge()
    {
        // --controls runs each seed again with the top level held at zero; --evaluate K runs
        // each finished run's frozen policy from K starts. Both are per run and summarised from
        // the runs, so shards merge to the unsharded sweep; shards of two kinds do not merge.
        GridSweepSpec s = spec("table2-indirect-erl.json", 4);
        s.controls = {"top"};
        s.evaluateStarts = 3;
        const json whole = runGridSweep(s, 2);
        int without = 0, needing = 0, working = 0;
        for (const auto& r : whole["runs"]) {
            QVERIFY(r.contains("success_without_top_level") && r.contains("frozen_balanced"));
            QCOMPARE(r["frozen_starts"].get<int>(), 3);
            const int b = r["frozen_balanced"].get<int>();
            QVERIFY(b >= 0 && b <= 3);
            without += r["success_without_top_level"].get<bool>();
            needing += r["success"].get<bool>() && !r["success_without_top_level"].get<bool>();
            working += b == 3; // 9 in 10 of 3 starts: all three
        }
        QCOMPARE(whole["successes_without_top_level"].get<int>(), without);
        QCOMPARE(whole["successes_needing_top_level"].get<int>(), needing);
        QCOMPARE(whole["runs_working_frozen"].get<int>(), working);
        QCOMPARE(needing, 4); // Table 2's successes all need the top level
        // The control is the run with phases.top_policy = zero, seed for seed.
        Config zero = s.base;
        zero.phases.top_policy = TopPolicy::Zero;
        for (const auto& r : whole["runs"])
            QCOMPARE(r["success_without_top_level"].get<bool>(),
                     runAnyExperiment(zero, r["seed"].get<std::uint64_t>()).success);
        const std::vector<json> shards = shardsOf(s, 2);
        QCOMPARE(mergeSweeps(shards).dump(), whole.dump());
        GridSweepSpec plain = s;
        plain.evaluateStarts = 0; // (shards of other controls are of a different sweep: namedControls...)
        plain.shardIndex = 2;
        plain.shardCount = 2;
        try {
            mergeSweeps({shards[0], runGridSweep(plain, 1)});
            QFAIL("merged shards of two kinds");
        } catch (const std::runtime_error& e) {
            QVERIFY2(std::string(e.what()).find("all or none") != std::string::npos, e.what());
        }
        // A single level's control is its untrained network, frozen.
        GridSweepSpec one = spec("table1-case6-direct-17hz.json", 3);
        one.controls = {"top"};
        const json single = runGridSweep(one, 2);
        QCOMPARE(single["successes_without_top_level"].get<int>(), 0);
        QCOMPARE(single["successes_needing_top_level"].get<int>(), single["successes"].get<int>());
    }

    // The exact McNemar test: known values of 2 P(X <= min(b, c)), X ~ Binomial(b + c, 1/2).
    void mcnemarKnownValues_data()
    {
        QTest::addColumn<int>("b");
        QTest::addColumn<int>("c");
        QTest::addColumn<double>("p");
        QTest::newRow("no discordant pair") << 0 << 0 << 1.0;
        QTest::newRow("one pair") << 1 << 0 << 1.0;         // 2 * 1/2
        QTest::newRow("5 : 0") << 5 << 0 << 0.0625;         // 2 / 32
        QTest::newRow("0 : 5") << 0 << 5 << 0.0625;
        QTest::newRow("6 : 0") << 6 << 0 << 0.03125;        // 2 / 64
        QTest::newRow("9 : 1") << 9 << 1 << 22.0 / 1024.0;  // 2 (1 + 10) / 2^10
        QTest::newRow("8 : 2") << 8 << 2 << 112.0 / 1024.0; // 2 (1 + 10 + 45) / 2^10
        QTest::newRow("3 : 3") << 3 << 3 << 1.0;
        QTest::newRow("4 : 3") << 4 << 3 << 1.0;            // 2 (1 + 7 + 21 + 35) / 128 = 1
        QTest::newRow("11 : 1") << 11 << 1 << 26.0 / 4096.0; // 2 (1 + 12) / 2^12
        QTest::newRow("12 : 0") << 12 << 0 << 2.0 / 4096.0;
        // 2 P(X <= 10) for n = 40: sum_{i<=10} C(40, i) = 1,221,246,132 (exact), so
        // p = 2 * 1221246132 / 2^40.
        QTest::newRow("30 : 10") << 30 << 10 << 2.0 * 1221246132.0 / 1099511627776.0;
    }

    void mcnemarKnownValues()
    {
        QFETCH(int, b);
        QFETCH(int, c);
        QFETCH(double, p);
        const double got = mcnemarExactP(b, c);
        QVERIFY2(std::abs(got - p) <= 1e-12 * std::max(1.0, p) && std::abs(got - p) / p <= 1e-9,
                 qPrintable(QString("p(%1, %2) = %3, expected %4").arg(b).arg(c).arg(got, 0, 'g', 17).arg(p, 0, 'g', 17)));
        QCOMPARE(mcnemarExactP(c, b), got); // symmetric
        QVERIFY(mcnemarExactP(1000, 1000) == 1.0);
        QVERIFY(mcnemarExactP(100000, 0) == 0.0 || mcnemarExactP(100000, 0) < 1e-300); // no overflow
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, mcnemarExactP(-1, 3));
    }

    // sweep --control NAME: each control is its own run (the configuration controlConfig gives),
    // the flat learners stay inside the hierarchy's budget, the summary's paired tables follow
    // from the runs, shards merge to the whole, and a doctored outcome or summary is refused.
    void namedControlsArePairedAndMerge()
    {
        GridSweepSpec s = spec("table2-indirect-erl.json", 4);
        s.controls = {"top", "flat", "explore"};
        const json whole = runGridSweep(s, 2);
        QCOMPARE(whole["controls"], json({"top", "flat", "explore"}));
        for (const std::string& name : s.controls) {
            int both = 0, onlyT = 0, onlyC = 0, neither = 0;
            for (const auto& r : whole["runs"]) {
                const json& o = r["controls"][name];
                const auto seed = r["seed"].get<std::uint64_t>();
                const Config cc = controlConfig(s.base, name, r["plant_steps"].get<std::int64_t>());
                const ExperimentResult res = runAnyExperiment(cc, seed);
                QCOMPARE(o["success"].get<bool>(), res.success);
                QCOMPARE(o["trials"].get<int>(), res.trials);
                QCOMPARE(o["plant_steps_to_success"].is_null(), !res.success);
                if (name != "top") {
                    QCOMPARE(cc.hierarchy.levels, 1);
                    QCOMPARE(cc.levels[0].noise_hold, name == "explore" ? s.base.hierarchy.periods[0] : 1);
                    QCOMPARE(o["budget"].get<std::int64_t>(), r["steps"].get<std::int64_t>()); // a hierarchy's plant steps
                    QVERIFY(o["plant_steps"].get<std::int64_t>() <= o["budget"].get<std::int64_t>());
                    // A failed flat run used its whole budget, or its trial limit.
                    if (!res.success)
                        QCOMPARE(res.phases.front().endedBy, std::string("step limit"));
                }
                const bool t = r["success"].get<bool>(), c = o["success"].get<bool>();
                both += t && c;
                onlyT += t && !c;
                onlyC += !t && c;
                neither += !t && !c;
            }
            const json& sum = whole["paired"][name];
            QCOMPARE(sum["both"].get<int>(), both);
            QCOMPARE(sum["treatment_only"].get<int>(), onlyT);
            QCOMPARE(sum["control_only"].get<int>(), onlyC);
            QCOMPARE(sum["neither"].get<int>(), neither);
            QCOMPARE(sum["p"].get<double>(), mcnemarExactP(onlyT, onlyC));
            QCOMPARE(sum["median_paired_steps_difference"].is_null(), both == 0);
        }
        QCOMPARE(whole["paired"]["top"]["control"].get<int>(), whole["successes_without_top_level"].get<int>());
        const std::vector<json> shards = shardsOf(s, 2);
        QCOMPARE(mergeSweeps(shards).dump(), whole.dump());
        const auto refused = [&](const std::function<void(std::vector<json>&)>& doctor, const char* message) {
            std::vector<json> bad = shards;
            doctor(bad);
            try {
                mergeSweeps(bad, {"a.json", "b.json"});
                QFAIL(qPrintable(QString("merged a doctored shard (%1)").arg(message)));
            } catch (const std::runtime_error& e) {
                QVERIFY2(std::string(e.what()).find(message) != std::string::npos, e.what());
            }
        };
        // A control's outcome changed: the summary no longer follows from the runs.
        refused([](std::vector<json>& b) {
            json& o = b[0]["runs"][0]["controls"]["flat"];
            const bool was = o["success"].get<bool>();
            o["success"] = !was;
            o["plant_steps_to_success"] = was ? json(nullptr) : json(1);
        }, "paired' is not what its runs give");
        // ... or its summary alone (the p, a paired count).
        refused([](std::vector<json>& b) { b[1]["paired"]["top"]["p"] = 0.001; }, "paired' is not what its runs give");
        // A flat learner that spent more than the hierarchy's budget.
        refused([](std::vector<json>& b) {
            json& o = b[0]["runs"][0]["controls"]["explore"];
            o["plant_steps"] = o["budget"].get<std::int64_t>() + 5000;
        }, "exceeds the budget");
        refused([](std::vector<json>& b) { b[0]["runs"][0]["controls"]["flat"]["budget"] = 7; }, "expected the run's plant steps");
        refused([](std::vector<json>& b) { b[0]["runs"][0]["controls"].erase("explore"); }, "controls");
        refused([](std::vector<json>& b) { b[0]["runs"][0]["success_without_top_level"] = !b[0]["runs"][0]["success_without_top_level"].get<bool>(); },
                "success_without_top_level");
        refused([](std::vector<json>& b) { b[1]["controls"] = json({"top", "flat"}); }, "different sweep");
        // The success counts are checked the same way.
        refused([](std::vector<json>& b) { b[1]["successes"] = b[1]["successes"].get<int>() + 1; }, "'successes' is not what its runs give");
    }

    // Response Induction's control beside the top level's: the induction switched off runs with
    // its own top-level control, and the cell compares the successes that need the top level.
    void inductionControlComparesWhatTheTopLevelEarns()
    {
        GridSweepSpec s = spec("ri-balance.json", 2);
        s.base.phases.control_budget_steps = 30000;
        s.base.levels[1].model.train_steps = 20000;
        s.base.phases.top_max_trials = 60;
        s.controls = {"induction", "top"};
        const json out = runGridSweep(s, 2);
        std::vector<bool> t, c;
        for (const auto& r : out["runs"]) {
            const auto seed = r["seed"].get<std::uint64_t>();
            const json& o = r["controls"]["induction"];
            Config off = s.base;
            off.ri.induction.mode = InductionMode::Off;
            QCOMPARE(o["success"].get<bool>(), runAnyExperiment(off, seed).success);
            off.phases.top_policy = TopPolicy::Zero;
            QCOMPARE(o["success_without_top_level"].get<bool>(), runAnyExperiment(off, seed).success);
            t.push_back(r["success"].get<bool>() && !r["success_without_top_level"].get<bool>());
            c.push_back(o["success"].get<bool>() && !o["success_without_top_level"].get<bool>());
        }
        const json& needing = out["paired"]["induction"]["needing_top_level"];
        QCOMPARE(needing["treatment"].get<int>(), int(std::count(t.begin(), t.end(), true)));
        QCOMPARE(needing["control"].get<int>(), int(std::count(c.begin(), c.end(), true)));
        QCOMPARE(out["paired"]["top"].contains("needing_top_level"), false);
    }

    // A control that does not fit the preset is refused, naming what applies.
    void controlsAreCheckedAgainstThePreset_data()
    {
        QTest::addColumn<QString>("preset");
        QTest::addColumn<QString>("control");
        QTest::addColumn<QString>("message");
        QTest::newRow("unknown") << "table2-indirect-erl.json" << "flatter" << "unknown control 'flatter'";
        QTest::newRow("no induction") << "table2-indirect-erl.json" << "induction" << "no Response Induction";
        QTest::newRow("flat beside one level") << "table1-case1-indirect-50hz.json" << "flat" << "single level already";
        QTest::newRow("level 1") << "table2-indirect-erl.json" << "level=1" << "K goes from 2 to hierarchy.levels (2)";
        QTest::newRow("level above the top") << "three-level-cascade.json" << "level=4" << "from 2 to hierarchy.levels (3)";
        QTest::newRow("leading zero") << "three-level-cascade.json" << "level=02" << "expected level=K";
        QTest::newRow("no number") << "three-level-cascade.json" << "level=" << "expected level=K";
        QTest::newRow("a key that is not one") << "ri-indirect.json" << "ri.k3=1" << "--control 'ri.k3=1': unknown key 'ri.k3'";
        QTest::newRow("a value out of range") << "ri-indirect.json" << "ri.k2=-1" << "--control 'ri.k2=-1'";
        QTest::newRow("an edit the preset cannot take") << "ri-indirect.json" << "phases.zero_level=2" << "needs hierarchy.levels = 3";
    }

    void controlsAreCheckedAgainstThePreset()
    {
        QFETCH(QString, preset);
        QFETCH(QString, control);
        QFETCH(QString, message);
        const Config c = loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/" + preset.toStdString());
        try {
            checkControl(c, control.toStdString());
            QFAIL("accepted");
        } catch (const ConfigError& e) {
            QVERIFY2(QString(e.what()).contains(message), e.what());
        }
    }

    void controlConfigurations()
    {
        const Config cascade = loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/three-level-cascade.json");
        QCOMPARE(controlConfig(cascade, "level=2", 0).phases.zero_level, 2);
        QVERIFY(controlConfig(cascade, "level=3", 0).phases.top_policy == TopPolicy::Zero);
        QVERIFY(controlConfig(cascade, "top", 0).phases.top_policy == TopPolicy::Zero);
        const Config flat = controlConfig(cascade, "flat", 123456);
        QCOMPARE(flat.hierarchy.levels, 1);
        QCOMPARE(flat.experiment.max_steps, 123456);
        QCOMPARE(flat.plant.servo_rate_hz, cascade.plant.servo_rate_hz);
        QCOMPARE(flat.levels[0].gamma, Config{}.levels[0].gamma); // Table 1's learner, not the tracking level's
        QVERIFY(flat.levels[0].role == Config{}.levels[0].role);
        QCOMPARE(controlConfig(cascade, "explore", 10).levels[0].noise_hold, cascade.hierarchy.periods[0]);
        const Config ri = loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/ri-indirect.json");
        QVERIFY(controlConfig(ri, "induction", 0).ri.induction.mode == InductionMode::Off);
        QCOMPARE(applicableControls(ri), (std::vector<std::string>{"top", "induction", "flat", "explore"}));
        QCOMPARE(applicableControls(cascade), (std::vector<std::string>{"top", "flat", "explore"}));
        QCOMPARE(applicableControls(Config{}), std::vector<std::string>{"top"});
        QCOMPARE(reproductionControls(ri), (std::vector<std::string>{"top", "flat", "induction"}));
        QVERIFY(reproductionControls(Config{}).empty());
        // KEY=VALUE: the same run with that one key changed.
        const Config edited = controlConfig(ri, "ri.diversity=0.5", 0);
        QCOMPARE(edited.ri.induction.diversity, 0.5);
        Config back = edited;
        back.ri.induction.diversity = ri.ri.induction.diversity;
        QCOMPARE(configToJson(back), configToJson(ri));
    }

    void mergeChecksItsShards_data()
    {
        QTest::addColumn<QString>("edit");
        QTest::addColumn<QString>("message");
        QTest::newRow("a seed that is not its") << "seed" << "cells[0].runs[0].seed': expected seed 1";
        QTest::newRow("steps not a number") << "steps" << "cells[0].runs[0].steps': expected a number";
        QTest::newRow("steps to success out of range") << "huge" << "steps_to_success': expected an integer";
        QTest::newRow("a run twice") << "twice" << "runs more than its shard holds";
        QTest::newRow("a run missing") << "missing" << "cells[1].runs[0].seed': expected seed 1 here, found 3";
        QTest::newRow("another preset") << "preset" << "different sweep";
        QTest::newRow("a shard twice") << "shard" << "given twice";
        QTest::newRow("shard index not a number") << "index" << "is not I/N";
        QTest::newRow("NaN model error") << "nan" << "model_error': expected a number";
        QTest::newRow("success without its figures") << "success" << "trials_to_success': a successful run has a value";
        QTest::newRow("success against its phase") << "phase" << "runs[0].phases[0].success': the run succeeded, but not its last phase";
        QTest::newRow("ended_by against success") << "ended" << "runs[0].ended_by': a successful run ends";
        QTest::newRow("trials against its phases") << "trials" << "its phases' trials add up to";
        QTest::newRow("steps against its phases") << "phasesteps" << "its phases' steps add up to";
        QTest::newRow("trial_steps too short") << "curvelength" << "trial_steps': expected 40 entries";
        QTest::newRow("trial_steps of another sum") << "curvesum" << "trial_steps': its steps add up to";
        QTest::newRow("negative model error") << "negative" << "model_error': expected a number >= 0";
        QTest::newRow("shard with a leading zero") << "zero" << "is not I/N";
        QTest::newRow("another configuration") << "config" << "different experiment: its configuration differs from the first shard's (at /plant/servo_rate_hz";
        QTest::newRow("a hash not its configuration's") << "hash" << "'config_hash' \"0000000000000000\" is not the hash of its 'config'";
        QTest::newRow("another version") << "version" << "was written by version 0.0.1";
        QTest::newRow("no configuration") << "noconfig" << "fields 'config', 'config_hash' and 'program_version' are missing";
    }

    void mergeChecksItsShards()
    {
        QFETCH(QString, edit);
        QFETCH(QString, message);
        GridSweepSpec s = spec("table1-case3-indirect-17hz.json", 4);
        s.base.experiment.max_trials = 40;
        s.grid = {parseGridAxis("bac.gamma=0.9,0.95")};
        s.curves = true;
        std::vector<json> parts;
        for (int i = 1; i <= 2; ++i) {
            s.shardIndex = i;
            s.shardCount = 2;
            parts.push_back(runGridSweep(s, 1));
        }
        QVERIFY(mergeSweeps(parts).is_object()); // as made, they merge
        json& run = parts[0]["cells"][0]["runs"][0];
        QVERIFY(!run["success"].get<bool>() && run["trials"] == 40);
        const std::string e = edit.toStdString();
        if (e == "phase" || e == "ended") {
            run["success"] = true;
            run["trials_to_success"] = 39;
            run["steps_to_success"] = 0;
            if (e == "phase")
                run["ended_by"] = "success";
        } else if (e == "trials")
            run["trials"] = 999;
        else if (e == "phasesteps")
            run["phases"][0]["steps"] = run["phases"][0]["steps"].get<int>() + 1;
        else if (e == "curvelength")
            run["trial_steps"].erase(0);
        else if (e == "curvesum")
            run["trial_steps"][0] = run["trial_steps"][0].get<int>() + 1;
        else if (e == "negative")
            run["model_error"] = -5;
        else if (e == "zero")
            parts[1]["shard"] = "02/2";
        else if (e == "config") {
            s.base.plant.servo_rate_hz = 50;
            parts[1] = runGridSweep(s, 1);
        } else if (e == "hash")
            parts[1]["config_hash"] = "0000000000000000";
        else if (e == "version")
            parts[1]["program_version"] = "0.0.1";
        else if (e == "noconfig")
            parts[0].erase("config");
        if (e == "seed")
            run["seed"] = 999;
        else if (e == "steps")
            run["steps"] = "x";
        else if (e == "huge") {
            run["success"] = true;
            run["trials_to_success"] = 0;
            run["steps_to_success"] = 1e300;
        } else if (e == "twice")
            parts[0]["cells"][0]["runs"].push_back(run);
        else if (e == "missing")
            parts[0]["cells"][1]["runs"].erase(0);
        else if (e == "preset")
            parts[1]["preset"] = "other.json";
        else if (e == "shard")
            parts[1]["shard"] = "1/2";
        else if (e == "index")
            parts[1]["shard"] = "x/2";
        else if (e == "nan")
            run["model_error"] = nullptr;
        else if (e == "success") {
            run["success"] = true;
            run["trials_to_success"] = nullptr;
        }
        try {
            mergeSweeps(parts, {"a.json", "b.json"});
            QFAIL("merged");
        } catch (const std::runtime_error& err) {
            const std::string msg = err.what();
            QVERIFY2(msg.find(message.toStdString()) != std::string::npos, msg.c_str());
            QVERIFY2(msg.find("shard 'a.json'") != std::string::npos || msg.find("shard 'b.json'") != std::string::npos,
                     msg.c_str());
        }
    }

    void quantilesInterpolate()
    {
        std::vector<double> v{4, 1, 3, 2};
        QCOMPARE(quantile(v, 0.0), 1.0);
        QCOMPARE(quantile(v, 0.5), 2.5);
        QCOMPARE(quantile(v, 0.25), 1.75); // 1 + 0.75 * (2 - 1)
        QCOMPARE(quantile(v, 1.0), 4.0);
        std::vector<double> one{7};
        QCOMPARE(quantile(one, 0.75), 7.0);
        std::vector<double> none;
        QVERIFY(std::isnan(quantile(none, 0.5)));
    }

    void wilsonIntervalKnownValues_data()
    {
        // Figures from the formula, to 4 decimals (z = 1.959963984540054).
        QTest::addColumn<int>("successes");
        QTest::addColumn<int>("n");
        QTest::addColumn<double>("lo");
        QTest::addColumn<double>("hi");
        QTest::newRow("0/10") << 0 << 10 << 0.0 << 0.2775;
        QTest::newRow("5/10") << 5 << 10 << 0.2366 << 0.7634;
        QTest::newRow("9/10") << 9 << 10 << 0.5958 << 0.9821;
        QTest::newRow("10/10") << 10 << 10 << 0.7225 << 1.0;
        QTest::newRow("26/30") << 26 << 30 << 0.7032 << 0.9469;
        QTest::newRow("7/15") << 7 << 15 << 0.2481 << 0.6988;
        QTest::newRow("1/1") << 1 << 1 << 0.2065 << 1.0;
    }

    void wilsonIntervalKnownValues()
    {
        QFETCH(int, successes);
        QFETCH(int, n);
        QFETCH(double, lo);
        QFETCH(double, hi);
        const Interval ci = wilsonInterval(successes, n, kZ95);
        QVERIFY2(std::abs(ci.lo - lo) < 5e-5, qPrintable(QString::number(ci.lo, 'f', 6)));
        QVERIFY2(std::abs(ci.hi - hi) < 5e-5, qPrintable(QString::number(ci.hi, 'f', 6)));
        const double ratio = static_cast<double>(successes) / n;
        QVERIFY(0.0 <= ci.lo && ci.lo <= ratio && ratio <= ci.hi && ci.hi <= 1.0);
        // The bounds at no success and at all successes are exact; the interval of s/n mirrors
        // that of (n - s)/n.
        if (successes == 0)
            QCOMPARE(ci.lo, 0.0);
        if (successes == n)
            QCOMPARE(ci.hi, 1.0);
        const Interval mirror = wilsonInterval(n - successes, n);
        QVERIFY(std::abs(ci.lo - (1.0 - mirror.hi)) < 1e-12 && std::abs(ci.hi - (1.0 - mirror.lo)) < 1e-12);
    }

    void wilsonIntervalEdges()
    {
        const Interval none = wilsonInterval(0, 0);
        QCOMPARE(none.lo, 0.0); // nothing known
        QCOMPARE(none.hi, 1.0);
        const Interval point = wilsonInterval(3, 10, 0.0); // z = 0: the ratio itself
        QCOMPARE(point.lo, 0.3);
        QCOMPARE(point.hi, 0.3);
        QVERIFY(wilsonInterval(3, 10, 2.5).hi - wilsonInterval(3, 10, 2.5).lo
                > wilsonInterval(3, 10).hi - wilsonInterval(3, 10).lo); // a wider z, a wider interval
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, wilsonInterval(11, 10));
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, wilsonInterval(-1, 10));
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, wilsonInterval(1, 10, std::nan("")));
    }

    void medianAndSampleSd()
    {
        QCOMPARE(median({3, 1, 2}), 2.0);
        QCOMPARE(median({4, 1, 3, 2}), 2.5); // the mean of the two middle values
        QCOMPARE(median({7}), 7.0);
        QCOMPARE(median({5, 5, 1, 100}), 5.0);
        QVERIFY(std::isnan(median({})));
        QCOMPARE(sampleSd({5, 5}), 0.0);
        QCOMPARE(sampleSd({1, 2, 3, 4}), std::sqrt(5.0 / 3.0));           // squares 2.25 + .25 + .25 + 2.25, over 3
        QCOMPARE(sampleSd({2, 4, 4, 4, 5, 5, 7, 9}), std::sqrt(32.0 / 7.0)); // divisor n - 1, not n
        QCOMPARE(sampleSd({1e9 + 1, 1e9 + 2, 1e9 + 3}), 1.0);              // no cancellation
        QVERIFY(std::isnan(sampleSd({3})));
        QVERIFY(std::isnan(sampleSd({})));
    }

    void summaryStatisticsFollowFromTheRuns()
    {
        GridSweepSpec s = spec("table1-case3-indirect-17hz.json", 6);
        s.base.experiment.max_trials = 160;
        s.grid = {parseGridAxis("bac.gamma=0.9,0.95")};
        const json out = runGridSweep(s, 2);
        int successes = 0, failures = 0;
        for (const json& cell : out["cells"]) {
            std::vector<double> trials, steps;
            for (const json& r : cell["runs"])
                if (r["success"].get<bool>()) {
                    trials.push_back(r["trials_to_success"].get<double>());
                    steps.push_back(r["steps_to_success"].get<double>());
                }
            const int n = static_cast<int>(cell["runs"].size());
            const int k = static_cast<int>(trials.size());
            successes += k;
            failures += n - k;
            QCOMPARE(cell["successes"].get<int>(), k);
            const Interval ci = wilsonInterval(k, n);
            QCOMPARE(cell["successes_ci95"], json::array({ci.lo, ci.hi}));
            // The median of the middle one or two values; the sample sd from its definition.
            auto middle = [](std::vector<double> v) {
                std::sort(v.begin(), v.end());
                return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
            };
            auto sd = [](const std::vector<double>& v) {
                double mean = 0.0, squares = 0.0;
                for (double x : v)
                    mean += x / static_cast<double>(v.size());
                for (double x : v)
                    squares += (x - mean) * (x - mean);
                return std::sqrt(squares / static_cast<double>(v.size() - 1));
            };
            if (k >= 1) {
                QCOMPARE(cell["median_trials_to_success"].get<double>(), middle(trials));
                QCOMPARE(cell["median_steps_to_success"].get<double>(), middle(steps));
            }
            if (k >= 2) {
                QCOMPARE(cell["sd_trials_to_success"].get<double>(), sd(trials));
                QCOMPARE(cell["sd_steps_to_success"].get<double>(), sd(steps));
            }
        }
        QVERIFY2(successes >= 2 && failures >= 1, "the sweep should have successes and failures");

        // Null where undefined: no median with no success, no sd with fewer than two. The shards'
        // runs are edited and their summaries removed (a stale one is refused, as
        // namedControlsArePairedAndMerge shows): merging summarizes the runs.
        std::vector<json> parts;
        for (int i = 1; i <= 2; ++i) {
            s.shardIndex = i;
            s.shardCount = 2;
            parts.push_back(runGridSweep(s, 1));
        }
        auto fail = [](json& r) {
            r["success"] = false;
            r["ended_by"] = "trial limit";
            r["phases"].back()["success"] = false;
            r["trials_to_success"] = nullptr;
            r["steps_to_success"] = nullptr;
        };
        for (json& part : parts)
            for (json& cell : part["cells"]) {
                for (json& r : cell["runs"])
                    fail(r);
                for (auto it = cell.begin(); it != cell.end();)
                    it = it.key() == "runs" || it.key() == "params" ? std::next(it) : cell.erase(it);
            }
        json& one = parts[0]["cells"][1]["runs"][0]; // cell 1, seed 1
        one["success"] = true;
        one["ended_by"] = "success";
        one["phases"].back()["success"] = true;
        one["trials_to_success"] = std::max(0, one["trials"].get<int>() - 1);
        one["steps_to_success"] = 0;
        const json merged = mergeSweeps(parts);
        const json& none = merged["cells"][0];
        QCOMPARE(none["successes"].get<int>(), 0);
        QCOMPARE(none["successes_ci95"][0].get<double>(), 0.0);
        QVERIFY(std::abs(none["successes_ci95"][1].get<double>() - 0.3903) < 5e-5); // 0/6
        for (const char* key : {"mean_trials_to_success", "median_trials_to_success", "sd_trials_to_success",
                                "mean_steps_to_success", "median_steps_to_success", "sd_steps_to_success"})
            QVERIFY2(none.contains(key) && none[key].is_null(), key);
        const json& single = merged["cells"][1];
        QCOMPARE(single["successes"].get<int>(), 1);
        QCOMPARE(single["median_trials_to_success"], single["mean_trials_to_success"]);
        QCOMPARE(single["median_steps_to_success"].get<double>(), 0.0);
        QVERIFY(single["sd_trials_to_success"].is_null() && single["sd_steps_to_success"].is_null());
    }

    void learningCurveHoldsEndedRunsAtTheirLastTrial()
    {
        // Three runs of 2, 4 and 3 trials; from its last trial on a run counts with that length.
        const std::vector<std::vector<double>> runs{{10, 100}, {20, 30, 40, 50}, {}, {5, 60, 1000}};
        const CurveBand b = learningCurve(runs);
        QCOMPARE(b.runs, std::size_t(3));
        QCOMPARE(b.trial, (std::vector<double>{1, 2, 3, 4}));
        QCOMPARE(b.median, (std::vector<double>{10, 60, 100, 100}));
        QCOMPARE(b.lower[0], 7.5);   // of 5, 10, 20
        QCOMPARE(b.upper[3], 550.0); // of 50, 100, 1000: 100 + 0.5 * 900
        // Bins of 2 trials average each run first: {55}, {25, 45}, {32.5, 1000}.
        const CurveBand binned = learningCurve(runs, 2);
        QCOMPARE(binned.bin, 2);
        QCOMPARE(binned.trial, (std::vector<double>{1.5, 3.5}));
        QCOMPARE(binned.median, (std::vector<double>{32.5, 100}));
        QCOMPARE(binFor(1000, 400), 3);
        QCOMPARE(binFor(400, 400), 1);
        QCOMPARE(learningCurve({}).trial.size(), std::size_t(0));
    }

    void curvesKeepEveryTrialLength()
    {
        GridSweepSpec s = spec("table1-case6-direct-17hz.json", 3);
        s.base.experiment.max_trials = 80;
        QVERIFY(!runGridSweep(s, 2)["runs"][0].contains("trial_steps"));
        s.curves = true;
        const json out = runGridSweep(s, 2);
        for (const auto& r : out["runs"]) {
            const auto lengths = r["trial_steps"].get<std::vector<int>>();
            QCOMPARE(static_cast<int>(lengths.size()), r["trials"].get<int>());
            long long sum = 0;
            for (int n : lengths)
                sum += n;
            QCOMPARE(sum, r["steps"].get<long long>());
        }
    }

    // What a sweep reports as each experiment finishes is, once it ends, exactly its runs: every
    // (cell, seed) once, with the success and trials to success of the run in the output.
    void finishedExperimentsAreReportedAsTheyEnd()
    {
        GridSweepSpec s = spec("table1-case3-indirect-17hz.json", 3);
        s.base.experiment.max_trials = 60;
        s.grid = {parseGridAxis("bac.action.learning_rate=0.01,0.02"), parseGridAxis("bac.gamma=0.9,0.95")};
        SweepControl control;
        std::vector<SweepControl::Finished> seen;
        json out;
        std::thread t([&] { out = runGridSweep(s, 2, &control); });
        while (control.finished.load() < 12) {
            for (const auto& f : control.takeFinished())
                seen.push_back(f);
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        t.join();
        for (const auto& f : control.takeFinished())
            seen.push_back(f);
        QCOMPARE(static_cast<int>(seen.size()), 12);
        std::set<std::pair<std::size_t, std::uint64_t>> pairs;
        for (const auto& f : seen) {
            QVERIFY(pairs.insert({f.cell, f.seed}).second);
            QVERIFY(f.cell < 4 && f.seed >= 1 && f.seed <= 3);
            const json& run = out["cells"][f.cell]["runs"][f.seed - 1];
            QCOMPARE(run["seed"].get<std::uint64_t>(), f.seed);
            QCOMPARE(run["success"].get<bool>(), f.success);
            QCOMPARE(f.trialsToSuccess, f.success ? run["trials_to_success"].get<double>() : 0.0);
        }
    }

    // The report of a sweep is its summary's numbers, a row per cell; an output without a field
    // it needs is refused, naming the field.
    void reportFollowsTheSummary()
    {
        GridSweepSpec s = spec("table1-case6-direct-17hz.json", 3);
        s.base.experiment.max_trials = 120;
        s.grid = {parseGridAxis("bac.noise=0.1,0.2")};
        s.controls = {"top"};
        const json out = runGridSweep(s, 2);
        const SweepReport report = sweepReport(out);
        QCOMPARE(report.rows.size(), std::size_t(2));
        QVERIFY(!report.cancelled);
        for (std::size_t c = 0; c < 2; ++c) {
            const json& cell = out["cells"][c];
            const SweepReportRow& r = report.rows[c];
            QCOMPARE(r.cellText(), "bac.noise=" + cell["params"]["bac.noise"].get<std::string>());
            QCOMPARE(r.experiments, 3);
            QCOMPARE(r.successes, cell["successes"].get<int>());
            QCOMPARE(r.ciLow, cell["successes_ci95"][0].get<double>());
            QCOMPARE(r.meanTrials.has_value(), !cell["mean_trials_to_success"].is_null());
            if (r.meanTrials)
                QCOMPARE(*r.meanTrials, cell["mean_trials_to_success"].get<double>());
            QCOMPARE(*r.successesWithoutTopLevel, cell["successes_without_top_level"].get<int>());
            QCOMPARE(r.phases.size(), cell["phases"].size());
        }
        QCOMPARE(sweepReport(runGridSweep(spec("table1-case6-direct-17hz.json", 1), 1)).rows.size(), std::size_t(1));
        json broken = out;
        broken["cells"][1].erase("successes_ci95");
        try {
            sweepReport(broken);
            QFAIL("a sweep without successes_ci95 was read");
        } catch (const std::runtime_error& e) {
            QVERIFY2(QString(e.what()).contains("cells[1]") && QString(e.what()).contains("successes_ci95"), e.what());
        }
    }

    void cancelStopsPromptlyAndKeepsFinishedRuns()
    {
        GridSweepSpec s = spec("ri-indirect.json", 12);
        SweepControl control;
        json out;
        std::thread t([&] { out = runGridSweep(s, 2, &control); });
        while (control.finished.load() < 1)
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        control.cancel = true;
        t.join();
        QCOMPARE(control.total.load(), 12);
        QVERIFY(out["cancelled"].get<bool>());
        const int kept = static_cast<int>(out["runs"].size());
        QVERIFY(kept >= 1 && kept < 12);
        QCOMPARE(out["experiments"].get<int>(), kept);
        // The runs kept are exactly what an uncancelled sweep gives for those seeds.
        for (const auto& r : out["runs"]) {
            GridSweepSpec one = s;
            one.firstSeed = one.lastSeed = r["seed"].get<std::uint64_t>();
            QCOMPARE(runGridSweep(one, 1)["runs"][0].dump(), r.dump());
        }
    }
};

QTEST_GUILESS_MAIN(TestGridSweep)
#include "tst_gridsweep.moc"
