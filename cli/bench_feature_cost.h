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

/// Cycles per shaded (light, quad) pair of the übershader's light loop on a diffuse point light
/// (the row `per shaded light-quad, diffuse point`), measured in about 0.1 s. On this project's VM
/// the same code takes about 16 when its FP pipes are not shared and 25 when they are
/// (docs/performance.md section 1), so `bench` prints it before and after its tables
/// (bench_machine_moment.h).
double diffuseLightQuadCycles();

}  // namespace tileshade::cli
