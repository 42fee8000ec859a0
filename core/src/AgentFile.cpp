#include "hbac/AgentFile.hpp"

#include "hbac/DirectBac.hpp"
#include "hbac/IndirectBac.hpp"
#include "hbac/Reinforcement.hpp"
#include "hbac/Version.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <unistd.h>

namespace hbac {

using nlohmann::json;

namespace {

constexpr std::size_t kMaxRecords = 100'000'000; ///< trials or samples in one file
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] void fail(const std::string& path, const std::string& why)
{
    throw AgentError("agent field '" + path + "': " + why);
}

const json& field(const json& j, const std::string& key, const std::string& path)
{
    if (!j.is_object())
        fail(path, "expected an object");
    const auto it = j.find(key);
    if (it == j.end())
        fail(path.empty() ? key : path + "." + key, "missing");
    return *it;
}

std::string join(const std::string& path, const std::string& key)
{
    return path.empty() ? key : path + "." + key;
}

double number(const json& j, const std::string& key, const std::string& path)
{
    const json& v = field(j, key, path);
    if (!v.is_number())
        fail(join(path, key), "expected a number");
    const double d = v.get<double>();
    if (!std::isfinite(d))
        fail(join(path, key), "not a finite number");
    return d;
}

/// A number that may be NaN or infinite, stored as null or "inf".
json nullable(double v)
{
    if (std::isnan(v))
        return nullptr;
    if (std::isinf(v))
        return v > 0 ? "inf" : "-inf";
    return v;
}

double nullableFrom(const json& v, const std::string& path)
{
    if (v.is_null())
        return kNaN;
    if (v.is_string()) {
        if (v == "inf")
            return std::numeric_limits<double>::infinity();
        if (v == "-inf")
            return -std::numeric_limits<double>::infinity();
    }
    if (!v.is_number())
        fail(path, "expected a number, null or \"inf\"");
    return v.get<double>();
}

std::int64_t integer(const json& j, const std::string& key, const std::string& path, double lo,
                     double hi)
{
    const double d = number(j, key, path);
    if (std::floor(d) != d || d < lo || d > hi)
        fail(join(path, key), "expected an integer in [" + std::to_string(static_cast<long long>(lo))
                                  + ", " + std::to_string(static_cast<long long>(hi)) + "]");
    return static_cast<std::int64_t>(d);
}

bool boolean(const json& j, const std::string& key, const std::string& path)
{
    const json& v = field(j, key, path);
    if (!v.is_boolean())
        fail(join(path, key), "expected true or false");
    return v.get<bool>();
}

const json& array(const json& j, const std::string& key, const std::string& path, std::size_t n)
{
    const json& v = field(j, key, path);
    if (!v.is_array())
        fail(join(path, key), "expected an array");
    if (n != std::numeric_limits<std::size_t>::max() && v.size() != n)
        fail(join(path, key), "expected " + std::to_string(n) + " entries, found "
                                  + std::to_string(v.size()));
    if (v.size() > kMaxRecords)
        fail(join(path, key), "too many entries");
    return v;
}

json matrixToJson(const Eigen::MatrixXd& m)
{
    json data = json::array();
    for (Eigen::Index i = 0; i < m.size(); ++i)
        data.push_back(m.data()[i]);
    return {{"rows", m.rows()}, {"cols", m.cols()}, {"data", data}};
}

template <class M>
void matrixFromJson(const json& j, const std::string& path, M& m)
{
    const auto rows = integer(j, "rows", path, 0, 1e6);
    const auto cols = integer(j, "cols", path, 0, 1e6);
    if (rows != m.rows() || cols != m.cols())
        fail(path, "size " + std::to_string(rows) + "x" + std::to_string(cols) + " does not match "
                       "the architecture's " + std::to_string(m.rows()) + "x"
                       + std::to_string(m.cols()));
    const json& data = array(j, "data", path, static_cast<std::size_t>(m.size()));
    for (Eigen::Index i = 0; i < m.size(); ++i) {
        const json& v = data[static_cast<std::size_t>(i)];
        if (!v.is_number() || !std::isfinite(v.get<double>()))
            fail(path + ".data[" + std::to_string(i) + "]", "not a finite number");
        m.data()[i] = v.get<double>();
    }
}

json netToJson(const GaussianNet& n)
{
    const auto& w = n.weights();
    const auto& d = n.momentumTerms();
    return {{"W", matrixToJson(w.W)},  {"b", matrixToJson(w.b)},  {"V", matrixToJson(w.V)},
            {"c", matrixToJson(w.c)},  {"dW", matrixToJson(d.W)}, {"db", matrixToJson(d.b)},
            {"dV", matrixToJson(d.V)}, {"dc", matrixToJson(d.c)}};
}

void netFromJson(const json& j, const std::string& path, GaussianNet& n)
{
    auto& w = n.weights();
    auto& d = n.momentumTerms();
    matrixFromJson(field(j, "W", path), path + ".W", w.W);
    matrixFromJson(field(j, "b", path), path + ".b", w.b);
    matrixFromJson(field(j, "V", path), path + ".V", w.V);
    matrixFromJson(field(j, "c", path), path + ".c", w.c);
    matrixFromJson(field(j, "dW", path), path + ".dW", d.W);
    matrixFromJson(field(j, "db", path), path + ".db", d.b);
    matrixFromJson(field(j, "dV", path), path + ".dV", d.V);
    matrixFromJson(field(j, "dc", path), path + ".dc", d.c);
}

json bacToJson(Bac& b)
{
    json j;
    j["action_learning"] = b.actionLearning;
    j["critic_learning"] = b.criticLearning;
    j["action"] = netToJson(b.actionNetwork().net());
    if (auto* ind = dynamic_cast<IndirectBac*>(&b)) {
        j["critic"] = netToJson(ind->critic().net());
        j["model"] = netToJson(ind->model().net());
    } else if (auto* dir = dynamic_cast<DirectBac*>(&b)) {
        j["critic"] = netToJson(dir->critic().net());
    }
    return j;
}

void bacFromJson(const json& j, const std::string& path, Bac& b)
{
    b.actionLearning = boolean(j, "action_learning", path);
    b.criticLearning = boolean(j, "critic_learning", path);
    netFromJson(field(j, "action", path), path + ".action", b.actionNetwork().net());
    if (auto* ind = dynamic_cast<IndirectBac*>(&b)) {
        netFromJson(field(j, "critic", path), path + ".critic", ind->critic().net());
        netFromJson(field(j, "model", path), path + ".model", ind->model().net());
    } else if (auto* dir = dynamic_cast<DirectBac*>(&b)) {
        netFromJson(field(j, "critic", path), path + ".critic", dir->critic().net());
        dir->invalidate();
    }
}

json rngToJson(const Rng& r)
{
    const Rng::State s = r.state();
    return {{"words", s.words}, {"has_spare", s.hasSpare}, {"spare", s.spare}};
}

void rngFromJson(const json& j, const std::string& path, Rng& r)
{
    const json& w = array(j, "words", path, 4);
    Rng::State s;
    for (std::size_t i = 0; i < 4; ++i) {
        if (!w[i].is_number_unsigned())
            fail(path + ".words[" + std::to_string(i) + "]", "expected an unsigned integer");
        s.words[i] = w[i].get<std::uint64_t>();
    }
    if (s.words[0] == 0 && s.words[1] == 0 && s.words[2] == 0 && s.words[3] == 0)
        fail(path + ".words", "the all-zero state is not a valid generator state");
    s.hasSpare = boolean(j, "has_spare", path);
    s.spare = number(j, "spare", path);
    r.setState(s);
}

json stateToJson(const CartPoleState& s)
{
    return json::array({s.x, s.x_dot, s.theta, s.theta_dot});
}

CartPoleState stateFromJson(const json& j, const std::string& key, const std::string& path)
{
    const json& a = array(j, key, path, 4);
    double v[4];
    for (std::size_t i = 0; i < 4; ++i) {
        if (!a[i].is_number() || !std::isfinite(a[i].get<double>()))
            fail(join(path, key) + "[" + std::to_string(i) + "]", "not a finite number");
        v[i] = a[i].get<double>();
    }
    return CartPoleState{v[0], v[1], v[2], v[3]};
}

json vectorToJson(const GaussianNet::Vector& v)
{
    json a = json::array();
    for (Eigen::Index i = 0; i < v.size(); ++i)
        a.push_back(v(i));
    return a;
}

void vectorFromJson(const json& j, const std::string& key, const std::string& path,
                    GaussianNet::Vector& v)
{
    const json& a = array(j, key, path, static_cast<std::size_t>(v.size()));
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (!a[i].is_number() || !std::isfinite(a[i].get<double>()))
            fail(join(path, key) + "[" + std::to_string(i) + "]", "not a finite number");
        v(static_cast<Eigen::Index>(i)) = a[i].get<double>();
    }
}

