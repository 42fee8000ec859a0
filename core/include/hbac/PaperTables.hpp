#pragma once
// The paper's experiments and its published figures (Jameson 1990, Tables 1 and 2, Sec. 5.1),
// with the preset and the number of seeds each is reproduced with. Used by `hbac-cli reproduce`
// and the workbench's "Reproduce the paper".

#include <vector>

namespace hbac {

struct PaperRow {
    const char* table;  ///< "1", "2" or "ri"
    const char* label;
    const char* preset; ///< file name in presets/
    int seeds;
    const char* successRatio;
    const char* meanTrials; ///< N_ave
    const char* meanSteps;  ///< M_ave
    /// The same experiment with only what the paper specifies (presets/paper/), or nullptr.
    const char* paperSetting = nullptr;
};

inline const std::vector<PaperRow>& paperRows()
{
    static const std::vector<PaperRow> rows = {
        {"1", "Table 1, case 1: Indirect, 50 Hz", "table1-case1-indirect-50hz.json", 30, "6/30", "860", "110,000", "paper/table1-case1-indirect-50hz.json"},
        {"1", "Table 1, case 2: Indirect, 25 Hz", "table1-case2-indirect-25hz.json", 30, "15/30", "686", "47,500", "paper/table1-case2-indirect-25hz.json"},
        {"1", "Table 1, case 3: Indirect, 17 Hz", "table1-case3-indirect-17hz.json", 30, "14/30", "760", "35,500", "paper/table1-case3-indirect-17hz.json"},
        {"1", "Table 1, case 4: Direct, 50 Hz", "table1-case4-direct-50hz.json", 30, "18/20", "≈20,000", "NA", "paper/table1-case4-direct-50hz.json"},
        {"1", "Table 1, case 5: Direct, 25 Hz", "table1-case5-direct-25hz.json", 30, "3/10", "2,300", "380,000", "paper/table1-case5-direct-25hz.json"},
        {"1", "Table 1, case 6: Direct, 17 Hz", "table1-case6-direct-17hz.json", 30, "11/30", "1,100", "120,000", "paper/table1-case6-direct-17hz.json"},
        {"2", "Table 2: two-level Indirect (ERL)", "table2-indirect-erl.json", 10, "9/10", "160 (IV)", "≈300,000"},
        {"2", "Table 2: two-level Direct (ERL)", "table2-direct-erl.json", 10, "—", "450 (II)", "≈700,000"},
        {"ri", "Sec. 5.1: RI, two-level Indirect", "ri-indirect.json", 15, "5/15", "470 (IV)", "≈355,000"},
    };
    return rows;
}

} // namespace hbac
