// cli/cmd_compare.cpp — `tileshade compare A.exr B.exr [--json] [--flip] [--flip-map F.png]`: error metrics of B against A.
#include <cstdio>
#include <iostream>

#include "cli/commands.h"
#include "cli/flip_png.h"
#include "scene/atomic_file.h"
#include "scene/flip.h"
#include "scene/image_compare.h"

namespace tileshade::cli {

int runCompare(const Argv& argv) {
  const CommandSpec spec{
      "compare",
      "tileshade compare REFERENCE.exr TEST.exr [--json] [--flip] [--flip-map F.png] [--flip-hdr-map F.png]",
      "Compares TEST against REFERENCE: max abs, max rel, mean rel and p99 rel error (relative\n"
      "error per channel over pixels whose reference max(R,G,B) >= 1e-3), PSNR after a fixed\n"
      "tonemap (x/(1+x), sRGB, MAX 1), differing pixels, and NaN/Inf counts of each file.\n"
      "--flip adds FLIP (Andersson et al. 2020/2021): LDR-FLIP on the same tonemap and HDR-FLIP\n"
      "(exposures from the reference), mean / p99 / max of each map, at 67.02 pixels per degree.\n"
      "Exit status 0 when compared (whatever the difference), 1 on error.",
      {{"json", "", "print the metrics as JSON"},
       {"flip", "", "add LDR-FLIP and HDR-FLIP figures"},
       {"flip-map", "F.png", "write the LDR-FLIP error map (implies --flip)"},
       {"flip-hdr-map", "F.png", "write the HDR-FLIP error map (implies --flip)"}},
      2,
      2};
  Arguments args;
  if (int rc = handleParse(spec, args, argv); rc >= 0) return rc;
  FloatImage a, b;
  std::string err;
  if (!readFloatExr(args.positionals()[0], &a, &err)) return fail("compare", err);
  if (!readFloatExr(args.positionals()[1], &b, &err)) return fail("compare", err);
  CompareResult r;
  if (!compareImages(a, b, &r, &err)) return fail("compare", err);
  const bool flip = args.has("flip") || args.has("flip-map") || args.has("flip-hdr-map");
  if (!flip) {
    std::cout << (args.has("json") ? compareResultToJson(r) : compareResultToText(r));
    return 0;
  }
  FlipMap ldr, hdr;
  FlipExposures ex;
  const double ppd = flipDefaultPixelsPerDegree();
  if (!ldrFlipOfHdr(a, b, ppd, &ldr, &err) || !hdrFlip(a, b, ppd, &hdr, &ex, &err)) return fail("compare", err);
  OutputTransaction outputs;
  for (const auto& [flag, map] : {std::pair<const char*, const FlipMap*>{"flip-map", &ldr}, {"flip-hdr-map", &hdr}}) {
    if (!args.has(flag)) continue;
    const std::string path = args.get(flag, "");
    std::vector<uint8_t> png;
    if (!encodePngRgba(flipMapImage(*map), &png, &err)) return fail("compare", path + ": " + err);
    if (!outputs.stage(path, std::string(png.begin(), png.end()), &err)) return fail("compare", err);
  }
  if (outputs.size() > 0 && !outputs.commitAll(&err)) return fail("compare", err);
  char buf[512];
  if (args.has("json")) {
    std::string j = compareResultToJson(r);
    while (!j.empty() && (j.back() == '\n' || j.back() == '}')) j.pop_back();
    std::snprintf(buf, sizeof buf,
                  ",\n  \"ldr_flip_mean\": %.6g, \"ldr_flip_p99\": %.6g, \"ldr_flip_max\": %.6g,\n"
                  "  \"hdr_flip_mean\": %.6g, \"hdr_flip_p99\": %.6g, \"hdr_flip_max\": %.6g,\n"
                  "  \"hdr_flip_exposures\": {\"start\": %.6g, \"stop\": %.6g, \"count\": %d}\n}\n",
                  ldr.mean(), ldr.quantile(0.99), ldr.quantile(1.0), hdr.mean(), hdr.quantile(0.99), hdr.quantile(1.0),
                  ex.start, ex.stop, ex.count);
    std::cout << j << buf;
  } else {
    std::snprintf(buf, sizeof buf,
                  "LDR-FLIP      mean %.6f  p99 %.6f  max %.6f   (compare tonemap)\n"
                  "HDR-FLIP      mean %.6f  p99 %.6f  max %.6f   (exposures %.3f .. %.3f, %d)\n",
                  ldr.mean(), ldr.quantile(0.99), ldr.quantile(1.0), hdr.mean(), hdr.quantile(0.99), hdr.quantile(1.0),
                  ex.start, ex.stop, ex.count);
    std::cout << compareResultToText(r) << buf;
  }
  return 0;
}

}  // namespace tileshade::cli
