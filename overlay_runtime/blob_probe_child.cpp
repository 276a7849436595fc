// overlay_runtime/blob_probe_child.cpp — probe-blob: loads a blob and its übershader, runs both on
// synthetic subtiles under a fault handler, compares every output bit.
#include "overlay_runtime/blob_probe_child.h"

#include <signal.h>
#include <string.h>
#include <unistd.h>

#include <cstdio>
#include <iostream>

#include "command_line/arguments.h"
#include "overlay_runtime/catalog.h"
#include "overlay_runtime/executable_memory.h"
#include "overlay_runtime/synthetic_subtile.h"
#include "permutations/blob_probe_protocol.h"
#include "scene/atomic_file.h"

namespace tileshade {

namespace {
volatile sig_atomic_t g_probe_subtile = -1;  // the subtile being shaded (-1: not in a kernel)

/// The child's fault handler: one line naming the signal, the faulting address and the probe
/// subtile, then the signal again with its default action, so the parent sees the real signal
/// even when a runtime (a sanitizer, a crash reporter) had installed its own handler.
void onKernelFault(int sig, siginfo_t* info, void*) {
  char line[160];
  const char* abbrev = sigabbrev_np(sig);
  const int n = snprintf(line, sizeof line, "probe subtile %d: the kernel raised SIG%s at address %p\n",
                         int(g_probe_subtile), abbrev ? abbrev : "?", info ? info->si_addr : nullptr);
  if (n > 0) (void)!write(STDOUT_FILENO, line, size_t(n) < sizeof line ? size_t(n) : sizeof line - 1);
  signal(sig, SIG_DFL);
  raise(sig);
}

/// Installs onKernelFault for the synchronous faults a kernel can cause, on its own stack.
void catchKernelFaults() {
  static char alt_stack[64 * 1024];
  stack_t ss{};
  ss.ss_sp = alt_stack;
  ss.ss_size = sizeof alt_stack;
  sigaltstack(&ss, nullptr);
  struct sigaction sa{};
  sa.sa_sigaction = onKernelFault;
  sa.sa_flags = SA_SIGINFO | SA_ONSTACK | SA_RESETHAND;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGTRAP}) sigaction(sig, &sa, nullptr);
}
}  // namespace

int runProbeBlobCommand(const std::vector<std::string>& argv, const std::string& program) {
  const command_line::CommandSpec cmd{"probe-blob", program + " probe-blob --blob FILE --uber FILE",
                             "Runs a permutation blob and the übershader blob of its mode on synthetic subtiles of\n"
                             "exactly the blob's features and compares every output bit (the probe `watch` runs in\n"
                             "a child process before a blob may render). Exit 0: identical; 3: differs; 4: wrote\n"
                             "outside its output; 5: a blob was refused.",
                             {{"blob", "FILE", "the permutation blob (.bin)"}, {"uber", "FILE", "the übershader blob (.bin)"}},
                             0, 0, program};
  command_line::Arguments args;
  std::string err;
  if (!args.parse(cmd, argv, &err)) {
    std::cerr << program << " probe-blob: " << err << "\n";
    return 2;
  }
  if (args.wantsHelp()) {
    std::cout << command_line::helpText(cmd);
    return 0;
  }
  if (!args.has("blob") || !args.has("uber")) {
    std::cerr << program << " probe-blob: --blob and --uber are required\n";
    return 2;
  }
  Catalog catalog;
  // --blob equal to --uber probes the übershader against itself: a crash, hang or outside write.
  const bool self = args.get("blob") == args.get("uber");
  for (const char* which : {"uber", "blob"}) {
    if (self && std::string(which) == "blob") break;
    std::string bytes;
    if (!readFileBytes(args.get(which), 64u << 20, &bytes, &err)) {
      std::cout << args.get(which) << ": " << err << "\n";
      return kProbeExitRefused;
    }
    if (!catalog.addBlob(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), args.get(which))) {
      std::cout << args.get(which) << ": " << catalog.refusals().back().reason << "\n";
      return kProbeExitRefused;
    }
  }
  const CatalogEntry& uber = catalog.entries()[0];
  const CatalogEntry& blob = catalog.entries()[self ? 0 : 1];
  PermutationKey mode;
  mode.set(Feature::SpecSg, blob.info.key.has(Feature::SpecSg));
  if (uber.info.key != uberKey(mode) || uber.info.isa != blob.info.isa) {
    std::cout << args.get("uber") << ": not the übershader " << keyToId(uberKey(mode)) << " for "
              << isaName(blob.info.isa) << "\n";
    return kProbeExitRefused;
  }
  ExecutableMemory mem;
  const size_t uber_at = (blob.code.size() + 63) / 64 * 64;
  if (!mem.create(uber_at + uber.code.size(), &err)) {
    std::cout << err << "\n";
    return 1;
  }
  mem.load(0, blob.code.data(), blob.code.size());
  mem.load(uber_at, uber.code.data(), uber.code.size());
  const auto entry = [&](size_t at, uint32_t offset) {
    return reinterpret_cast<ts_KernelEntry>(const_cast<uint8_t*>(mem.executable()) + at + offset);
  };
  const ts_KernelEntry run_blob = entry(0, blob.info.entry_offset), run_uber = entry(uber_at, uber.info.entry_offset);
  catchKernelFaults();
  for (uint32_t variant = 0; variant < kProbeSubtiles; ++variant) {
    const SyntheticSubtile st = makeSyntheticSubtile(blob.info.key, variant);
    g_probe_subtile = int(variant);
    const KernelRun want = runOnSyntheticSubtile(run_uber, st);
    const KernelRun got = runOnSyntheticSubtile(run_blob, st);
    g_probe_subtile = -1;
    if (got.wrote_outside) {
      std::cout << "probe subtile " << variant << ": the kernel wrote outside its output, accumulator or counters\n";
      return kProbeExitWroteOutside;
    }
    for (size_t i = 0; i < want.rgba.size(); ++i) {
      if (got.rgba[i] == want.rgba[i]) continue;
      const size_t px = i / 4;
      char hex[64];
      snprintf(hex, sizeof hex, "0x%04x, the übershader 0x%04x", got.rgba[i], want.rgba[i]);
      std::cout << "probe subtile " << variant << ", pixel (" << px % TS_TILE_SIZE << "," << px / TS_TILE_SIZE
                << ") channel " << "RGBA"[i % 4] << ": the kernel wrote " << hex << "\n";
      return kProbeExitDiffers;
    }
  }
  std::cout << "identical to the übershader on " << kProbeSubtiles << " probe subtiles of "
            << keyToNames(blob.info.key) << "\n";
  return 0;
}

}  // namespace tileshade
