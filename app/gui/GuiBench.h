#pragma once
/// `hbac --bench`: training speed at maximum speed with the window open, against the same run
/// headless, and the GUI thread's timer latency with 100,000 trials already plotted. Prints JSON.
int runGuiBench(double seconds, bool markdown = false);
