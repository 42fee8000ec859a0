// The two-level BAC (Sec. 4): plan wiring, the explicit role (eq. 40), phases and their freezing,
// automatic switching, the period N, and a three-level stack.
#include "hbac/DirectBac.hpp"
#include "hbac/HierarchicalBac.hpp"
#include "hbac/Roles.hpp"
#include "hbac/StateJson.hpp"
#include "hbac/IndirectBac.hpp"

#include <nlohmann/json.hpp>

#include <QtTest>

#include <cmath>
#include <memory>
#include <optional>
#include <set>

using namespace hbac;

namespace {
constexpr int kStates = 4; ///< x, x_dot, theta, theta_dot: the inputs before the plans

Config preset(const char* name)
{
    return loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/" + name);
}

/// Runs until the phase index reaches `phase` (or the run finishes).
void runToPhase(HierarchicalBac& h, int phase)
{
    while (!h.finished() && h.phaseIndex() < phase)
        h.step();
}
} // namespace

class TestHierarchy : public QObject {
    Q_OBJECT
private slots:
    // hierarchy.roles = auto (Sec. 6): the cart-pole's time constants give the low level the role
    // Table 2 writes down, track_theta, so the low level's phases are Table 2's, step for step; the
    // high level sees the slow variables only (x, x_dot; theta and theta_dot are 0 in its inputs,
    // its model's samples and the frozen rollouts). The choice is read from the time constants,
    // not from the level's position.
    void rolesFoundFromTimeConstantsAreTable2s()
    {
        const Config automatic = preset("roles-auto.json");
        QVERIFY(automatic.hierarchy.roles == RoleChoice::Auto);
        QVERIFY(automatic.levels[0].role == LevelRole::Auto);
        QVERIFY(roleFromTimeConstants(automatic) == LevelRole::TrackTheta);
        HierarchicalBac a(automatic, 3), b(preset("table2-indirect-erl.json"), 3);
        QVERIFY(a.level(0).role == LevelRole::TrackTheta && a.level(1).role == LevelRole::External);
        QVERIFY((a.spec().levels[1].sees == std::array<bool, 4>{true, true, false, false}));
        QVERIFY((b.spec().levels[1].sees == std::array<bool, 4>{true, true, true, true}));
        {
            // In phases III and IV the high level's inputs and model samples carry no theta.
            HierarchicalBac h(automatic, 3);
            h.advancePhase();
            h.advancePhase();
            QCOMPARE(h.currentPhase().name, std::string("III"));
            bool tilted = false;
            for (int k = 0; k < 3000; ++k) {
                h.step();
                QCOMPARE(h.level(1).input(2), 0.0);
                QCOMPARE(h.level(1).input(3), 0.0);
                tilted = tilted || h.level(0).input(2) != 0.0;
            }
            QVERIFY(tilted); // the low level still sees the pole
            const auto kept = h.runState();
            for (const auto* set : {&kept.train, &kept.validation})
                for (const auto& m : *set)
                    QVERIFY(m.s(2) == 0.0 && m.s(3) == 0.0 && m.delta(2) == 0.0 && m.delta(3) == 0.0);
            QVERIFY(!kept.validation.empty());
            GaussianNet::Vector in(5);
            h.scaleForLevel(1, CartPoleState{1.0, 0.5, 0.1, 0.2}, in);
            QVERIFY(in(0) != 0.0 && in(1) != 0.0 && in(2) == 0.0 && in(3) == 0.0);
            h.scaleForLevel(0, CartPoleState{1.0, 0.5, 0.1, 0.2}, in);
            QVERIFY(in(2) != 0.0 && in(3) != 0.0);
        }
        for (int k = 0; k < 30000; ++k) {
            a.step();
            b.step();
        }
        QCOMPARE(a.state().theta, b.state().theta);
        QCOMPARE(a.state().x, b.state().x);
        // The role is read from the time constants, not from the level's position: a plant whose
        // pole and cart do not separate is refused with roles = auto, on the edit, naming the key
        // (an explicit role takes the same plant), and the run is never built.
        Config flat = automatic;
        try {
            applyAssignment(flat, "plant.gravity=0"); // nothing falls: every mode is as slow as the cart's
            QFAIL("a plant without fast variables was given a role");
        } catch (const ConfigError& e) {
            QVERIFY2(QString(e.what()).contains("hierarchy.roles"), e.what());
        }
        QVERIFY(flat.plant.gravity > 0.0); // the refused edit left it as it was
        flat.plant.gravity = 0.0;
        QVERIFY_THROWS_EXCEPTION(ConfigError, HierarchicalBac(flat, 3));
        Config explicitRole = preset("table2-indirect-erl.json");
        applyAssignment(explicitRole, "plant.gravity=0");
        QCOMPARE(explicitRole.plant.gravity, 0.0);
    }

