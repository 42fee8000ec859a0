// Results tables of the docs (hbac/ResultTable.hpp, `hbac-cli table`): every cell is what the
// sweep it names gives (compared with the grid sweep's own summary), the same for any number of
// threads, numbers printed as the docs print them, and a spec read strictly, each refusal naming
// the cell and the problem.
#include "hbac/GridSweep.hpp"
#include "hbac/ResultTable.hpp"
#include "hbac/Roles.hpp"
#include "hbac/SweepReport.hpp"

#include <nlohmann/json.hpp>

#include <QtTest>

#include <cmath>
#include <sstream>

using namespace hbac;
using json = nlohmann::json;

namespace {
const std::string kPresets = std::string(HBAC_SOURCE_DIR) + "/presets/";
const std::string kCase3 = "table1-case3-indirect-17hz.json";

/// A spec small enough for the suite: Table 1 case 3 on four seeds, with and without
/// failure-driven reinforcement, their ratio, a hierarchy's phase and the plant's time scales.
json smallSpec()
{
    return {{"seeds", {1, 4}},
            {"header", {"case", "eq. 22", "failure", "ratio", "top", "phase II"}},
            {"formats", {{"srn", "{sr} ({mean_trials:1})"}}},
            {"rows",
             {{"case 3", {{"preset", kCase3}, {"format", "srn"}},
               {{"preset", kCase3}, {"set", {"reinforcement.kind=failure"}}, {"format", "srn"}},
               {{"ratio", {2, 1}}, {"of", "mean_trials"}, {"digits", 3}},
               {{"preset", kCase3}, {"controls", {"top"}}, {"format", "{top_successes} {needing_top} {top_p}"}},
               "—"},
              {"Table 2", {{"roles", kCase3}, {"format", "{fast:3} {slow:3}"}}, "", "",
               {{"preset", "table2-indirect-erl.json"}, {"seeds", {1, 2}}, {"set", {"phases.top_max_trials=3"}},
                {"format", "{mean_plant_steps}"}},
               {{"preset", "table2-indirect-erl.json"}, {"seeds", {1, 2}}, {"set", {"phases.top_max_trials=3"}},
                {"format", "{phase2_trials:1}, {phase2_steps}, {phase2_successes}/{experiments}"}}}}}};
}

std::string table(const json& spec, int jobs = 2)
{
    return resultTable(spec, kPresets + "table.json", jobs);
}

std::string refusal(const json& spec)
{
    try {
        table(spec);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "accepted";
}

/// The cells of the Markdown table's row `r` (0: the header).
std::vector<std::string> cells(const std::string& markdown, int r)
{
    std::istringstream in(markdown);
    std::string line;
    for (int k = 0; std::getline(in, line); ++k)
        if (k == (r == 0 ? 0 : r + 1)) {
            std::vector<std::string> out;
            std::size_t at = 1;
            while (at < line.size()) {
                const auto bar = line.find(" |", at);
                std::string c = line.substr(at, bar - at);
                if (!c.empty() && c.front() == ' ')
                    c.erase(0, 1);
                out.push_back(c);
                at = bar + 2;
            }
            return out;
        }
    return {};
}

json sweep(const std::string& preset, std::vector<std::string> set, std::uint64_t last,
           std::vector<std::string> controls = {})
{
    GridSweepSpec spec;
    spec.preset = preset;
    spec.base = loadPreset(kPresets + preset);
    for (const auto& s : set)
        applyAssignment(spec.base, s);
    spec.firstSeed = 1;
    spec.lastSeed = last;
    spec.controls = std::move(controls);
    spec.plantSteps = true;
    return runGridSweep(spec, 2);
}
} // namespace

class TestResultTable : public QObject {
    Q_OBJECT

private slots:
    void numbersAsTheDocsPrintThem()
    {
        QCOMPARE(groupedNumber(120321.4), std::string("120,321"));
        QCOMPARE(groupedNumber(999.0), std::string("999"));
        QCOMPARE(groupedNumber(1000.0), std::string("1,000"));
        QCOMPARE(groupedNumber(1e6), std::string("1,000,000"));
        QCOMPARE(groupedNumber(0.905, 2), std::string("0.91"));
        QCOMPARE(groupedNumber(1234567.25, 1), std::string("1,234,567.2"));
        QCOMPARE(groupedNumber(-1234.6), std::string("\u22121,235"));
        QCOMPARE(groupedNumber(-0.001), std::string("0")); // no "−0"
        QCOMPARE(groupedNumber(12.0), std::string("12"));
    }

