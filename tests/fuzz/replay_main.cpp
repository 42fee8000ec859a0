// A seeded, deterministic run of the fuzz target for the test suite: every file of the corpus,
// then mutations of them (byte flips, truncations, duplicated and deleted spans, numbers swapped
// for extreme values). The long coverage-guided run is libFuzzer's (see .ci/run).
#include "hbac/Rng.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv)
{
    const std::string dir = argc > 1 ? argv[1] : "corpus";
    const long iterations = argc > 2 ? std::stol(argv[2]) : 3000;
    std::vector<std::string> corpus;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        std::ifstream in(e.path(), std::ios::binary);
        std::stringstream ss;
        ss << in.rdbuf();
        corpus.push_back(ss.str());
    }
    if (corpus.empty()) {
        std::fprintf(stderr, "no corpus in %s\n", dir.c_str());
        return 1;
    }
    auto run = [](const std::string& s) {
        LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
    };
    for (const auto& c : corpus)
        run(c);
    hbac::Rng rng(20261212);
    const char* extremes[] = {"1e308", "-1e308", "0", "-1", "4294967296", "1e12", "null", "[]",
                              "{}", "\"x\"", "true", "9007199254740993"};
    for (long i = 0; i < iterations; ++i) {
        std::string s = corpus[static_cast<std::size_t>(rng.next() % corpus.size())];
        const int edits = 1 + static_cast<int>(rng.uniform() * 4);
        for (int e = 0; e < edits && !s.empty(); ++e) {
            const auto at = static_cast<std::size_t>(rng.next() % s.size());
            switch (static_cast<int>(rng.uniform() * 5)) {
            case 0: // flip a byte
                s[at] = static_cast<char>(s[at] ^ (1 << static_cast<int>(rng.uniform() * 8)));
                break;
            case 1: // truncate
                s.resize(at);
                break;
            case 2: { // duplicate a span
                const auto len = std::min<std::size_t>(s.size() - at, 1 + static_cast<std::size_t>(rng.uniform() * 64));
                s.insert(at, s.substr(at, len));
                break;
            }
            case 3: { // delete a span
                const auto len = std::min<std::size_t>(s.size() - at, 1 + static_cast<std::size_t>(rng.uniform() * 64));
                s.erase(at, len);
                break;
            }
            default: { // replace the number at or after `at` by an extreme value
                std::size_t b = s.find_first_of("-0123456789", at);
                if (b == std::string::npos)
                    break;
                std::size_t end = s.find_first_not_of("-+.eE0123456789", b);
                s.replace(b, (end == std::string::npos ? s.size() : end) - b,
                          extremes[static_cast<std::size_t>(rng.uniform() * 12) % 12]);
                break;
            }
            }
        }
        run(s);
    }
    std::printf("fuzz replay: %zu corpus files, %ld mutated inputs, no crash\n", corpus.size(), iterations);
    return 0;
}