    void planIsWiredToActionAndCriticNotModel()
    {
        HierarchicalBac h(preset("table2-indirect-erl.json"), 1);
        QCOMPARE(h.levelCount(), 2);
        auto& ll = static_cast<IndirectBac&>(*h.level(0).bac);
        auto& hl = static_cast<IndirectBac&>(*h.level(1).bac);
        QCOMPARE(ll.action().net().inputs(), 5); // state + plan
        QCOMPARE(ll.critic().net().inputs(), 5);
        QCOMPARE(ll.model().states(), 4); // state + own action, no plan
        QCOMPARE(ll.model().actions(), 1);
        QCOMPARE(ll.model().net().inputs(), 5);
        QCOMPARE(hl.action().net().inputs(), 4);
        QCOMPARE(hl.critic().net().inputs(), 4);
        // The plan input really changes what the low level does.
        GaussianNet::Vector in = GaussianNet::Vector::Zero(5);
        const double a0 = ll.action().compute(in)(0);
        in(4) = 0.8;
        QVERIFY(std::abs(ll.action().compute(in)(0) - a0) > 1e-6);

        Config d = preset("table2-direct-erl.json");
        HierarchicalBac hd(d, 1);
        auto& lld = static_cast<DirectBac&>(*hd.level(0).bac);
        QCOMPARE(lld.action().net().inputs(), 5);
        QCOMPARE(lld.critic().net().inputs(), 6); // state + plan + action
        QVERIFY(hd.level(0).model() == nullptr);
    }

    void lowLevelCostIsEq40WithThePlanInForce()
    {
        HierarchicalBac h(preset("table2-indirect-erl.json"), 2);
        QVERIFY(h.level(0).role == LevelRole::TrackTheta);
        QVERIFY(h.level(1).role == LevelRole::External);
        const double deg = M_PI / 180.0;
        h.level(1).action(0) = 0.5; // the plan asks for 0.5 * 4 deg
        QVERIFY(std::abs(h.planTarget(0) - 2.0 * deg) < 1e-15);
        CartPoleState s;
        s.theta = 2.0 * deg;
        QVERIFY(std::abs(h.roleCost(0, s)) < 1e-30);
        s.theta = 0.0;
        QVERIFY(std::abs(h.roleCost(0, s) - (2.0 / 12.0) * (2.0 / 12.0)) < 1e-15);
        s.x = 1.2; // the explicit role ignores the cart; the high level pays eq. 22
        QVERIFY(std::abs(h.roleCost(0, s) - (2.0 / 12.0) * (2.0 / 12.0)) < 1e-15);
        QVERIFY(std::abs(h.roleCost(1, s) - 0.5) < 1e-15);
    }

    void periodNIsRespected()
    {
        Config c = preset("table2-indirect-erl.json");
        c.hierarchy.periods[0] = 10;
        HierarchicalBac h(c, 3);
        QCOMPARE(h.level(1).period, 10);
        runToPhase(h, 1); // phase II: random plans from above, every N steps
        int changes = 0, boundaries = 0;
        double plan = h.level(1).action(0);
        for (int k = 0; k < 3000 && h.phaseIndex() == 1; ++k) {
            const int t = h.stepInTrial();
            h.step();
            const double now = h.level(1).action(0);
            if (t % 10 == 0)
                ++boundaries;
            if (now != plan) {
                ++changes;
                QVERIFY2(t % 10 == 0, qPrintable(QString("plan changed at step %1").arg(t)));
            }
            plan = now;
        }
        QVERIFY(boundaries > 50);
        QVERIFY(changes > boundaries * 9 / 10);
    }

    void phasesFreezeWhatTheyTrained()
    {
        Config c = preset("table2-indirect-erl.json");
        HierarchicalBac h(c, 4);
        auto& ll = static_cast<IndirectBac&>(*h.level(0).bac);
        auto& hl = static_cast<IndirectBac&>(*h.level(1).bac);
        QCOMPARE(h.currentPhase().name, std::string("I"));
        const auto llModel0 = ll.model().net().weights().W;
        for (int i = 0; i < 2000; ++i)
            h.step();
        QVERIFY(ll.model().net().weights().W != llModel0); // phase I trains the LL model
        h.advancePhase();
        QCOMPARE(h.currentPhase().name, std::string("II"));
        QCOMPARE(h.phases()[0].endedBy, std::string("caller"));
        const auto llModel = ll.model().net().weights().W;
        const auto llAction0 = ll.action().net().weights().W;
        for (int i = 0; i < 3000; ++i)
            h.step();
        QVERIFY(ll.model().net().weights().W == llModel);
        QVERIFY(ll.action().net().weights().W != llAction0); // phase II trains the LL action
        runToPhase(h, 2); // let the low level learn to track before its weights are frozen
        QCOMPARE(h.currentPhase().name, std::string("III"));
        const auto llAction = ll.action().net().weights().W;
        const auto llCritic = ll.critic().net().weights().V;
        const auto hlModel0 = hl.model().net().weights().W;
        const auto hlAction0 = hl.action().net().weights().W;
        for (int i = 0; i < 30000; ++i)
            h.step();
        QVERIFY(hl.model().net().weights().W != hlModel0);
        QVERIFY(hl.action().net().weights().W == hlAction0);
        h.advancePhase();
        QCOMPARE(h.currentPhase().name, std::string("IV"));
        const auto hlModel = hl.model().net().weights().W;
        for (int i = 0; i < 5000 && !h.finished(); ++i)
            h.step();
        QVERIFY(hl.model().net().weights().W == hlModel);
        QVERIFY(hl.action().net().weights().W != hlAction0);
        QVERIFY(ll.action().net().weights().W == llAction);
        QVERIFY(ll.critic().net().weights().V == llCritic);
        QVERIFY(h.phases()[3].steps > 0);
    }