std::vector<int> intsFrom(const json& j, const std::string& key, const std::string& path,
                          std::size_t n, int lo, int hi)
{
    const json& a = array(j, key, path, n);
    std::vector<int> out;
    out.reserve(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (!a[i].is_number_integer() || a[i].get<std::int64_t>() < lo || a[i].get<std::int64_t>() > hi)
            fail(join(path, key) + "[" + std::to_string(i) + "]",
                 "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
        out.push_back(a[i].get<int>());
    }
    return out;
}

} // namespace

/// Reads and writes the private state of the engines (a friend of each).
struct AgentCodec {
    static json single(const Experiment& e)
    {
        json j;
        j["rng"] = {{"init", rngToJson(e.initRng_)},
                    {"noise", rngToJson(e.noiseRng_)},
                    {"start", rngToJson(e.startRng_)}};
        j["state"] = stateToJson(e.state_);
        j["trial"] = e.trial_;
        j["step_in_trial"] = e.stepInTrial_;
        j["total_steps"] = e.totalSteps_;
        j["finished"] = e.finished_;
        j["success"] = e.success_;
        j["steps_before_trial"] = e.stepsBeforeTrial_;
        j["model_steps"] = e.modelSteps_;
        j["model_error"] = e.modelError_;
        j["trial_steps"] = e.trialSteps_;
        j["bac"] = bacToJson(*e.bac_);
        return j;
    }

