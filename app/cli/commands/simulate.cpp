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
    addNumber(s, "--cart-mass", p.cart_mass, table("plant.cart_mass"),
              "cart mass m_c [kg], default " + shortest(d.cart_mass))
        ->type_name("M");
    addNumber(s, "--pole-mass", p.pole_mass, table("plant.pole_mass"),
              "pole mass m_p [kg], default " + shortest(d.pole_mass))
        ->type_name("M");
    addNumber(s, "--pole-length", p.pole_length, table("plant.pole_length"),
              "pole length L of eqs. cp1-cp2 [m], default " + shortest(d.pole_length))
        ->type_name("L");
    addNumber(s, "--gravity", p.gravity, table("plant.gravity"),
              "gravity g [m/s^2], default " + shortest(d.gravity))
        ->type_name("G");
    s.footer("Prints CSV t,x,x_dot,theta,theta_dot: the initial state, then one row per control "
             "step.");
}

} // namespace

Command addSimulate(CLI::App& app) { return makeCommand(app, "simulate", simulateOptions, cmdSimulate); }

} // namespace cli