    void topPolicyControlsHoldTheTopLevel_data()
    {
        QTest::addColumn<QString>("policy");
        for (const char* p : {"zero", "frozen", "random"})
            QTest::newRow(p) << p;
    }

    void topPolicyControlsHoldTheTopLevel()
    {
        // In its control phase the top level acts by the policy and never learns: zero gives a
        // plan of exactly 0 at every step, frozen the initial network's noise-free output,
        // random uniform plans in [-plan_range, plan_range]. The levels below run as trained.
        QFETCH(QString, policy);
        Config c = preset("table2-indirect-erl.json");
        setParameter(c, "phases.top_policy", policy.toStdString());
        HierarchicalBac h(c, 3);
        const Level& top = h.level(1);
        const auto action0 = top.bac->actionNetwork().net().weights().W;
        const auto critic0 = top.bac->criticNetwork().net().weights().V;
        for (int p = 0; p < 3; ++p) {
            for (int i = 0; i < 3000; ++i)
                h.step();
            h.advancePhase();
        }
        QCOMPARE(h.currentPhase().name, std::string("IV"));
        std::set<double> plans;
        for (int i = 0; i < 20000 && !h.finished(); ++i) {
            h.step();
            const double y = top.action(0);
            plans.insert(y);
            if (policy == "zero")
                QCOMPARE(y, 0.0);
            else if (policy == "random")
                QVERIFY(std::abs(y) <= c.phases.plan_range);
        }
        QVERIFY(top.bac->actionNetwork().net().weights().W == action0);
        QVERIFY(top.bac->criticNetwork().net().weights().V == critic0);
        QVERIFY(!top.bac->actionLearning && !top.bac->criticLearning);
        if (policy == "zero")
            QCOMPARE(plans.size(), std::size_t(1));
        else
            QVERIFY(plans.size() > 10); // it still acts, decision after decision
        if (policy == "frozen") { // noise-free: the initial network's output at the last input
            HierarchicalBac fresh(c, 3);
            const auto& y = fresh.level(1).bac->act(top.input, *std::make_unique<Rng>(1), false);
            QCOMPARE(y(0), top.action(0));
        }
    }

    /// What each level does, phase by phase, of a three-level run (Table 2's phases, one level
    /// higher) and of a single level, for every phases.top_policy and phases.zero_level = 2; the
    /// run's levels take it from conductOf as each phase starts, and the judged policy too.
    // The run's spec, for one to six levels of either form: two phases a level bottom-up for the
    // Indirect form (model, control), one for the Direct form, one "learning" phase for a single
    // level; each level decides every product-of-the-periods-below steps, takes the plans of the
    // level above and gives hierarchy.plans of them (the force at level 1); the engine's levels
    // and phase records are the spec's.
    void specListsTheLevelsAndPhasesForAnyDepth()
    {
        for (const Architecture form : {Architecture::Indirect, Architecture::Direct})
            for (int n = 1; n <= kMaxLevels; ++n) {
                Config c;
                c.architecture = form;
                setParameter(c, "hierarchy.levels", std::to_string(n));
                setParameter(c, "hierarchy.plans", n > 3 ? "2" : "1");
                for (int i = 0; i + 1 < n; ++i)
                    setParameter(c, "hierarchy.periods[" + std::to_string(i) + "]", std::to_string(2 + i));
                const RunSpec spec = specOf(c);
                const QString what = QString("%1 levels, %2").arg(n).arg(form == Architecture::Direct ? "direct" : "indirect");
                QVERIFY2(static_cast<int>(spec.levels.size()) == n, qPrintable(what));
                int period = 1;
                for (int i = 0; i < n; ++i) {
                    const LevelSpec& L = spec.levels[static_cast<std::size_t>(i)];
                    QCOMPARE(L.period, period);
                    period *= i + 1 < n ? 2 + i : 1;
                    QCOMPARE(L.plans, i + 1 < n ? c.hierarchy.plans : 0);
                    QCOMPARE(L.actions, i == 0 ? 1 : c.hierarchy.plans);
                    QVERIFY(L.role != LevelRole::Auto);
                    QVERIFY((L.sees == std::array<bool, 4>{true, true, true, true}));
                }
                QVERIFY(spec.levels.back().role == LevelRole::External);
                const int perLevel = form == Architecture::Indirect ? 2 : 1;
                QCOMPARE(static_cast<int>(spec.phases.size()), n == 1 ? 1 : perLevel * n);
                if (n == 1) {
                    QCOMPARE(spec.phases[0].name, std::string("learning"));
                } else {
                    const char* roman[] = {"I", "II", "III", "IV", "V", "VI", "VII", "VIII", "IX", "X", "XI", "XII"};
                    for (std::size_t k = 0; k < spec.phases.size(); ++k) {
                        QCOMPARE(spec.phases[k].name, std::string(roman[k]));
                        QCOMPARE(spec.phases[k].level, static_cast<int>(k) / perLevel);
                        QVERIFY(spec.phases[k].kind == (form == Architecture::Indirect && k % 2 == 0 ? PhaseKind::Model : PhaseKind::Control));
                    }
                }
                const HierarchicalBac h(c, 1, false);
                QCOMPARE(h.levelCount(), n);
                QCOMPARE(h.phases().size(), spec.phases.size());
                for (std::size_t k = 0; k < spec.phases.size(); ++k)
                    QVERIFY(h.phases()[k].name == spec.phases[k].name && h.phases()[k].level == spec.phases[k].level
                            && h.phases()[k].kind == spec.phases[k].kind);
                for (int i = 0; i < n; ++i) {
                    const Level& L = h.level(i);
                    const LevelSpec& S = h.spec().levels[static_cast<std::size_t>(i)];
                    QVERIFY(L.period == S.period && L.plans == S.plans && L.actions == S.actions && L.role == S.role);
                    QCOMPARE(static_cast<int>(L.input.size()), 4 + S.plans);
                    QCOMPARE(static_cast<int>(L.action.size()), S.actions);
                }
            }
    }