    static void single(Experiment& e, const json& j)
    {
        const std::string p = "engine";
        const json& rng = field(j, "rng", p);
        rngFromJson(field(rng, "init", p + ".rng"), p + ".rng.init", e.initRng_);
        rngFromJson(field(rng, "noise", p + ".rng"), p + ".rng.noise", e.noiseRng_);
        rngFromJson(field(rng, "start", p + ".rng"), p + ".rng.start", e.startRng_);
        e.state_ = stateFromJson(j, "state", p);
        const int maxTrials = e.config_.experiment.max_trials;
        e.trial_ = static_cast<int>(integer(j, "trial", p, 0, maxTrials));
        e.stepInTrial_ = static_cast<int>(integer(j, "step_in_trial", p, 0, e.config_.experiment.success_steps));
        e.totalSteps_ = integer(j, "total_steps", p, 0, 9e15);
        e.finished_ = boolean(j, "finished", p);
        e.success_ = boolean(j, "success", p);
        e.stepsBeforeTrial_ = integer(j, "steps_before_trial", p, 0, static_cast<double>(e.totalSteps_));
        e.modelSteps_ = integer(j, "model_steps", p, 0, 1e9);
        e.modelError_ = number(j, "model_error", p);
        e.trialSteps_ = intsFrom(j, "trial_steps", p, static_cast<std::size_t>(e.trial_), 0,
                                 e.config_.experiment.success_steps);
        e.trialSteps_.reserve(static_cast<std::size_t>(maxTrials));
        std::int64_t sum = 0;
        for (int s : e.trialSteps_)
            sum += s;
        if (sum + e.stepInTrial_ != e.totalSteps_)
            fail(p + ".total_steps", "does not equal the steps of the recorded trials");
        bacFromJson(field(j, "bac", p), p + ".bac", *e.bac_);
    }