    void everyCellIsWhatItsSweepGives()
    {
        const std::string t = table(smallSpec());
        QCOMPARE(cells(t, 0), (std::vector<std::string>{"case", "eq. 22", "failure", "ratio", "top", "phase II"}));
        const json plain = sweep(kCase3, {}, 4);
        const json failure = sweep(kCase3, {"reinforcement.kind=failure"}, 4);
        const json top = sweep(kCase3, {}, 4, {"top"});
        auto srn = [](const json& s) {
            return std::to_string(s["successes"].get<int>()) + "/4 ("
                + groupedNumber(s["mean_trials_to_success"].get<double>(), 1) + ")";
        };
        const auto row = cells(t, 1);
        QCOMPARE(row.size(), std::size_t(6));
        QCOMPARE(row[0], std::string("case 3"));
        QCOMPARE(row[1], srn(plain));
        QCOMPARE(row[2], srn(failure));
        QCOMPARE(row[3], groupedNumber(failure["mean_trials_to_success"].get<double>()
                                           / plain["mean_trials_to_success"].get<double>(), 3));
        int needing = 0;
        for (const auto& r : top["runs"])
            needing += r["success"].get<bool>() && !r["controls"]["top"]["success"].get<bool>();
        QCOMPARE(row[4], std::to_string(top["paired"]["top"]["control"].get<int>()) + " " + std::to_string(needing) + " "
                             + formatP(top["paired"]["top"]["p"].get<double>()));
        QVERIFY(needing > 0); // the untrained network frozen does not balance: the count can fail
        QCOMPARE(row[5], std::string("—"));

        const auto second = cells(t, 2);
        const RoleEstimate e = estimateRoles(loadPreset(kPresets + kCase3), 1, 5000);
        QCOMPARE(second[1], groupedNumber(e.fastTime, 3) + " " + groupedNumber(e.slowTime, 3));
        QCOMPARE(second[2], std::string(""));
        const json h = sweep("table2-indirect-erl.json", {"phases.top_max_trials=3"}, 2);
        double plant = 0.0;
        int n = 0;
        for (const auto& r : h["runs"])
            if (r["success"].get<bool>()) {
                plant += r["plant_steps_to_success"].get<double>();
                ++n;
            }
        QCOMPARE(second[4], n ? groupedNumber(plant / n) : std::string("—"));
        const json& p2 = h["phases"][1];
        QCOMPARE(second[5], groupedNumber(p2["mean_trials"].get<double>(), 1) + ", "
                                + groupedNumber(p2["mean_steps"].get<double>()) + ", "
                                + std::to_string(p2["successes"].get<int>()) + "/2");
        // The same table for any number of threads.
        QCOMPARE(table(smallSpec(), 1), t);
    }

    void noSuccessPrintsItsOwnTemplate()
    {
        // Two trials of learning balance nothing for 20,000 steps: no mean to print, so "none"
        // is used, and without it the missing number is a dash.
        const json spec = {{"seeds", {1, 2}},
                           {"header", {"a", "b"}},
                           {"rows",
                            {{{{"preset", kCase3}, {"set", {"experiment.max_trials=2"}}, {"format", "{sr} ({mean_trials})"},
                               {"none", "{sr}, none"}},
                              {{"preset", kCase3}, {"set", {"experiment.max_trials=2"}}, {"format", "{sr} ({mean_trials})"}}}}}};
        const auto row = cells(table(spec), 1);
        QCOMPARE(row[0], std::string("0/2, none"));
        QCOMPARE(row[1], std::string("0/2 (—)"));
    }

    void aBadSpecIsRefusedByName()
    {
        auto with = [](const std::function<void(json&)>& edit) {
            json s = smallSpec();
            edit(s);
            return refusal(s);
        };
        auto says = [](const std::string& why, const std::string& what) {
            if (why.find(what) == std::string::npos)
                qWarning("%s", why.c_str());
            return why.find(what) != std::string::npos && why.find("table.json") != std::string::npos;
        };
        QVERIFY(says(refusal(json::array()), "expected a JSON object"));
        QVERIFY(says(with([](json& s) { s["colour"] = 1; }), "colour: unknown field"));
        QVERIFY(says(with([](json& s) { s.erase("header"); }), "header: missing"));
        QVERIFY(says(with([](json& s) { s["seeds"] = {5, 1}; }), "seeds: expected first <= last"));
        QVERIFY(says(with([](json& s) { s["rows"][0].erase(s["rows"][0].end() - 1); }), "rows[0]: expected 6 cells"));
        QVERIFY(says(with([](json& s) { s["rows"][0][1]["format"] = "{sr} {mean_trails}"; }),
                     "rows[0][1]: no field 'mean_trails'"));
        QVERIFY(says(with([](json& s) { s["rows"][0][1]["format"] = "{sr"; }), "rows[0][1]: a '{' without its '}'"));
        QVERIFY(says(with([](json& s) { s["rows"][0][1]["format"] = "{sr:9}"; }), "expected {field:D} with D in 0..6"));
        QVERIFY(says(with([](json& s) { s["rows"][0][1].erase("format"); }), "rows[0][1].format: missing"));
        QVERIFY(says(with([](json& s) { s["rows"][0][1]["set"] = {"bac.gama=0.9"}; }), "rows[0][1].preset.set[0]"));
        QVERIFY(says(with([](json& s) { s["rows"][0][1]["preset"] = "nowhere.json"; }), "rows[0][1].preset"));
        QVERIFY(says(with([](json& s) { s["rows"][0][1]["seed"] = 3; }), "rows[0][1].seed: unknown field"));
        QVERIFY(says(with([](json& s) { s["rows"][0][3]["ratio"] = {0, 1}; }), "rows[0][3].ratio: expected [I, J]"));
        QVERIFY(says(with([](json& s) { s["rows"][0][3]["ratio"] = {9, 1}; }), "rows[0][3].ratio: expected [I, J]"));
        QVERIFY(says(with([](json& s) { s["rows"][0][3]["of"] = "colour"; }), "no number 'colour'"));
        QVERIFY(says(with([](json& s) { s["rows"][0][4]["controls"] = {"sideways"}; }), "rows[0][4].controls"));
        QVERIFY(says(with([](json& s) { s["rows"][0][5] = 7; }), "rows[0][5]: expected a text or an object"));
        QVERIFY(says(with([](json& s) { s["rows"][0][5] = json::object(); }), "needs \"preset\""));
        QVERIFY(says(with([](json& s) { s["rows"] = json::array(); }), "rows: expected an array of 1 to 200 rows"));
        QVERIFY(says(with([](json& s) { s["rows"][1][1]["format"] = "{mean_trials}"; }), "no field 'mean_trials'"));
    }
};

QTEST_APPLESS_MAIN(TestResultTable)
#include "tst_resulttable.moc"