    void conductOfEachLevelInEachPhase()
    {
        using C = Conduct;
        Config c = preset("three-level-cascade.json");
        auto row = [&](const Phase& ph) {
            std::vector<C> r;
            for (int i = 0; i < 3; ++i)
                r.push_back(conductOf(c, 3, &ph, i));
            return r;
        };
        auto phase = [](int level, PhaseKind kind) {
            Phase ph;
            ph.level = level;
            ph.kind = kind;
            return ph;
        };
        const Phase model1 = phase(0, PhaseKind::Model), control1 = phase(0, PhaseKind::Control),
                    model2 = phase(1, PhaseKind::Model), control2 = phase(1, PhaseKind::Control),
                    control3 = phase(2, PhaseKind::Control);
        QVERIFY((row(model1) == std::vector<C>{C::ModelProbe, C::RandomPlan, C::RandomPlan}));
        QVERIFY((row(control1) == std::vector<C>{C::Learn, C::RandomPlan, C::RandomPlan}));
        QVERIFY((row(model2) == std::vector<C>{C::Act, C::ModelProbe, C::RandomPlan}));
        QVERIFY((row(control2) == std::vector<C>{C::Act, C::Learn, C::RandomPlan}));
        const std::pair<const char*, C> held[] = {
            {"learn", C::Learn}, {"zero", C::Zero}, {"frozen", C::Act}, {"random", C::RandomPlan}};
        for (const auto& [policy, top] : held) {
            setParameter(c, "phases.top_policy", policy);
            QVERIFY((row(control3) == std::vector<C>{C::Act, C::Act, top}));
            QVERIFY((row(control2) == std::vector<C>{C::Act, C::Learn, C::RandomPlan}));
            // Judged, nothing learns; a held top level acts as it ran.
            QVERIFY(conductOf(c, 3, nullptr, 0) == C::Act && conductOf(c, 3, nullptr, 1) == C::Act);
            QVERIFY(conductOf(c, 3, nullptr, 2) == (top == C::Learn ? C::Act : top));
            // A single level held as a control draws forces, not plans.
            QVERIFY(conductOf(c, 1, &control1, 0) == (top == C::RandomPlan ? C::RandomForce : top));
        }
        setParameter(c, "phases.top_policy", "learn");
        setParameter(c, "phases.zero_level", "2");
        QVERIFY((row(control3) == std::vector<C>{C::Act, C::Zero, C::Learn}));
        QVERIFY((row(control2) == std::vector<C>{C::Act, C::Learn, C::RandomPlan}));
        QVERIFY(conductOf(c, 3, nullptr, 1) == C::Zero);
        // The engine's levels hold the conduct of the phase under way, also after a state is put back.
        HierarchicalBac h(c, 3);
        for (int p = 0; p < 5; ++p)
            h.advancePhase();
        QCOMPARE(h.currentPhase().name, std::string("VI"));
        HierarchicalBac back(c, 3);
        back.restoreState(h.saveState());
        for (int i = 0; i < 3; ++i) {
            QVERIFY(h.level(i).conduct == conductOf(c, 3, &h.currentPhase(), i));
            QVERIFY(back.level(i).conduct == h.level(i).conduct);
        }
        // A run stopped by its step budget in phase I rests in the last phase, with its conduct,
        // as a copy restored from its state has.
        setParameter(c, "experiment.max_steps", "500");
        HierarchicalBac stopped(c, 3);
        while (!stopped.finished())
            stopped.step();
        QCOMPARE(stopped.currentPhase().name, std::string("VI"));
        QCOMPARE(stopped.phases().front().endedBy, std::string("step limit"));
        HierarchicalBac copy(c, 3);
        copy.restoreState(stopped.saveState());
        for (int i = 0; i < 3; ++i) {
            QVERIFY(stopped.level(i).conduct == conductOf(c, 3, &stopped.phases().back(), i));
            QVERIFY(copy.level(i).conduct == stopped.level(i).conduct);
        }
    }