    static json multi(const HierarchicalBac& h)
    {
        json j;
        j["rng"] = {{"init", rngToJson(h.initRng_)},   {"noise", rngToJson(h.noiseRng_)},
                    {"start", rngToJson(h.startRng_)}, {"plan", rngToJson(h.planRng_)},
                    {"model", rngToJson(h.modelRng_)}};
        j["state"] = stateToJson(h.state_);
        j["step_in_trial"] = h.stepInTrial_;
        j["total_steps"] = h.totalSteps_;
        j["total_trials"] = h.totalTrials_;
        j["finished"] = h.finished_;
        j["success"] = h.success_;
        j["steps_before_trial"] = h.stepsBeforeTrial_;
        j["phase"] = h.phase_;
        json phases = json::array();
        for (const auto& ph : h.phases_)
            phases.push_back({{"name", ph.name},
                              {"trials", ph.trials},
                              {"steps", ph.steps},
                              {"success", ph.success},
                              {"finished", ph.finished},
                              {"ended_by", ph.endedBy},
                              {"model_error", ph.modelError}});
        j["phases"] = phases;
        json levels = json::array();
        for (const auto& L : h.levels_) {
            levels.push_back({{"bac", bacToJson(*L.bac)},
                              {"input", vectorToJson(L.input)},
                              {"action", vectorToJson(L.action)},
                              {"state_at_decision", stateToJson(L.stateAtDecision)},
                              {"cost_sum", L.costSum},
                              {"interval_steps", L.intervalSteps},
                              {"deciding", L.deciding}});
        }
        j["levels"] = levels;
        auto samples = [](const std::vector<HierarchicalBac::ModelSample>& v) {
            json a = json::array();
            for (const auto& m : v)
                a.push_back({vectorToJson(m.s), vectorToJson(m.y), vectorToJson(m.delta)});
            return a;
        };
        j["model_phase"] = {{"train", samples(h.train_)},
                            {"validation", samples(h.validation_)},
                            {"since_check", h.samplesSinceCheck_},
                            {"best", nullable(h.bestValidation_)},
                            {"stalled", h.stalledChecks_},
                            {"target_variance", h.targetVariance_}};
        j["tracking"] = {{"sq", h.trackSq_},
                         {"in_row", h.trackedInRow_},
                         {"delta_sum", vectorToJson(h.deltaSum_)},
                         {"delta_count", h.deltaCount_},
                         {"visits", h.visits_}};
        json deltas = json::array();
        for (double d : h.trialDelta_)
            deltas.push_back(nullable(d));
        j["trial_steps"] = h.trialSteps_;
        j["trial_phase"] = h.trialPhase_;
        j["trial_delta"] = deltas;
        return j;
    }

