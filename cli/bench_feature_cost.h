// cli/bench_feature_cost.h — `tileshade bench`'s cost per feature per quad, in core cycles: the
// übershader and the static übershader timed on synthetic subtiles of a base key plus one feature,
// then the light loop per shaded (light, quad) pair and the floor its divisions set.
#pragma once

namespace tileshade::cli {

/// Core clock in GHz from a chain of dependent integer adds (one per cycle on x86-64): this
/// machine's VM exposes no cycle counter to perf, so cycles are calibrated from nanoseconds.
double measureCoreGhz();

/// Prints the table and the light-loop rows (kernel calls on the worker thread's core, one thread).
void runFeatureCostBench(bool quick);

}  // namespace tileshade::cli