    void zeroLevelHoldsAMiddleLevel()
    {
        // phases.zero_level = 2 in the three-level cascade: in phase VI level 2's plan to level 1
        // is exactly 0 at every step while level 3 still learns; before phase VI level 2 is
        // untouched. Only a level between the lowest and the top can be held.
        auto errorOf = [](auto f) {
            try {
                f();
            } catch (const ConfigError& e) {
                return std::string(e.what());
            }
            return std::string();
        };
        Config c = preset("three-level-cascade.json");
        QCOMPARE(c.hierarchy.levels, 3);
        setParameter(c, "phases.zero_level", "2");
        HierarchicalBac h(c, 4);
        HierarchicalBac free(preset("three-level-cascade.json"), 4);
        QCOMPARE(h.level(1).period, 40);
        QCOMPARE(h.level(2).period, 200); // N * N_2 = 40 * 5
        // Phases I-V (each ended by its criterion or after 4,000 steps): the two runs are one.
        while (h.currentPhase().name != "VI") {
            const int phase = h.phaseIndex();
            for (int i = 0; i < 4000 && h.phaseIndex() == phase; ++i) {
                h.step();
                free.step();
                QVERIFY2(h.level(1).action(0) == free.level(1).action(0), qPrintable(QString("phase %1 step %2").arg(phase).arg(i)));
            }
            QCOMPARE(free.phaseIndex(), h.phaseIndex());
            if (h.phaseIndex() == phase) {
                h.advancePhase();
                free.advancePhase();
            }
        }
        QCOMPARE(h.currentPhase().name, std::string("VI"));
        QVERIFY(h.level(2).bac->actionLearning);
        const auto critic0 = h.level(2).bac->criticNetwork().net().weights().V;
        std::set<double> top;
        for (int i = 0; i < 20000 && !h.finished(); ++i) {
            h.step();
            QCOMPARE(h.level(1).action(0), 0.0);
            QCOMPARE(h.planTarget(0), 0.0);
            top.insert(h.level(2).action(0));
        }
        QVERIFY(top.size() > 10); // level 3 goes on deciding
        QVERIFY(!(h.level(2).bac->criticNetwork().net().weights().V == critic0)); // and learning
        for (const char* bad : {"1", "3"}) {
            Config b = preset("three-level-cascade.json");
            const std::string e = errorOf([&] { setParameter(b, "phases.zero_level", bad); });
            QVERIFY2(e.find("phases.zero_level") != std::string::npos && e.find("top_policy") != std::string::npos, e.c_str());
        }
        Config two = preset("table2-indirect-erl.json");
        QVERIFY(!errorOf([&] { setParameter(two, "phases.zero_level", "2"); }).empty());
    }

    void responseDiversityMeasuresTheResponses()
    {
        // Level 1's response diversity (n_p > 1): in [0, 1], one per trial, the same whenever it
        // is measured on the same weights, and measuring it leaves the run as it was; a plan whose
        // second component's weights are a multiple of the first's has none (the same response
        // trajectory), independent columns some; one component has none to measure (NaN).
        Config c = preset("ri-two-plans.json");
        setParameter(c, "bac.action.init.plan_weight", "1");
        HierarchicalBac a(c, 5), b(c, 5);
        a.advancePhase(); // phase II, the low level learning under random plans
        b.advancePhase();
        for (int i = 0; i < 3000; ++i) {
            a.step();
            b.step();
            if (i % 97 == 0) {
                const double d = a.responseDiversity();
                QVERIFY2(d >= 0.0 && d <= 1.0, qPrintable(QString::number(d)));
                QCOMPARE(a.responseDiversity(), d);
            }
        }
        QCOMPARE(nlohmann::json(a.runState()).dump(), nlohmann::json(b.runState()).dump());
        QCOMPARE(a.trialDiversities().size(), static_cast<std::size_t>(a.totalTrials()));
        QVERIFY(a.totalTrials() > 3);
        for (double d : a.trialDiversities())
            QVERIFY(d >= 0.0 && d <= 1.0);
        auto& W = a.level(0).bac->actionNetwork().net().weights().W;
        QVERIFY(a.responseDiversity() > 0.01);
        W.col(5) = W.col(4); // Y_2 acts exactly as Y_1
        QCOMPARE(a.responseDiversity(), 0.0);
        W.col(5) = -W.col(4); // as -Y_1: the same trajectory, reversed
        QCOMPARE(a.responseDiversity(), 0.0);
        HierarchicalBac one(preset("ri-balance.json"), 5);
        QVERIFY(std::isnan(one.responseDiversity()));
        // A saved run of an earlier build, without the record, loads with it unmeasured.
        nlohmann::json old = b.saveState();
        old.erase("trial_diversity");
        HierarchicalBac c2(c, 5);
        c2.restoreState(old);
        QCOMPARE(c2.trialDiversities().size(), static_cast<std::size_t>(b.totalTrials()));
        QVERIFY(std::isnan(c2.trialDiversities().front()));
        nlohmann::json bad = b.saveState();
        bad["trial_diversity"][0] = 1.5;
        try {
            c2.restoreState(bad);
            QFAIL("a diversity above 1 was loaded");
        } catch (const StateError& e) {
            QVERIFY2(QString(e.what()).contains("trial_diversity[0]"), e.what());
        }
    }

