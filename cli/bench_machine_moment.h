// cli/bench_machine_moment.h — what kind of moment a shared machine is in: `bench` prints it
// before and after its tables, so each table says whether its machine was contended.
#pragma once

namespace tileshade::cli {

/// Gigabytes per second of a 64 MiB memory copy (best of three): this VM's memory-bound phases
/// (the G-buffer and light copies) slow down when its neighbours use the memory, which the FP
/// figure of printMachineMoment does not show.
double copyGigabytesPerSecond();

/// One line: the light loop's cycles per shaded diffuse light-quad (bench_feature_cost.h) and the
/// copy's bandwidth, now (`when`: "start" or "end").
void printMachineMoment(const char* when);

}  // namespace tileshade::cli
