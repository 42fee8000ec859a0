// Presets and parameters: loading, validation with clear messages, --set, and the reference doc.
#include "hbac/Config.hpp"
#include "hbac/HierarchicalBac.hpp"
#include "hbac/Trainer.hpp"

#include <nlohmann/json.hpp>

#include <QtTest>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

using namespace hbac;
using nlohmann::json;

namespace {
std::string errorOf(const std::function<void()>& f)
{
    try {
        f();
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

std::string writeTemp(const std::string& name, const std::string& text)
{
    const auto path = std::filesystem::temp_directory_path() / ("hbac-tst-config-" + name);
    std::ofstream(path, std::ios::binary) << text;
    return path.string();
}
} // namespace

class TestConfig : public QObject {
    Q_OBJECT
private slots:
    void defaultsMatchThePaper()
    {
        const Config c;
        QCOMPARE(c.plant.cart_mass, 1.0);
        QCOMPARE(c.plant.pole_mass, 0.1);
        QCOMPARE(c.plant.pole_length, 1.0);
        QCOMPARE(c.plant.gravity, 9.8);
        QCOMPARE(c.plant.theta_limit_deg, 12.0);
        QCOMPARE(c.plant.x_limit, 2.4);
        QCOMPARE(c.levels[0].action.learning_rate, 0.01);
        QCOMPARE(c.levels[0].critic.learning_rate, 0.02);
        QCOMPARE(c.levels[0].action.hidden, 7);
        QCOMPARE(c.levels[0].model.train_steps, 1000);
        QCOMPARE(c.experiment.success_steps, 20000);
    }

    void nestedAndDottedKeys()
    {
        const Config a = configFromJson(json::parse(R"({"plant": {"servo_rate_hz": 25}})"));
        const Config b = configFromJson(json::parse(R"({"plant.servo_rate_hz": 25})"));
        QCOMPARE(a.plant.servo_rate_hz, 25.0);
        QCOMPARE(b.plant.servo_rate_hz, 25.0);
        const Config d = configFromJson(json::parse(R"({"architecture": "direct",
            "bac": {"critic": {"hidden": 9}}, "plant": {"integrator": "euler"}})"));
        QVERIFY(d.architecture == Architecture::Direct);
        QCOMPARE(d.levels[0].critic.hidden, 9);
        QVERIFY(d.plant.integrator == Integrator::Euler);
    }

    void levelsAreAListWithTheOldKeysAsAliases()
    {
        // One setting, five spellings: nested under the alias, dotted alias, dotted canonical,
        // the list, and --set.
        const json spellings[] = {
            json::parse(R"({"bac2": {"gamma": 0.7}, "bac3": {"noise": 0.3}, "hierarchy": {"period": 20, "period3": 4}})"),
            json::parse(R"({"bac2.gamma": 0.7, "bac3.noise": 0.3, "hierarchy.period": 20, "hierarchy.period3": 4})"),
            json::parse(R"({"levels[1].gamma": 0.7, "levels[2].noise": 0.3, "hierarchy.periods[0]": 20, "hierarchy.periods[1]": 4})"),
            json::parse(R"({"levels": [{}, {"gamma": 0.7}, {"noise": 0.3}], "hierarchy": {"periods": [20, 4]}})"),
        };
        Config set;
        setParameter(set, "levels[1].gamma", "0.7");
        setParameter(set, "bac3.noise", "0.3");
        setParameter(set, "hierarchy.period", "20");
        setParameter(set, "hierarchy.periods[1]", "4");
        for (const json& j : spellings) {
            const Config c = configFromJson(j);
            QCOMPARE(c.levels[1].gamma, 0.7);
            QCOMPARE(c.levels[2].noise, 0.3);
            QCOMPARE(c.hierarchy.periods[0], 20);
            QCOMPARE(c.hierarchy.periods[1], 4);
            QCOMPARE(configToJson(c), configToJson(set));
        }
        // Written as lists, one entry a level, and read back the same.
        const json out = configToJson(set);
        QVERIFY(out["levels"].is_array() && out["levels"].size() == std::size_t(kMaxLevels));
        QVERIFY(out["hierarchy"]["periods"].is_array() && out["hierarchy"]["periods"].size() == std::size_t(kMaxLevels - 1));
        QCOMPARE(out["levels"][1]["gamma"].get<double>(), 0.7);
        QVERIFY(!out.contains("bac") && !out["hierarchy"].contains("period"));
        QCOMPARE(configToJson(configFromJson(out)), out);
        // Level 1's defaults, then the upper levels' up to the sixth.
        const Config d;
        QCOMPARE(d.levels[0].gamma, 0.95);
        for (int i = 1; i < kMaxLevels; ++i)
            QCOMPARE(d.levels[static_cast<std::size_t>(i)].gamma, 0.9);
        // The alias and the key it stands for are one key: given both, it is given twice.
        const auto twice = errorOf([] { configFromJson(json::parse(R"({"bac": {"gamma": 0.9}, "levels": [{"gamma": 0.8}]})")); });
        QVERIFY2(twice.find("'levels[0].gamma' is given twice") != std::string::npos && twice.find("'bac.gamma'") != std::string::npos,
                 twice.c_str());
        // A seventh level, a list where none is, or an entry that is not an object: named.
        const auto seventh = errorOf([] { Config c; setParameter(c, "levels[6].gamma", "0.9"); });
        QVERIFY2(seventh.find("unknown key 'levels[6].gamma'") != std::string::npos, seventh.c_str());
        QVERIFY2(seventh.find("levels[i].gamma") != std::string::npos, seventh.c_str());
        const auto listed = errorOf([] { configFromJson(json::parse(R"({"levels": [{}, {}, {}, {}, {}, {}, {"gamma": 0.9}]})")); });
        QVERIFY2(listed.find("unknown key 'levels[6].gamma'") != std::string::npos, listed.c_str());
        const auto scalar = errorOf([] { configFromJson(json::parse(R"({"levels": [0.9]})")); });
        QVERIFY2(scalar.find("unknown key 'levels[0]'") != std::string::npos, scalar.c_str());
        const auto notList = errorOf([] { configFromJson(json::parse(R"({"plant": {"mass": [2]}})")); });
        QVERIFY2(notList.find("unknown key 'plant.mass'") != std::string::npos, notList.c_str());
        const auto badPeriod = errorOf([] { configFromJson(json::parse(R"({"hierarchy": {"periods": [0]}})")); });
        QVERIFY2(badPeriod.find("'hierarchy.periods[0]'") != std::string::npos && badPeriod.find("[1, 1000]") != std::string::npos,
                 badPeriod.c_str());
        // Up to six levels; a level between the lowest and the top may be held at zero.
        Config six;
        setParameter(six, "hierarchy.levels", "6");
        setParameter(six, "phases.zero_level", "5");
        QVERIFY(!errorOf([&] { setParameter(six, "hierarchy.levels", "7"); }).empty());
        const auto top = errorOf([&] { setParameter(six, "phases.zero_level", "6"); });
        QVERIFY2(top.find("from 2 to 5") != std::string::npos || top.find("[0, 5]") != std::string::npos, top.c_str());
        QCOMPARE(levelPeriod(set.hierarchy, 1), 20);
        QCOMPARE(levelPeriod(set.hierarchy, 2), 4);
        QCOMPARE(levelPeriod(set.hierarchy, 3), 20); // 0 takes periods[0]
        QCOMPARE(canonicalKey("bac.action.learning_rate"), std::string("levels[0].action.learning_rate"));
        QCOMPARE(legacyKey("levels[2].gamma"), std::string("bac3.gamma"));
        QCOMPARE(legacyKey("levels[3].gamma"), std::string("levels[3].gamma"));
        QCOMPARE(legacyKey("hierarchy.periods[1]"), std::string("hierarchy.period3"));
        QCOMPARE(canonicalKey("hierarchy.periods"), std::string("hierarchy.periods"));
        QCOMPARE(parameterPointer("levels[1].model.train_steps"), std::string("/levels/1/model/train_steps"));
        QCOMPARE(levelOfKey("levels[3].gamma"), 3);
        QCOMPARE(levelOfKey("levels[0].action.hidden"), 0);
        for (const char* none : {"plant.x_limit", "levels.3.gamma", "levels[x].gamma", "levels[].gamma", "levels[3]", "hierarchy.periods[1]"})
            QVERIFY2(levelOfKey(none) == -1, none);
        QCOMPARE(everyLevelKey("levels[2].action.hidden"), std::string("levels[i].action.hidden"));
        QCOMPARE(everyLevelKey("ri.k1"), std::string("ri.k1"));
    }

    void theDockShowsWhatTheTableSays()
    {
        // Which keys the Parameters dock shows, and under which label, is the parameter table's.
        auto shown = [](const Config& c) {
            std::set<std::string> keys;
            for (const auto& p : parameterTable())
                if (p.inPanel && p.inPanel(c)) {
                    keys.insert(p.key);
                    if (p.label.empty())
                        keys.insert("no label: " + p.key);
                }
            return keys;
        };
        const std::set<std::string> one = shown(Config{});
        QVERIFY(one.count("levels[0].gamma") && one.count("levels[0].action.momentum") && one.count("plant.servo_rate_hz"));
        QVERIFY(!one.count("levels[1].gamma") && !one.count("ri.k1") && !one.count("hierarchy.periods[0]"));
        Config four = loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/four-level-cascade.json");
        setParameter(four, "ri.mode", "critic");
        const std::set<std::string> many = shown(four);
        for (const char* key : {"levels[3].gamma", "levels[3].noise", "levels[3].critic.learning_rate", "levels[1].model.random_action",
                                "hierarchy.periods[2]", "ri.k1", "ri.gain"})
            QVERIFY2(many.count(key), key);
        for (const char* key : {"levels[4].gamma", "hierarchy.periods[3]", "levels[3].action.momentum", "levels[3].model.random_action",
                                "ri.diversity", "levels[0].role"})
            QVERIFY2(!many.count(key), key);
        for (const auto& k : many)
            QVERIFY2(k.rfind("no label: ", 0) != 0, k.c_str());
        QCOMPARE(findParameter("bac2.gamma")->label, std::string("Discount γ"));
        QCOMPARE(findParameter("hierarchy.periods[3]")->label, std::string("Period of level 5"));
    }

    void unknownKeyListsValidKeys()
    {
        const auto msg = errorOf([] { configFromJson(json::parse(R"({"plant": {"mass": 2}})")); });
        QVERIFY2(msg.find("unknown key 'plant.mass'") != std::string::npos, msg.c_str());
        QVERIFY(msg.find("plant.cart_mass") != std::string::npos);
    }

    void badValuesNameTheKeyAndTheRange()
    {
        auto msg = errorOf([] { configFromJson(json::parse(R"({"plant": {"cart_mass": -1}})")); });
        QVERIFY2(msg.find("plant.cart_mass") != std::string::npos, msg.c_str());
        QVERIFY(msg.find("out of range") != std::string::npos);
        msg = errorOf([] { configFromJson(json::parse(R"({"bac": {"action": {"hidden": 2.5}}})")); });
        QVERIFY2(msg.find("not an integer") != std::string::npos, msg.c_str());
        msg = errorOf([] { configFromJson(json::parse(R"({"architecture": "fancy"})")); });
        QVERIFY2(msg.find("indirect, direct") != std::string::npos, msg.c_str());
        msg = errorOf([] { configFromJson(json::parse(R"({"bac": {"gamma": "high"}})")); });
        QVERIFY2(msg.find("not a number") != std::string::npos, msg.c_str());
        msg = errorOf([] { configFromJson(json::parse(R"([1, 2])")); });
        QVERIFY2(msg.find("JSON object") != std::string::npos, msg.c_str());
    }

    void startMustLieInsideTheBounds()
    {
        const auto msg = errorOf([] {
            configFromJson(json::parse(R"({"start": {"theta_deg": 15}})"));
        });
        QVERIFY2(msg.find("start.theta_deg") != std::string::npos, msg.c_str());
        Config c;
        QVERIFY(!errorOf([&] { setParameter(c, "plant.x_limit", "0.4"); }).empty());
        QCOMPARE(c.plant.x_limit, 2.4); // the rejected edit left the configuration unchanged
    }

    void setParameterParsesText()
    {
        Config c;
        setParameter(c, "bac.gamma", "0.9");
        QCOMPARE(c.levels[0].gamma, 0.9);
        setParameter(c, "architecture", "direct");
        QVERIFY(c.architecture == Architecture::Direct);
        auto msg = errorOf([&] { setParameter(c, "bac.gamma", "0.9x"); });
        QVERIFY2(msg.find("not a number") != std::string::npos, msg.c_str());
        msg = errorOf([&] { setParameter(c, "bac.gamma", "1.5"); });
        QVERIFY2(msg.find("[0, 0.9999]") != std::string::npos, msg.c_str());
        msg = errorOf([&] { setParameter(c, "nope", "1"); });
        QVERIFY2(msg.find("unknown key 'nope'") != std::string::npos, msg.c_str());
        QCOMPARE(c.levels[0].gamma, 0.9); // failed edits leave the value alone
    }

    void roundTripThroughJson()
    {
        Config c;
        c.description = "round trip";
        c.architecture = Architecture::Direct;
        c.plant.servo_rate_hz = 17.0;
        c.levels[0].model.epochs = 3;
        c.experiment.seed = 123456789;
        const Config d = configFromJson(configToJson(c));
        QCOMPARE(configToJson(d).dump(), configToJson(c).dump());
        QCOMPARE(d.experiment.seed, std::int64_t(123456789));
    }

    void presetFilesLoadWithDescriptions()
    {
        const std::filesystem::path dir = std::filesystem::path(HBAC_SOURCE_DIR) / "presets";
        int n = 0;
        for (const auto& e : std::filesystem::directory_iterator(dir)) {
            if (e.path().extension() != ".json")
                continue;
            const Config c = loadPreset(e.path().string());
            QVERIFY2(!c.description.empty(), e.path().string().c_str());
            ++n;
        }
        QVERIFY(n >= 6);
        const Config c6 = loadPreset((dir / "table1-case6-direct-17hz.json").string());
        QVERIFY(c6.architecture == Architecture::Direct);
        QCOMPARE(c6.plant.servo_rate_hz, 17.0);
        QCOMPARE(c6.experiment.max_trials, 3000);
    }

    // presets/paper/: each Table 1 case with only what the paper specifies. Against our preset
    // of the same case it differs in exactly the stated choices, and it keeps every value the
    // paper gives (Sec. 2.2, 3.1, 3.2).
    void paperPresetsChangeOnlyTheStatedChoices()
    {
        const std::filesystem::path dir = std::filesystem::path(HBAC_SOURCE_DIR) / "presets";
        int n = 0;
        for (const auto& e : std::filesystem::directory_iterator(dir / "paper")) {
            const std::string file = e.path().filename().string();
            QVERIFY2(e.path().extension() == ".json", file.c_str());
            const Config paper = loadPreset(e.path().string());
            const Config ours = loadPreset((dir / file).string());
            QVERIFY2(paper.description.find("paper's own setting") != std::string::npos, file.c_str());
            // What the paper gives.
            QVERIFY(paper.architecture == ours.architecture);
            QCOMPARE(paper.plant.servo_rate_hz, ours.plant.servo_rate_hz);
            QCOMPARE(paper.experiment.max_trials, paper.architecture == Architecture::Direct ? 3000 : 1200);
            QCOMPARE(paper.experiment.success_steps, 20000);
            QCOMPARE(paper.levels[0].action.learning_rate, 0.01);
            QCOMPARE(paper.levels[0].critic.learning_rate, 0.02);
            QCOMPARE(paper.levels[0].model.train_steps, 1000);
            QCOMPARE(paper.levels[0].action.hidden, 7);
            QCOMPARE(paper.levels[0].critic.hidden, 7);
            QCOMPARE(paper.levels[0].model.net.hidden, 7);
            QCOMPARE(paper.hierarchy.levels, 1);
            // What differs: the plainest choice where the paper is silent, and nothing else.
            std::map<std::string, nlohmann::json> a, b;
            for (const auto& [key, value] : configLeaves(configToJson(paper)))
                a[key] = value;
            for (const auto& [key, value] : configLeaves(configToJson(ours)))
                b[key] = value;
            std::set<std::string> changed;
            for (const auto& [key, value] : a)
                if (b.at(key) != value)
                    changed.insert(key);
            std::set<std::string> stated{"description", "levels[0].critic.init.input_weight", "levels[0].saturation_penalty",
                                         "start.x", "start.x_dot", "start.theta_deg", "start.theta_dot"};
            if (paper.architecture == Architecture::Indirect) {
                stated.insert("levels[0].model.epochs");
                stated.insert("levels[0].model.output_scale");
            }
            QCOMPARE(changed, stated);
            QCOMPARE(paper.levels[0].critic.init.input_weight, paper.levels[0].action.init.input_weight);
            QCOMPARE(paper.levels[0].saturation_penalty, 0.0);
            QCOMPARE(paper.start.x + paper.start.x_dot + paper.start.theta_deg + paper.start.theta_dot, 0.0);
            if (paper.architecture == Architecture::Indirect) {
                QCOMPARE(paper.levels[0].model.epochs, 1);
                QCOMPARE(paper.levels[0].model.output_scale, 1.0);
            }
            ++n;
        }
        QCOMPARE(n, 6);
    }

    void lessonsCoverEveryPhaseOfTheirRun()
    {
        const std::filesystem::path dir = std::filesystem::path(HBAC_SOURCE_DIR) / "presets" / "lessons";
        int n = 0;
        for (const auto& e : std::filesystem::directory_iterator(dir)) {
            if (e.path().extension() != ".json")
                continue;
            const Config c = loadPreset(e.path().string());
            const std::string file = e.path().filename().string();
            QVERIFY2(!c.lesson.title.empty(), file.c_str());
            // One step per phase of the run, in the run's order, each with all three texts.
            Trainer t(c, static_cast<std::uint64_t>(c.experiment.seed), true);
            const auto phases = t.phases();
            QCOMPARE(c.lesson.steps.size(), phases.size());
            for (std::size_t k = 0; k < phases.size(); ++k) {
                QCOMPARE(c.lesson.steps[k].phase, phases[k].name);
                QVERIFY2(!c.lesson.steps[k].watch.empty() && !c.lesson.steps[k].equation.empty()
                             && !c.lesson.steps[k].next.empty(),
                         (file + " " + phases[k].name).c_str());
                std::string eq = c.lesson.steps[k].equation;
                std::transform(eq.begin(), eq.end(), eq.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
                QVERIFY2(eq.find("eq") != std::string::npos,
                         (file + ": the equation text cites no equation").c_str());
            }
            // The lesson survives the JSON an agent file stores.
            const Config back = configFromJson(configToJson(c));
            QCOMPARE(back.lesson.title, c.lesson.title);
            QCOMPARE(back.lesson.steps.back().next, c.lesson.steps.back().next);
            ++n;
        }
        QCOMPARE(n, 7);
        const Config l1 = loadPreset((dir / "1-single-level-50hz.json").string());
        const Config l2 = loadPreset((dir / "2-single-level-25hz.json").string());
        QCOMPARE(l1.plant.servo_rate_hz, 50.0);
        QCOMPARE(l2.plant.servo_rate_hz, 25.0);
        QCOMPARE(l1.experiment.seed, l2.experiment.seed); // the same seed at two rates
        QVERIFY(loadPreset((dir / "4-response-induction.json").string()).ri.induction.mode != InductionMode::Off);
        // A lesson that is another preset's run: the same keys but for its texts.
        auto sameRun = [](Config lesson, const Config& of) {
            lesson.description = of.description;
            lesson.lesson = of.lesson;
            QCOMPARE(configToJson(lesson).dump(), configToJson(of).dump());
        };
        // Lesson 5 is Lesson 3 with the role found from data instead of written down.
        Config l5 = loadPreset((dir / "5-roles-from-time-constants.json").string());
        QVERIFY(l5.hierarchy.roles == RoleChoice::Auto);
        l5.hierarchy.roles = RoleChoice::Explicit;
        sameRun(l5, loadPreset((dir / "3-two-level-phases.json").string()));
        // Lesson 6 is the three-level cascade's preset, Lesson 7 presets/ri-two-plans.json, each
        // with its seed.
        const Config l6 = loadPreset((dir / "6-three-level-cascade.json").string());
        QCOMPARE(l6.hierarchy.levels, 3);
        sameRun(l6, loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/three-level-cascade.json"));
        const Config l7 = loadPreset((dir / "7-two-plan-components.json").string());
        QCOMPARE(l7.hierarchy.plans, 2);
        sameRun(l7, loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/ri-two-plans.json"));
        QVERIFY(!QTest::currentTestFailed()); // a failure inside sameRun ends only the lambda
    }

    void malformedLessonsNameTheProblem()
    {
        auto lesson = [](const std::string& body) {
            return errorOf([&] { configFromJson(json::parse("{\"lesson\": " + body + "}")); });
        };
        QVERIFY(lesson("3").find("lesson: must be an object") != std::string::npos);
        QVERIFY(lesson(R"({"steps": [{"phase": "I"}]})").find("\"title\" is missing") != std::string::npos);
        QVERIFY(lesson(R"({"title": "t"})").find("\"steps\" is missing") != std::string::npos);
        QVERIFY(lesson(R"({"title": "t", "steps": [{"phase": "I", "wach": "x"}]})")
                    .find("unknown key 'wach' in steps[0]") != std::string::npos);
        QVERIFY(lesson(R"({"title": "t", "steps": [{"phase": "I"}, {"phase": "I"}]})")
                    .find("phase 'I' given twice") != std::string::npos);
        QVERIFY(lesson(R"({"title": "t", "steps": [{"watch": "x"}]})").find("needs a \"phase\"") != std::string::npos);
        QVERIFY(lesson(R"({"title": "t", "steps": [{"phase": 2}]})").find("steps[0].phase must be a string") != std::string::npos);
        QVERIFY(lesson(R"({"title": "t", "level": 1, "steps": []})").find("lesson:") != std::string::npos);
        QVERIFY(errorOf([] { configFromJson(json::parse(R"({"title": "t"})")); }).find("unknown key 'title'") != std::string::npos);
    }

    void malformedFilesGiveClearErrors()
    {
        auto msg = errorOf([] { loadPreset("/nonexistent/preset.json"); });
        QVERIFY2(msg.find("cannot open") != std::string::npos, msg.c_str());
        const auto truncated = writeTemp("truncated.json", R"({"plant": {"servo_rate_hz": )");
        msg = errorOf([&] { loadPreset(truncated); });
        QVERIFY2(msg.find("not valid JSON") != std::string::npos, msg.c_str());
        const auto nan = writeTemp("nan.json", R"({"bac": {"gamma": NaN}})");
        msg = errorOf([&] { loadPreset(nan); });
        QVERIFY2(msg.find("not valid JSON") != std::string::npos, msg.c_str());
        const auto huge = writeTemp("huge.json", R"({"bac": {"critic": {"hidden": 1e12}}})");
        msg = errorOf([&] { loadPreset(huge); });
        QVERIFY2(msg.find("bac.critic.hidden") != std::string::npos, msg.c_str());
    }

    void pretrainingMemoryIsBounded()
    {
        // The single level keeps every pretraining sample: more than 2,000,000 is refused with
        // the memory it would take; a hierarchy's model phase stores a bounded number instead.
        Config c;
        setParameter(c, "bac.model.epochs", "10");
        setParameter(c, "bac.model.train_steps", "2000000");
        try {
            setParameter(c, "bac.model.train_steps", "10000000");
            QFAIL("accepted");
        } catch (const ConfigError& e) {
            QVERIFY2(std::string(e.what()).find("720 MB") != std::string::npos, e.what());
        }
        // Its steps too (a run saved during them replays them when loaded): 2,000,000 × (1 + 49)
        // is allowed, one more pass is not.
        setParameter(c, "bac.model.epochs", "49");
        try {
            setParameter(c, "bac.model.epochs", "50");
            QFAIL("accepted");
        } catch (const ConfigError& e) {
            QVERIFY2(std::string(e.what()).find("102000000 pretraining steps") != std::string::npos, e.what());
        }
        QCOMPARE(c.levels[0].model.epochs, 49);
        Config h = configFromJson(nlohmann::json{{"hierarchy", {{"levels", 2}}}});
        setParameter(h, "bac.model.train_steps", "10000000");
        setParameter(h, "bac.model.epochs", "10000");
        QCOMPARE(h.levels[0].model.train_steps, 10000000);
        // A hierarchy's model phase keeps at most kMaxModelSamples for replay, however long it
        // runs: past the bound the saved state holds no more.
        setParameter(h, "phases.switching", "budget");
        setParameter(h, "bac.model.train_steps", "1000000");
        HierarchicalBac run(h, 1);
        const auto bound = static_cast<std::int64_t>(HierarchicalBac::kMaxModelSamples);
        const std::int64_t extra = 50000; // steps that end a trial store no sample
        for (std::int64_t k = 0; k < bound + extra; ++k)
            run.step();
        QCOMPARE(run.currentPhase().kind, PhaseKind::Model);
        const nlohmann::json st = run.saveState();
        QCOMPARE(static_cast<std::int64_t>(st.at("model_phase").at("train").size()), bound);
    }

    void referenceDocIsCurrent()
    {
        std::ifstream in(std::string(HBAC_SOURCE_DIR) + "/docs/preset-reference.md");
        std::stringstream ss;
        ss << in.rdbuf();
        QVERIFY2(ss.str() == presetReferenceMarkdown(),
                 "docs/preset-reference.md is stale: regenerate with "
                 "`hbac-cli keys --markdown > docs/preset-reference.md`");
        for (const auto& p : parameterTable()) {
            QVERIFY2(!p.doc.empty(), p.key.c_str());
            // A level's keys are documented once, as levels[i].*.
            const std::string shown = everyLevelKey(p.key);
            QVERIFY2(ss.str().find("`" + shown + "`") != std::string::npos, shown.c_str());
        }
    }
};

QTEST_GUILESS_MAIN(TestConfig)
#include "tst_config.moc"
