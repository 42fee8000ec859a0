#pragma once

#include <QString>

/// `hbac --bench`: training speed at maximum speed with the window open, against the same run
/// headless, and the GUI thread's timer latency with 100,000 trials already plotted. Prints JSON.
int runGuiBench(double seconds, bool markdown = false);

/// `hbac --bench-open [AGENT]`: how long the window takes to open an agent file, from
/// the request to the run shown, and the GUI thread's timer latency meanwhile (the window stays
/// responsive while the worker reads). Without AGENT it first writes a 50 MB agent (Table 2's
/// hierarchy in its first model phase, with 200,000 model samples and 60,000 held out). Prints
/// JSON, or with `markdown` a table; exit 1 when the file is refused.
int runOpenBench(QString path, bool markdown = false);
