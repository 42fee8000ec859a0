// hbac-cli merge: its options, their help, and what it does.
#include "../Command.hpp"

namespace cli {
namespace {

struct MergeOptions {
    std::vector<std::string> shards;
    std::optional<std::string> out;
};

int cmdMerge(const MergeOptions& o)
{
    std::vector<json> shards;
    for (const std::string& name : o.shards) {
        json j;
        try {
            j = hbac::readJsonFile(name, "shard");
        } catch (const hbac::FileError& e) {
            throw UsageError(e.what());
        }
        if (!j.is_object())
            throw UsageError(hbac::quoted(name) + " is not a sweep output (not a JSON object)");
        shards.push_back(std::move(j));
    }
    if (shards.empty())
        throw UsageError("merge needs the output files of `sweep --shard I/N`");
    std::vector<PathOption> inputs;
    for (const std::string& name : o.shards)
        inputs.push_back({"the shard", name});
    checkOutputs({{"--out", o.out}}, inputs);
    json merged;
    try {
        merged = hbac::isStudyResult(shards.front()) ? hbac::mergeStudies(shards, o.shards)
                                                     : hbac::mergeSweeps(shards, o.shards);
    } catch (const std::exception& e) {
        throw UsageError(e.what());
    }
    emit(merged, o.out);
    return 0;
}

/// The options of `hbac-cli merge` and their help.
void mergeOptions(CLI::App& s, MergeOptions& o)
{
    s.description("Combine the outputs of sweep --shard 1/N ... N/N into the unsharded result");
    s.add_option("SHARD.json", o.shards, "the outputs of sweep --shard I/N, in any order")
        ->type_name("");
    addFile(s, "--out", o.out, "also write the merged result to FILE");
}

} // namespace

Command addMerge(CLI::App& app) { return makeCommand(app, "merge", mergeOptions, cmdMerge); }

} // namespace cli