    static void multi(HierarchicalBac& h, const json& j)
    {
        const std::string p = "engine";
        const json& rng = field(j, "rng", p);
        rngFromJson(field(rng, "init", p + ".rng"), p + ".rng.init", h.initRng_);
        rngFromJson(field(rng, "noise", p + ".rng"), p + ".rng.noise", h.noiseRng_);
        rngFromJson(field(rng, "start", p + ".rng"), p + ".rng.start", h.startRng_);
        rngFromJson(field(rng, "plan", p + ".rng"), p + ".rng.plan", h.planRng_);
        rngFromJson(field(rng, "model", p + ".rng"), p + ".rng.model", h.modelRng_);
        h.state_ = stateFromJson(j, "state", p);
        h.stepInTrial_ = static_cast<int>(integer(j, "step_in_trial", p, 0, h.config_.experiment.success_steps));
        h.totalSteps_ = integer(j, "total_steps", p, 0, 9e15);
        h.totalTrials_ = static_cast<int>(integer(j, "total_trials", p, 0, static_cast<double>(kMaxRecords)));
        h.finished_ = boolean(j, "finished", p);
        h.success_ = boolean(j, "success", p);
        h.stepsBeforeTrial_ = integer(j, "steps_before_trial", p, 0, static_cast<double>(h.totalSteps_));
        const auto nPhases = h.phases_.size();
        h.phase_ = static_cast<int>(integer(j, "phase", p, 0, static_cast<double>(nPhases - 1)));
        const json& phases = array(j, "phases", p, nPhases);
        for (std::size_t k = 0; k < nPhases; ++k) {
            const std::string q = p + ".phases[" + std::to_string(k) + "]";
            Phase& ph = h.phases_[k];
            const json& pj = phases[k];
            if (!field(pj, "name", q).is_string() || pj["name"].get<std::string>() != ph.name)
                fail(q + ".name", "expected \"" + ph.name + "\"");
            ph.trials = static_cast<int>(integer(pj, "trials", q, 0, static_cast<double>(kMaxRecords)));
            ph.steps = integer(pj, "steps", q, 0, static_cast<double>(h.totalSteps_));
            ph.success = boolean(pj, "success", q);
            ph.finished = boolean(pj, "finished", q);
            if (!field(pj, "ended_by", q).is_string())
                fail(q + ".ended_by", "expected a string");
            ph.endedBy = pj["ended_by"].get<std::string>();
            ph.modelError = nullableFrom(field(pj, "model_error", q), q + ".model_error");
        }
        const json& levels = array(j, "levels", p, h.levels_.size());
        for (std::size_t k = 0; k < h.levels_.size(); ++k) {
            const std::string q = p + ".levels[" + std::to_string(k) + "]";
            Level& L = h.levels_[k];
            const json& lj = levels[k];
            bacFromJson(field(lj, "bac", q), q + ".bac", *L.bac);
            vectorFromJson(lj, "input", q, L.input);
            vectorFromJson(lj, "action", q, L.action);
            L.stateAtDecision = stateFromJson(lj, "state_at_decision", q);
            L.costSum = number(lj, "cost_sum", q);
            L.intervalSteps = static_cast<int>(integer(lj, "interval_steps", q, 0, L.period));
            L.deciding = boolean(lj, "deciding", q);
        }
        const std::string mq = p + ".model_phase";
        const json& mp = field(j, "model_phase", p);
        const int np = h.levels_.back().actions;
        auto samples = [&](const char* key, std::vector<HierarchicalBac::ModelSample>& out) {
            const json& a = array(mp, key, mq, std::numeric_limits<std::size_t>::max());
            out.clear();
            out.reserve(a.size());
            for (std::size_t i = 0; i < a.size(); ++i) {
                const std::string q = mq + "." + key + "[" + std::to_string(i) + "]";
                if (!a[i].is_array() || a[i].size() != 3)
                    fail(q, "expected [s, y, delta]");
                const int actions = static_cast<int>(a[i][1].is_array() ? a[i][1].size() : 0);
                if (actions != 1 && actions != np)
                    fail(q, "wrong number of actions");
                HierarchicalBac::ModelSample m{GaussianNet::Vector(4), GaussianNet::Vector(actions),
                                               GaussianNet::Vector(4)};
                const json triple = {{"s", a[i][0]}, {"y", a[i][1]}, {"delta", a[i][2]}};
                vectorFromJson(triple, "s", q, m.s);
                vectorFromJson(triple, "y", q, m.y);
                vectorFromJson(triple, "delta", q, m.delta);
                out.push_back(std::move(m));
            }
        };
        samples("train", h.train_);
        samples("validation", h.validation_);
        h.samplesSinceCheck_ = integer(mp, "since_check", mq, 0, static_cast<double>(kMaxRecords));
        h.bestValidation_ = nullableFrom(field(mp, "best", mq), mq + ".best");
        h.stalledChecks_ = static_cast<int>(integer(mp, "stalled", mq, 0, 1e6));
        h.targetVariance_ = number(mp, "target_variance", mq);
        const std::string tq = p + ".tracking";
        const json& tr = field(j, "tracking", p);
        h.trackSq_ = number(tr, "sq", tq);
        h.trackedInRow_ = static_cast<int>(integer(tr, "in_row", tq, 0, static_cast<double>(kMaxRecords)));
        vectorFromJson(tr, "delta_sum", tq, h.deltaSum_);
        h.deltaCount_ = static_cast<int>(integer(tr, "delta_count", tq, 0, 2e9));
        h.visits_ = intsFrom(tr, "visits", tq, h.visits_.size(), 0, std::numeric_limits<int>::max());
        const auto trials = static_cast<std::size_t>(h.totalTrials_);
        h.trialSteps_ = intsFrom(j, "trial_steps", p, trials, 0, h.config_.experiment.success_steps);
        h.trialPhase_ = intsFrom(j, "trial_phase", p, trials, 0, static_cast<int>(nPhases) - 1);
        const auto plans = static_cast<std::size_t>(h.levels_[0].plans);
        const json& deltas = array(j, "trial_delta", p, trials * plans);
        h.trialDelta_.clear();
        for (std::size_t i = 0; i < deltas.size(); ++i)
            h.trialDelta_.push_back(nullableFrom(deltas[i], p + ".trial_delta[" + std::to_string(i) + "]"));
        // Trials cut short by a phase change are not recorded, so the recorded ones can only
        // add up to less.
        std::int64_t sum = 0;
        for (int s : h.trialSteps_)
            sum += s;
        if (sum + h.stepInTrial_ > h.totalSteps_)
            fail(p + ".total_steps", "is less than the steps of the recorded trials");
        std::int64_t phaseSteps = 0;
        for (const auto& ph : h.phases_)
            phaseSteps += ph.steps;
        if (phaseSteps != h.totalSteps_)
            fail(p + ".total_steps", "does not equal the steps of the phases");
    }