    void heldLevelsAreJudgedHeld()
    {
        // experiment.success = policy judges a control as it runs: a level held at zero gives
        // 0 in the frozen rollouts too. The same run with the held level's output weights set to
        // 0 (so that its network gives exactly 0) evaluates the same.
        struct Case {
            const char* preset;
            const char* key;
            const char* value;
            int held; // 0-based
        };
        for (const Case& k : {Case{"table2-indirect-erl.json", "phases.top_policy", "zero", 1},
                              Case{"three-level-cascade.json", "phases.zero_level", "2", 1}}) {
            Config c = preset(k.preset);
            setParameter(c, k.key, k.value);
            HierarchicalBac held(c, 2), zeroed(preset(k.preset), 2);
            const std::string last = held.phases().back().name;
            while (held.currentPhase().name != last) {
                held.advancePhase();
                zeroed.advancePhase();
            }
            auto& w = zeroed.level(k.held).bac->actionNetwork().net().weights();
            w.V.setZero();
            w.c.setZero();
            const PolicyEvaluation a = evaluatePolicy(held, 3, 400, 9), b = evaluatePolicy(zeroed, 3, 400, 9);
            QCOMPARE(a.meanSteps, b.meanSteps);
            QCOMPARE(a.meanAbsX, b.meanAbsX);
            QCOMPARE(a.meanAbsThetaDeg, b.meanAbsThetaDeg);
        }
    }

    void aSingleLevelControlDoesNotLearn()
    {
        // For one level the top level is the level itself: zero applies no force, frozen acts
        // with the untrained network; neither learns.
        for (const char* policy : {"zero", "frozen"}) {
            Config c = preset("table1-case4-direct-50hz.json");
            setParameter(c, "phases.top_policy", policy);
            HierarchicalBac e(c, 2);
            const auto w0 = e.level(0).bac->actionNetwork().net().weights().W;
            for (int i = 0; i < 3000 && !e.finished(); ++i) {
                const StepInfo& s = e.step();
                if (std::string(policy) == "zero")
                    QCOMPARE(s.force, 0.0);
            }
            QVERIFY(e.level(0).bac->actionNetwork().net().weights().W == w0);
            QVERIFY(e.totalTrials() > 10);
        }
    }

    void balanceRoleCostsThePoleOnly()
    {
        // bac.role = balance: r = (theta / theta_r)^2 whatever the cart does and the plan asks.
        Config c = preset("ri-balance.json");
        HierarchicalBac h(c, 1);
        QVERIFY(h.level(0).role == LevelRole::Balance);
        const double thetaR = c.reinforcement.theta_range_deg * M_PI / 180.0;
        for (double x : {-2.0, 0.0, 1.5})
            for (double xdot : {-1.0, 0.0, 2.0})
                for (double theta : {-0.1, 0.0, 0.05}) {
                    const CartPoleState s{x, xdot, theta, 0.3};
                    QCOMPARE(h.roleCost(0, s), (theta / thetaR) * (theta / thetaR));
                }
        // And so do the steps of a run in phase II, under random plans.
        for (int p = 0; p < 1; ++p) {
            for (int i = 0; i < 3000; ++i)
                h.step();
            h.advancePhase();
        }
        QCOMPARE(h.currentPhase().name, std::string("II"));
        for (int i = 0; i < 3000; ++i) {
            const StepInfo& s = h.step();
            const double e = s.state.theta / thetaR;
            QCOMPARE(s.reinforcement, e * e);
        }
    }

    void planWeightZeroGivesThePlanNoInfluenceAtFirst()
    {
        // bac.action.init.plan_weight = 0: the low level's action network starts with no weight
        // on its plan input, and every other weight is what it is without the key.
        Config with = preset("table2-indirect-erl.json"), without = with;
        setParameter(with, "bac.action.init.plan_weight", "0");
        HierarchicalBac a(with, 5), b(without, 5);
        const auto& wa = a.level(0).bac->actionNetwork().net().weights();
        const auto& wb = b.level(0).bac->actionNetwork().net().weights();
        QCOMPARE(wa.W.cols(), Eigen::Index(kStates + 1));
        QVERIFY(wa.W.col(kStates).isZero(0.0));
        QVERIFY(!wb.W.col(kStates).isZero(0.0));
        QVERIFY(wa.W.leftCols(kStates) == wb.W.leftCols(kStates));
        QVERIFY(wa.V == wb.V && wa.b == wb.b);
        QVERIFY(a.level(1).bac->actionNetwork().net().weights().W == b.level(1).bac->actionNetwork().net().weights().W);
        // A plan weight of its own: the same draws, rescaled to [-pw, pw].
        setParameter(with, "bac.action.init.plan_weight", "2");
        HierarchicalBac d(with, 5);
        const double a0 = without.levels[0].action.init.input_weight;
        const auto& wd = d.level(0).bac->actionNetwork().net().weights();
        for (Eigen::Index j = 0; j < wd.W.rows(); ++j)
            QVERIFY(std::abs(wd.W(j, kStates) - wb.W(j, kStates) * 2.0 / a0) < 1e-15);
    }

