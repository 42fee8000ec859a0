#include "hbac/Inspect.hpp"

#include "hbac/Records.hpp"
#include "hbac/Run.hpp"
#include "hbac/Trainer.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

namespace hbac {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr int kStates = 4;

std::string number(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

std::string lower(std::string s)
{
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    return s;
}

/// The networks of one level, read-only, and what feeds them.
struct LevelNets {
    const ActionNet* action = nullptr;
    const Critic* critic = nullptr;
    const ModelNet* model = nullptr; ///< null for the Direct BAC
    bool actionLearning = false;
    bool criticLearning = false;
    bool modelLearning = false;
    int plans = 0;
    int actions = 1;
    int period = 1;
    LevelRole role = LevelRole::External;
    LevelRole belowRole = LevelRole::External; ///< role of the level this one plans for
    GaussianNet::Vector plan; ///< plan inputs in force (the action of the level above)
    const Run* run = nullptr;
    int level = 0;
    /// The level's state inputs at a plant state, as the run gives them (scaled; a variable the
    /// level does not see is 0).
    void scale(const CartPoleState& s, GaussianNet::Vector& out) const { run->scaleForLevel(level, s, out); }
};

LevelNets levelNets(const Trainer& t, int i)
{
    LevelNets n;
    const Run& run = t.run();
    n.run = &run;
    n.level = i;
    const Level& L = run.level(i);
    const Bac& bac = *L.bac;
    const Phase& ph = run.currentPhase();
    const bool running = !run.finished();
    n.actionLearning = running && bac.actionLearning;
    n.criticLearning = running && bac.criticLearning;
    // A pretrained model (the single level's) is trained before the first trial, then frozen.
    n.modelLearning = running && !run.modelPretrained(i) && ph.kind == PhaseKind::Model && ph.level == i;
    n.plans = L.plans;
    n.actions = L.actions;
    n.period = L.period;
    n.role = L.role;
    if (i > 0)
        n.belowRole = run.level(i - 1).role;
    n.plan = L.plans ? run.level(i + 1).action : GaussianNet::Vector::Zero(0);
    n.action = &bac.actionNetwork();
    n.critic = &bac.criticNetwork();
    n.model = bac.modelNetwork();
    return n;
}

std::vector<NetworkPort> statePorts(const InputScaling& k)
{
    return {
        {"x", "cart position, divided by " + number(k.x) + " m (inputs.x)", "m", k.x},
        {"ẋ", "cart velocity, divided by " + number(k.x_dot) + " m/s (inputs.x_dot)", "m/s", k.x_dot},
        {"θ", "pole angle, divided by " + number(k.theta_deg) + " deg (inputs.theta_deg)", "deg", k.theta_deg},
        {"dθ/dt", "pole angular rate, divided by " + number(k.theta_dot) + " rad/s (inputs.theta_dot)",
         "rad/s", k.theta_dot},
    };
}

/// Plan component k as the level with `role` reads it (what it asks for, when it asks).
NetworkPort planPort(const Config& c, int k, LevelRole role, const std::string& from)
{
    NetworkPort p;
    p.name = "Y_" + std::to_string(k + 1);
    p.description = "plan component " + std::to_string(k + 1) + ", " + from;
    if (k == 0 && role == LevelRole::TrackTheta) {
        p.description += "; asks for θ = Y_1 · " + number(c.hierarchy.plan_angle_deg) + " deg (eq. 40)";
        p.unit = "deg";
        p.toPhysical = c.hierarchy.plan_angle_deg;
    } else if (k == 0 && role == LevelRole::TrackXDot) {
        p.description += "; asks for ẋ = Y_1 · " + number(c.hierarchy.plan_speed) + " m/s";
        p.unit = "m/s";
        p.toPhysical = c.hierarchy.plan_speed;
    }
    return p;
}

/// The action outputs of level i (0-based): the force for level 1, the plan of the level below.
std::vector<NetworkPort> actionPorts(const Config& c, int i, const LevelNets& n)
{
    if (i == 0)
        return {{"y", "action: force = y · " + number(c.plant.force_max) + " N, |y| clipped to 1",
                 "N", c.plant.force_max}};
    std::vector<NetworkPort> out;
    for (int k = 0; k < n.actions; ++k)
        out.push_back(planPort(c, k, n.belowRole,
                               "the plan this level gives level " + std::to_string(i)));
    return out;
}

std::string roleText(LevelRole r)
{
    switch (r) {
    case LevelRole::TrackTheta:
        return "explicit role: hold θ at the plan's angle (eq. 40)";
    case LevelRole::TrackXDot:
        return "explicit role: move the cart at the plan's speed";
    case LevelRole::Balance:
        return "balance only: r = (θ/θ_r)², no cart term";
    case LevelRole::External:
    case LevelRole::Auto:
        break;
    }
    return "external reinforcement (eq. 22)";
}

void forward(const GaussianNet& net, GaussianNet::Activity& a, const GaussianNet::Vector& in)
{
    a.input = in;
    net.forward(a);
}

/// The critic's input at a scaled state (plan and, for the Direct BAC, its action appended).
class CriticProbe {
public:
    CriticProbe(const Config& c, const LevelNets& n)
        : c_(c), n_(n), state_(GaussianNet::Vector::Zero(kStates + n.plans)),
          in_(GaussianNet::Vector::Zero(n.critic->net().inputs())), actionAct_(n.action->net()),
          criticAct_(n.critic->net())
    {
        if (n.plans)
            state_.tail(n.plans) = n.plan;
    }

    /// Fills the critic's input for a plant state; returns it.
    const GaussianNet::Vector& input(const CartPoleState& s)
    {
        n_.scale(s, state_);
        in_.head(state_.size()) = state_;
        if (in_.size() > state_.size()) {
            // Direct BAC: the critic sees the noise-free action, clipped (DirectBac::value).
            forward(n_.action->net(), actionAct_, state_);
            in_.tail(in_.size() - state_.size()) = actionAct_.output.cwiseMax(-1.0).cwiseMin(1.0);
        }
        return in_;
    }

    double p(const CartPoleState& s)
    {
        forward(n_.critic->net(), criticAct_, input(s));
        return criticAct_.output(0);
    }

    const GaussianNet::Vector& stateInput() const { return state_; }

private:
    const Config& c_;
    const LevelNets& n_;
    GaussianNet::Vector state_; ///< scaled state and plan
    GaussianNet::Vector in_;
    GaussianNet::Activity actionAct_;
    GaussianNet::Activity criticAct_;
};

CriticSlice makeSlice(const Config& c, const LevelNets& n, const CartPoleState& now,
                      const InspectRequest& r)
{
    CriticSlice sl;
    sl.axes = r.axes;
    sl.n = std::clamp(r.grid, 2, 400);
    const bool rate = r.axes == SliceAxes::ThetaThetaDot;
    sl.hName = "θ";
    sl.hUnit = "deg";
    sl.vName = rate ? "dθ/dt" : "x";
    sl.vUnit = rate ? "rad/s" : "m";
    const double vLimit = rate ? c.inputs.theta_dot : c.plant.x_limit;
    auto pick = [](double v, double fallback) { return std::isnan(v) ? fallback : v; };
    sl.hMin = pick(r.hMin, -c.plant.theta_limit_deg);
    sl.hMax = pick(r.hMax, c.plant.theta_limit_deg);
    sl.vMin = pick(r.vMin, -vLimit);
    sl.vMax = pick(r.vMax, vLimit);
    sl.hState = now.theta / kDeg;
    sl.vState = rate ? now.theta_dot : now.x;

    CriticProbe probe(c, n);
    sl.pState = probe.p(now);
    sl.p.resize(static_cast<std::size_t>(sl.n * sl.n));
    sl.pMin = INFINITY;
    sl.pMax = -INFINITY;
    CartPoleState s = now; // the two other state variables stay at the current state
    for (int iv = 0; iv < sl.n; ++iv) {
        if (rate)
            s.theta_dot = sl.v(iv);
        else
            s.x = sl.v(iv);
        for (int ih = 0; ih < sl.n; ++ih) {
            s.theta = sl.h(ih) * kDeg;
            const double p = probe.p(s);
            sl.p[static_cast<std::size_t>(iv * sl.n + ih)] = p;
            sl.pMin = std::min(sl.pMin, p);
            sl.pMax = std::max(sl.pMax, p);
        }
    }
    return sl;
}

} // namespace

std::optional<NetworkKind> networkKindFromString(const std::string& s)
{
    const std::string l = lower(s);
    return fromString<NetworkKind>(l);
}

std::optional<SliceAxes> sliceAxesFromString(const std::string& s)
{
    const std::string l = lower(s);
    if (l == "x")
        return SliceAxes::ThetaX;
    if (l == "theta_dot")
        return SliceAxes::ThetaThetaDot;
    return fromString<SliceAxes>(l);
}

NetworkView inspect(const Trainer& trainer, const InspectRequest& r)
{
    NetworkView v;
    const Config& c = trainer.config();
    v.level = r.level;
    v.kind = r.kind;
    v.levels = trainer.levels();
    v.architecture = nameOf(c.architecture);
    v.totalSteps = trainer.totalSteps();
    v.state = trainer.state();
    std::string kindName = nameOf(r.kind);
    v.title = "Level " + std::to_string(r.level) + " " + kindName + " network";

    if (r.level < 1 || r.level > v.levels) {
        v.unavailable = v.levels == 1
            ? "This is a single-level run: level " + std::to_string(r.level)
                  + " exists only in a hierarchy (hierarchy.levels ≥ 2, Sec. 4)."
            : "This run has " + std::to_string(v.levels) + " levels: there is no level "
                  + std::to_string(r.level) + ".";
        return v;
    }
    const int i = r.level - 1;
    const LevelNets n = levelNets(trainer, i);
    if (r.kind == NetworkKind::Model && !n.model) {
        v.unavailable = "The Direct BAC has no model network: its critic takes the action as an "
                        "input and gives dp/dy itself (Sec. 2.3).";
        return v;
    }

    // Where the level sits and what it does now.
    const std::string bacName = c.architecture == Architecture::Indirect ? "Indirect BAC" : "Direct BAC";
    if (v.levels == 1)
        v.context = "Single-level " + bacName;
    else
        v.context = bacName + ", level " + std::to_string(r.level) + " of " + std::to_string(v.levels)
            + (i == v.levels - 1 ? " (top)" : "");
    v.context += n.period == 1 ? ", decides every plant step"
                               : ", decides every " + std::to_string(n.period) + " plant steps";
    if (v.levels > 1)
        v.context += ", " + roleText(n.role);

    // The scaled state and plan: the input of the action network and the Indirect critic.
    GaussianNet::Vector statePlan = GaussianNet::Vector::Zero(kStates + n.plans);
    n.scale(v.state, statePlan);
    if (n.plans)
        statePlan.tail(n.plans) = n.plan;
    std::vector<NetworkPort> inPorts = statePorts(c.inputs);
    for (int k = 0; k < n.plans; ++k)
        inPorts.push_back(planPort(c, k, n.role, "the action of level " + std::to_string(r.level + 1)));
    const std::vector<NetworkPort> actPorts = actionPorts(c, i, n);

    // The level's noise-free action at the current input, clipped as the plant and the
    // learning feedback take it.
    GaussianNet::Activity actionAct(n.action->net());
    forward(n.action->net(), actionAct, statePlan);
    const GaussianNet::Vector cleanClipped = actionAct.output.cwiseMax(-1.0).cwiseMin(1.0);

    const GaussianNet* net = nullptr;
    GaussianNet::Vector in;
    switch (r.kind) {
    case NetworkKind::Action:
        net = &n.action->net();
        in = statePlan;
        v.inputs = inPorts;
        v.outputs = actPorts;
        v.learning = n.actionLearning;
        break;
    case NetworkKind::Model: {
        // Eq. 19: inputs the scaled state and the action, outputs k_m * Delta s_pred.
        net = &n.model->net();
        in = GaussianNet::Vector::Zero(net->inputs());
        in.head(kStates) = statePlan.head(kStates);
        in.tail(n.model->actions()) = cleanClipped;
        v.inputs.assign(inPorts.begin(), inPorts.begin() + kStates);
        for (NetworkPort p : actPorts) {
            p.description += " (the action network's noise-free output, clipped)";
            v.inputs.push_back(p);
        }
        const double km = n.model->params().output_scale;
        const std::string over = n.period == 1 ? "one plant step"
                                               : std::to_string(n.period) + " plant steps";
        for (const NetworkPort& s : statePorts(c.inputs))
            v.outputs.push_back({s.name.find('/') == std::string::npos ? "Δ" + s.name : "Δ(" + s.name + ")",
                                 "predicted change of scaled " + s.name + " over " + over + ", times k_m = "
                                     + number(km) + " (eq. 19)",
                                 s.unit, s.toPhysical / km});
        v.learning = n.modelLearning;
        break;
    }
    case NetworkKind::Critic: {
        net = &n.critic->net();
        CriticProbe probe(c, n);
        in = probe.input(v.state);
        v.inputs = inPorts;
        if (in.size() > statePlan.size())
            for (NetworkPort p : actPorts) {
                p.description += " (the action network's noise-free output, clipped; Sec. 2.3)";
                v.inputs.push_back(p);
            }
        v.outputs = {{"p", "the critic's prediction of the discounted future cost, "
                           "p_t = Σ_k γ^k r_{t+k+1} (eq. 10)", "", 0.0}};
        v.learning = n.criticLearning;
        if (r.grid > 0)
            v.slice = makeSlice(c, n, v.state, r);
        break;
    }
    }

    GaussianNet::Activity a(*net);
    forward(*net, a, in);
    v.available = true;
    v.weights = net->weights();
    v.input = a.input;
    v.net = a.net;
    v.hidden = a.hidden;
    v.output = a.output;
    if (r.kind == NetworkKind::Model && trainer.run().modelPretrained(r.level - 1))
        v.context += ", trained on random actions before the first trial, then frozen";
    else
        v.context += v.learning ? ", learning now" : ", frozen now";
    return v;
}

} // namespace hbac
