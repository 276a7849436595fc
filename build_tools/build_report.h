// build_tools/build_report.h — the closing report of a build, Unity-style funnel: key space ->
// canonical -> requested -> up to date / cached / compiled / failed, then code sizes per ISA,
// compile times per blob and the wall time.
#pragma once
#include <string>
#include <vector>

#include "build_tools/build_record.h"
#include "build_tools/key_selection.h"

namespace tileshade::build {

struct BuildSummary {
  KeySelection selection;
  std::vector<KernelIsa> isas;
  std::vector<BlobRecord> built;       ///< records of the requested blobs that exist now
  std::vector<bool> ran;               ///< per built record: produced by this run (else up to date)
  std::vector<std::string> failed;     ///< stems that failed
  double profile_seconds = 0;
  double ninja_seconds = 0;           ///< building the blobs (ninja, or the in-process pool)
  std::string compile_path = "ninja"; ///< which of the two: "ninja" or "in process"
  double wall_seconds = 0;
  int jobs = 1;
};

std::string formatReport(const BuildSummary& s);

}  // namespace tileshade::build