    void automaticSwitchingOnASeededRun()
    {
        const Config c = preset("table2-indirect-erl.json");
        QVERIFY(c.phases.switching == PhaseSwitching::Auto);
        HierarchicalBac h(c, 1);
        runToPhase(h, 2);
        const auto& p = h.phases();
        QCOMPARE(p[0].endedBy, std::string("criterion")); // validation error stopped improving
        QVERIFY(p[0].steps < c.levels[0].model.train_steps);
        QVERIFY(p[0].modelError < 0.05);
        QCOMPARE(p[1].endedBy, std::string("criterion")); // K tracking trials in a row
        QVERIFY(p[1].success);
        QVERIFY(p[1].trials < c.phases.control_budget_trials);
    }

    void budgetSwitchingStopsAtTheBudget()
    {
        Config c = preset("table2-indirect-erl.json");
        c.phases.switching = PhaseSwitching::Budget;
        c.levels[0].model.train_steps = 3000;
        c.phases.control_budget_trials = 25;
        HierarchicalBac h(c, 5);
        runToPhase(h, 2);
        QCOMPARE(h.phases()[0].steps, std::int64_t(3000));
        QCOMPARE(h.phases()[0].endedBy, std::string("budget"));
        QCOMPARE(h.phases()[1].trials, 25);
        QCOMPARE(h.phases()[1].endedBy, std::string("budget"));
    }

    // experiment.max_steps ends a hierarchy where the budget falls: inside a trial of any phase or
    // on the step that ends one. The run is then finished, in its last phase, unsuccessful; the
    // phase it was in and every later one say "step limit"; its state saves and loads (the
    // invariants of a finished run hold) and the run up to the budget is the unbudgeted run's.
    void stepBudgetEndsAHierarchyInItsPhase()
    {
        const Config free = preset("table2-indirect-erl.json");
        HierarchicalBac straight(free, 3);
        std::vector<std::int64_t> budgets, trialEnds;
        std::vector<std::int64_t> phaseStart(straight.phases().size(), -1);
        std::int64_t steps = 0;
        while (!straight.finished() && straight.phaseIndex() < 3) {
            const int before = straight.phaseIndex();
            const bool ended = straight.step().trialEnded;
            ++steps;
            if (ended && straight.phaseIndex() == before && trialEnds.size() < 3 && before == 1)
                trialEnds.push_back(steps);
            if (straight.phaseIndex() != before)
                phaseStart[static_cast<std::size_t>(straight.phaseIndex())] = steps;
        }
        QVERIFY(phaseStart[3] > 0);
        // Inside phases I, II and III, at the first step of phase IV, inside it, and on the
        // step that ends a trial of phase II.
        budgets = {1, phaseStart[1] / 2, (phaseStart[1] + phaseStart[2]) / 2,
                   (phaseStart[2] + phaseStart[3]) / 2, phaseStart[3] + 1, phaseStart[3] + 5000,
                   trialEnds.at(2)};
        for (const std::int64_t budget : budgets) {
            Config c = free;
            c.experiment.max_steps = static_cast<int>(budget);
            validate(c);
            HierarchicalBac h(c, 3);
            HierarchicalBac reference(free, 3);
            std::int64_t n = 0;
            while (!h.finished()) {
                const auto& a = h.step();
                const auto& b = reference.step();
                QCOMPARE(a.state.x, b.state.x);
                QCOMPARE(a.action, b.action);
                ++n;
            }
            QCOMPARE(n, budget);
            const auto r = h.result();
            QVERIFY(!r.success);
            QCOMPARE(r.steps, budget);
            QCOMPARE(h.phaseIndex(), static_cast<int>(r.phases.size()) - 1);
            int cut = 0;
            while (cut < static_cast<int>(r.phases.size()) && r.phases[static_cast<std::size_t>(cut)].endedBy != "step limit")
                ++cut;
            QVERIFY2(cut < static_cast<int>(r.phases.size()), std::to_string(budget).c_str());
            QVERIFY(budget > (cut == 0 ? 0 : phaseStart[static_cast<std::size_t>(cut)] - 1));
            for (std::size_t k = static_cast<std::size_t>(cut); k < r.phases.size(); ++k) {
                QCOMPARE(r.phases[k].endedBy, std::string("step limit"));
                QVERIFY(!r.phases[k].success);
                if (k > static_cast<std::size_t>(cut))
                    QCOMPARE(r.phases[k].steps, std::int64_t(0));
            }
            // The cut trial is recorded after those the unbudgeted run had recorded by then.
            std::vector<int> expected = reference.result().trialSteps;
            if (reference.runState().stepInTrial > 0)
                expected.push_back(reference.runState().stepInTrial);
            QCOMPARE(r.trialSteps, expected);
            QCOMPARE(r.trials, static_cast<int>(expected.size()));
            HierarchicalBac loaded(c, 3);
            loaded.setRunState(nlohmann::json(h.runState()).get<RunState>());
            QVERIFY(loaded.finished());
            QCOMPARE(nlohmann::json(loaded.runState()).dump(), nlohmann::json(h.runState()).dump());
        }
    }