    static json trainer(const Trainer& t)
    {
        return t.multi_ ? multi(*t.multi_) : single(*t.single_);
    }

    static void trainer(Trainer& t, const json& j)
    {
        if (t.multi_)
            multi(*t.multi_, j);
        else
            single(*t.single_, j);
    }
};

json agentToJson(const Trainer& t)
{
    json j;
    j["format"] = "hbac-agent";
    j["format_version"] = kAgentFormatVersion;
    j["program_version"] = kVersion;
    j["seed"] = t.seed();
    j["config"] = configToJson(t.config());
    j["engine"] = AgentCodec::trainer(t);
    return j;
}

namespace {
std::unique_ptr<Trainer> agentFromJsonUnchecked(const json& j);
}

std::unique_ptr<Trainer> agentFromJson(const json& j)
{
    try {
        return agentFromJsonUnchecked(j);
    } catch (const json::exception& e) {
        throw AgentError(std::string("agent file: ") + e.what());
    } catch (const ConfigError& e) {
        throw AgentError(std::string("agent field 'config': ") + e.what());
    }
}

namespace {
std::unique_ptr<Trainer> agentFromJsonUnchecked(const json& j)
{
    if (!j.is_object())
        throw AgentError("an agent file must be a JSON object");
    if (!j.contains("format") || j["format"] != "hbac-agent")
        throw AgentError("agent field 'format': this is not an HBAC agent file");
    const auto version = integer(j, "format_version", "", 1, 1e6);
    if (version > kAgentFormatVersion)
        throw AgentError("agent field 'format_version': the file has format version "
                         + std::to_string(version) + ", newer than this program's "
                         + std::to_string(kAgentFormatVersion) + "; it was written by a newer "
                         "HBAC Workbench");
    const auto seed = field(j, "seed", "");
    if (!seed.is_number_unsigned())
        fail("seed", "expected a non-negative integer");
    Config c;
    try {
        c = configFromJson(field(j, "config", ""));
    } catch (const ConfigError& e) {
        throw AgentError(std::string("agent field 'config': ") + e.what());
    }
    auto t = std::make_unique<Trainer>(c, seed.get<std::uint64_t>(), true);
    AgentCodec::trainer(*t, field(j, "engine", ""));
    return t;
}
} // namespace

void writeFileAtomically(const std::string& path, const std::string& text)
{
    const std::filesystem::path target(path);
    std::string name = ".";
    name.append(target.filename().string()).append(".tmp-").append(std::to_string(::getpid()));
    const std::filesystem::path tmp = target.parent_path() / name;
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out)
            throw std::runtime_error("cannot write '" + path + "'");
        out << text;
        out.flush();
        if (!out) {
            std::error_code ec;
            std::filesystem::remove(tmp, ec);
            throw std::runtime_error("cannot write '" + path + "'");
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, target, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        throw std::runtime_error("cannot write '" + path + "': " + ec.message());
    }
}

void saveAgent(const Trainer& t, const std::string& path)
{
    try {
        writeFileAtomically(path, agentToJson(t).dump() + "\n");
    } catch (const std::runtime_error& e) {
        throw AgentError(e.what());
    }
}

std::unique_ptr<Trainer> loadAgent(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw AgentError("cannot open agent file '" + path + "'");
    json j;
    try {
        j = json::parse(in);
    } catch (const json::exception& e) {
        throw AgentError("agent file '" + path + "' is not valid JSON: " + e.what());
    }
    try {
        return agentFromJson(j);
    } catch (const AgentError& e) {
        throw AgentError("agent file '" + path + "': " + e.what());
    } catch (const json::exception& e) {
        throw AgentError("agent file '" + path + "': " + e.what());
    }
}

Evaluation evaluateAgent(Trainer& t, int steps, std::uint64_t seed)
{
    return t.evaluate(steps, seed);
}


} // namespace hbac
