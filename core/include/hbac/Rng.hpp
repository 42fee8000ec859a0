#pragma once
// Random numbers for one agent or experiment. Each owner holds its own Rng seeded from the
// experiment seed; there is no global generator. The generator is xoshiro256** (Blackman and
// Vigna, 2018) seeded through SplitMix64; the normal deviates use the Box-Muller transform.
// Every transform is written out here so that results are identical across standard libraries.

#include <array>
#include <cmath>
#include <cstdint>

namespace hbac {

class Rng {
public:
    explicit Rng(std::uint64_t seed = 0) { reseed(seed); }

    void reseed(std::uint64_t seed)
    {
        std::uint64_t z = seed;
        for (auto& w : s_) {
            z += 0x9E3779B97F4A7C15ULL;
            std::uint64_t v = z;
            v = (v ^ (v >> 30)) * 0xBF58476D1CE4E5B9ULL;
            v = (v ^ (v >> 27)) * 0x94D049BB133111EBULL;
            w = v ^ (v >> 31);
        }
        hasSpare_ = false;
        spare_ = 0.0;
    }

    std::uint64_t next()
    {
        const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
        const std::uint64_t t = s_[1] << 17;
        s_[2] ^= s_[0];
        s_[3] ^= s_[1];
        s_[1] ^= s_[2];
        s_[0] ^= s_[3];
        s_[2] ^= t;
        s_[3] = rotl(s_[3], 45);
        return result;
    }

    /// Uniform in [0, 1) with 53 random bits.
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

    /// Uniform in [lo, hi).
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

    /// Standard normal deviate.
    double normal()
    {
        if (hasSpare_) {
            hasSpare_ = false;
            return spare_;
        }
        double u1 = uniform();
        while (u1 <= 0.0)
            u1 = uniform();
        const double u2 = uniform();
        const double radius = std::sqrt(-2.0 * std::log(u1));
        const double angle = 6.283185307179586 * u2;
        spare_ = radius * std::sin(angle);
        hasSpare_ = true;
        return radius * std::cos(angle);
    }

    /// Derives an independent stream (for example one per seed or per network).
    static std::uint64_t mix(std::uint64_t a, std::uint64_t b)
    {
        std::uint64_t v = a * 0x9E3779B97F4A7C15ULL + b + 0x632BE59BD9B4E019ULL;
        v = (v ^ (v >> 30)) * 0xBF58476D1CE4E5B9ULL;
        v = (v ^ (v >> 27)) * 0x94D049BB133111EBULL;
        return v ^ (v >> 31);
    }

    // Full state, for saving and restoring an agent exactly.
    struct State {
        std::array<std::uint64_t, 4> words{};
        bool hasSpare = false;
        double spare = 0.0;
    };
    State state() const { return State{s_, hasSpare_, spare_}; }
    void setState(const State& st)
    {
        s_ = st.words;
        hasSpare_ = st.hasSpare;
        spare_ = st.spare;
    }

private:
    static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

    std::array<std::uint64_t, 4> s_{};
    bool hasSpare_ = false;
    double spare_ = 0.0;
};

} // namespace hbac
