// cli/cmd_compare.cpp — `tileshade compare A.exr B.exr [--json]`: error metrics of B against A.
#include <iostream>

#include "cli/commands.h"
#include "scene/image_compare.h"

namespace tileshade::cli {

int runCompare(const Argv& argv) {
  const CommandSpec spec{
      "compare",
      "tileshade compare REFERENCE.exr TEST.exr [--json]",
      "Compares TEST against REFERENCE: max abs, max rel, mean rel and p99 rel error (relative\n"
      "error per channel over pixels whose reference max(R,G,B) >= 1e-3), PSNR after a fixed\n"
      "tonemap (x/(1+x), sRGB, MAX 1), differing pixels, and NaN/Inf counts of each file.\n"
      "Exit status 0 when compared (whatever the difference), 1 on error.",
      {{"json", "", "print the metrics as JSON"}},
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
  std::cout << (args.has("json") ? compareResultToJson(r) : compareResultToText(r));
  return 0;
}

}  // namespace tileshade::cli