    void resultListsEveryPhase()
    {
        Config c = preset("table2-direct-erl.json");
        c.phases.control_budget_trials = 5;
        c.phases.top_max_trials = 5;
        HierarchicalBac h(c, 6);
        h.run();
        const auto r = h.result();
        QCOMPARE(r.phases.size(), std::size_t(2));
        QCOMPARE(r.phases[0].name, std::string("I"));
        QCOMPARE(r.phases[1].name, std::string("II"));
        QCOMPARE(r.phases[1].trials, 5);
        QCOMPARE(r.success, r.phases.back().success);
        QCOMPARE(r.steps, r.phases[0].steps + r.phases[1].steps);
        QCOMPARE(r.trials, r.phases[0].trials + r.phases[1].trials);
    }

    void threeLevelsAreAConfigurationChange()
    {
        Config c = preset("table2-indirect-erl.json");
        c.hierarchy.levels = 3;
        c.hierarchy.periods[0] = 5;
        HierarchicalBac h(c, 7);
        QCOMPARE(h.levelCount(), 3);
        QCOMPARE(h.phases().size(), std::size_t(6));
        QCOMPARE(h.phases()[5].name, std::string("VI"));
        QCOMPARE(h.level(2).period, 25); // hierarchy.periods[1] = 0: N * N
        QVERIFY(h.level(1).role == LevelRole::TrackXDot);
        QVERIFY(h.level(2).role == LevelRole::External);
        QCOMPARE(static_cast<IndirectBac&>(*h.level(1).bac).action().net().inputs(), 5);
        QCOMPARE(static_cast<IndirectBac&>(*h.level(2).bac).action().net().inputs(), 4);
        for (int p = 0; p < 5; ++p) {
            for (int i = 0; i < 2000 && !h.finished(); ++i)
                h.step();
            h.advancePhase();
        }
        QCOMPARE(h.currentPhase().name, std::string("VI"));
        for (int i = 0; i < 2000 && !h.finished(); ++i)
            h.step();
        QVERIFY(h.phases()[5].steps > 0);
    }

    void sixLevelsRunEveryPhaseAndResumeExactly()
    {
        // The most levels a configuration takes: each a phase for its model and one for its
        // control, named I-XII, each level slower than the one below by its own period.
        Config c = preset("table2-indirect-erl.json");
        setParameter(c, "hierarchy.levels", "6");
        const int periods[] = {4, 3, 2, 0, 2};
        for (int k = 0; k < 5; ++k)
            setParameter(c, "hierarchy.periods[" + std::to_string(k) + "]", std::to_string(periods[k]));
        setParameter(c, "phases.zero_level", "4");
        for (int i = 0; i < 6; ++i)
            setParameter(c, "levels[" + std::to_string(i) + "].model.train_steps", "300");
        setParameter(c, "phases.switching", "budget");
        setParameter(c, "phases.control_budget_trials", "3");
        setParameter(c, "phases.top_max_trials", "3");
        HierarchicalBac h(c, 11);
        QCOMPARE(h.levelCount(), 6);
        QCOMPARE(h.phases().size(), std::size_t(12));
        QCOMPARE(h.phases()[11].name, std::string("XII"));
        QCOMPARE(h.phases()[11].level, 5);
        const int want[] = {1, 4, 12, 24, 96, 192}; // the fourth period 0 takes the first, 4
        for (int i = 0; i < 6; ++i)
            QCOMPARE(h.level(i).period, want[i]);
        QVERIFY(h.level(0).role == LevelRole::TrackTheta);
        for (int i = 1; i < 5; ++i)
            QVERIFY(h.level(i).role == LevelRole::TrackXDot);
        QVERIFY(h.level(5).role == LevelRole::External);
        QCOMPARE(static_cast<IndirectBac&>(*h.level(5).bac).action().net().inputs(), 4);
        QCOMPARE(static_cast<IndirectBac&>(*h.level(4).bac).action().net().inputs(), 5);
        // Run to the end, saving in the middle of phase X; the resumed run is the same run.
        std::optional<nlohmann::json> saved;
        std::int64_t savedAt = 0, k = 0;
        std::vector<std::string> seen;
        while (!h.finished() && k < 2000000) {
            h.step();
            ++k;
            if (seen.empty() || seen.back() != h.currentPhase().name)
                seen.push_back(h.currentPhase().name);
            if (!saved && h.currentPhase().name == "X" && h.phases()[9].steps > 50) {
                saved = h.saveState();
                savedAt = k;
            }
        }
        QVERIFY(h.finished());
        QCOMPARE(seen.back(), std::string("XII"));
        QCOMPARE(seen.size(), std::size_t(12));
        QVERIFY(saved.has_value());
        HierarchicalBac resumed(c, 11);
        resumed.restoreState(*saved);
        for (std::int64_t j = savedAt; j < k; ++j)
            resumed.step();
        QVERIFY(resumed.finished());
        QCOMPARE(resumed.saveState(), h.saveState());
    }

    void sameSeedSameRun()
    {
        Config c = preset("table2-indirect-erl.json");
        c.phases.top_max_trials = 20;
        const auto a = runAnyExperiment(c, 9);
        const auto b = runAnyExperiment(c, 9);
        QCOMPARE(resultToJson(a, "p", 0).dump(), resultToJson(b, "p", 0).dump());
    }
};

QTEST_GUILESS_MAIN(TestHierarchy)
#include "tst_hierarchy.moc"
