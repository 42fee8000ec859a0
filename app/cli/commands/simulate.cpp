// hbac-cli simulate: its options, their help, and what it does.
#include "../Command.hpp"

namespace cli {
namespace {

struct SimulateOptions {
    hbac::CartPoleParams plant;
    std::vector<double> state;
    std::vector<double> forces;
};

int cmdSimulate(const SimulateOptions& o)
{
    const hbac::CartPole plant(o.plant);
    hbac::CartPoleState st{o.state[0], o.state[1], o.state[2], o.state[3]};
    std::printf("t,x,x_dot,theta,theta_dot\n");
    auto row = [](double t, const hbac::CartPoleState& x) {
        std::printf("%.17g,%.17g,%.17g,%.17g,%.17g\n", t, x.x, x.x_dot, x.theta, x.theta_dot);
    };
    row(0.0, st);
    for (std::size_t k = 0; k < o.forces.size(); ++k) {
        st = plant.step(st, o.forces[k]);
        if (const char* bad = hbac::nonFiniteState(st)) {
            std::fflush(stdout);
            std::cerr << "hbac-cli simulate: " << bad << " is not a finite number after step " << k + 1
                      << "; no row is printed for it\n";
            return kExitDiverged;
        }
        row(static_cast<double>(k + 1) * plant.tau(), st);
    }
    return 0;
}

/// The options of `hbac-cli simulate` and their help.
void simulateOptions(CLI::App& s, SimulateOptions& o)
{
    s.description("Plant only: print the cart-pole's states under given forces as CSV");
    hbac::CartPoleParams& p = o.plant;
    const hbac::CartPoleParams d;
    // The parameter table's ranges, as a preset's plant takes them.
    const auto table = [](const char* key) {
        const hbac::ParamInfo* info = hbac::findParameter(key);
        return numbersUpTo(info->min, false, info->max, info->unit);
    };
    addNumber(s, "--rate", p.servo_rate_hz, table("plant.servo_rate_hz"),
              "control (servo) rate; the force is held for 1/HZ s")
        ->type_name("HZ")
        ->required();
    addValue(s, "--state", o.state,
             [](const std::string& option, const std::string& text) {
                 return numberListValue(option, text, 4, "x,xdot,theta,thetadot",
                                        numbersUpTo(-hbac::statejson::kMaxStateMagnitude, false, hbac::statejson::kMaxStateMagnitude,
                                                    "(a plant state's bound, as agent files')"));
             },
             "initial state: cart position [m] and velocity [m/s], pole angle [rad] and rate "
             "[rad/s]")
        ->type_name("X,XDOT,THETA,THETADOT")
        ->required();
    addValue(s, "--forces", o.forces,
             [](const std::string& option, const std::string& text) {
                 const hbac::ParamInfo* force = hbac::findParameter("plant.force_max");
                 return numberListValue(option, text, 0, "f1,f2,...",
                                        numbersUpTo(-force->max, false, force->max, "N (plant.force_max's range)"));
             },
             "the force [N] of each control step, one output row each")
        ->type_name("F1,F2,...")
        ->required();
    addValue(s, "--integrator", p.integrator,
             [](const std::string& option, const std::string& text) {
                 if (const auto i = hbac::fromString<hbac::Integrator>(text))
                     return *i;
                 throw CLI::ValidationError(option, "unknown integrator " + hbac::quoted(text) + " (valid: rk4, euler)");
             },
             "rk4 (fourth-order Runge-Kutta, the default) or euler")
        ->type_name("rk4|euler");
    // The plant's constants: option, field, its key in the parameter table, help, value name.
    struct Constant {
        const char* option;
        double hbac::CartPoleParams::*field;
        const char* key;
        const char* help;
        const char* value;
    };
    for (const Constant& k : {Constant{"--cart-mass", &hbac::CartPoleParams::cart_mass, "plant.cart_mass", "cart mass m_c [kg]", "M"},
                              Constant{"--pole-mass", &hbac::CartPoleParams::pole_mass, "plant.pole_mass", "pole mass m_p [kg]", "M"},
                              Constant{"--pole-length", &hbac::CartPoleParams::pole_length, "plant.pole_length",
                                       "pole length L of eqs. cp1-cp2 [m]", "L"},
                              Constant{"--gravity", &hbac::CartPoleParams::gravity, "plant.gravity", "gravity g [m/s^2]", "G"}})
        addNumber(s, k.option, p.*k.field, table(k.key), std::string(k.help) + ", default " + shortest(d.*k.field))
            ->type_name(k.value);
    s.footer("Prints CSV t,x,x_dot,theta,theta_dot: the initial state, then one row per control "
             "step.");
}

} // namespace

Command addSimulate(CLI::App& app) { return makeCommand(app, "simulate", simulateOptions, cmdSimulate); }

} // namespace cli
