// build_tools/blob_probe.cpp — the parent's verdict on the exit of probe-blob (the child).
#include "build_tools/blob_probe.h"

#include <signal.h>
#include <string.h>

#include <chrono>

#include "build_tools/process.h"

namespace tileshade::build {

const char* probeOutcomeName(ProbeOutcome o) {
  switch (o) {
    case ProbeOutcome::Passed: return "passed";
    case ProbeOutcome::Differs: return "differs";
    case ProbeOutcome::WroteOutside: return "wrote-outside";
    case ProbeOutcome::Crashed: return "crashed";
    case ProbeOutcome::TimedOut: return "timed-out";
    case ProbeOutcome::Refused: return "refused";
    case ProbeOutcome::Failed: return "failed";
  }
  return "?";
}

ProbeVerdict probeBlob(const std::vector<std::string>& command, const std::string& blob_file,
                       const std::string& uber_file, double time_limit_seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> argv = command;
  for (const std::string& a : {std::string("probe-blob"), std::string("--blob"), blob_file, std::string("--uber"), uber_file})
    argv.push_back(a);
  bool timed_out = false;
  const ProcessResult p = runProcessLimited(argv, time_limit_seconds, &timed_out);
  ProbeVerdict v;
  v.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::string said = p.out + p.err;
  while (!said.empty() && (said.back() == '\n' || said.back() == ' ')) said.pop_back();
  if (timed_out) {
    v.outcome = ProbeOutcome::TimedOut;
    v.reason = "still running after " + std::to_string(time_limit_seconds).substr(0, 4) + " s on a probe subtile (killed)";
  } else if (!p.started()) {
    v.outcome = ProbeOutcome::Failed;
    v.reason = p.err;
  } else if (p.exit_code > 128) {
    v.outcome = ProbeOutcome::Crashed;
    const int sig = p.exit_code - 128;
    v.reason = "the kernel died of signal " + std::to_string(sig) +
               (sigabbrev_np(sig) ? std::string(" (SIG") + sigabbrev_np(sig) + ")" : std::string());
    if (!said.empty()) v.reason += ": " + said;  // the child's own line: subtile and address
  } else if (p.exit_code == 0) {
    v.outcome = ProbeOutcome::Passed;
    v.reason = said;
  } else {
    v.outcome = p.exit_code == kProbeExitDiffers       ? ProbeOutcome::Differs
                : p.exit_code == kProbeExitWroteOutside ? ProbeOutcome::WroteOutside
                : p.exit_code == kProbeExitRefused      ? ProbeOutcome::Refused
                                                   : ProbeOutcome::Failed;
    v.reason = said.empty() ? "probe exited with status " + std::to_string(p.exit_code) : said;
  }
  return v;
}

}  // namespace tileshade::build
