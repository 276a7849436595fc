// overlay_runtime/kernel_resolver.h — chooses the kernel a worker runs for a subtile's key.
#pragma once
#include "master_shader/kernel_abi.h"
#include "permutations/kernel_isa.h"
#include "permutations/permutation_key.h"

namespace tileshade {

/// How a subtile's kernel was chosen.
enum class KernelResolution : uint8_t { Uber = 0, Exact = 1, Superset = 2 };

/// What the overlay cache did for one lookup (None: no cache, e.g. --mode uber).
enum class CacheEvent : uint8_t { None = 0, Hit = 1, Miss = 2, TooLarge = 3 };

struct KernelChoice {
  ts_KernelEntry entry = nullptr;
  KernelResolution resolution = KernelResolution::Uber;
  bool resident_substitute = false;  ///< a resident superset served instead of a load
  CacheEvent cache = CacheEvent::None;
  uint16_t evictions = 0;            ///< evictions this lookup's load caused
  uint32_t run_key = 0;              ///< key bits of the kernel that runs
};

/// One per worker (a resolver may keep per-worker state such as an overlay cache). resolve()
/// is on the per-subtile path: it must not allocate, and it always returns a runnable kernel.
class KernelResolver {
 public:
  virtual ~KernelResolver() = default;
  virtual KernelChoice resolve(PermutationKey key) = 0;
};

/// The kernel's math accuracy tier (master_shader/kernel_math.h, TS_MATH_*): compile-time, so a
/// tier other than Shipping is a separate host-linked übershader (exact specular, --mode uber).
enum class KernelMath : uint8_t {
  Shipping,    ///< 1/sqrt as IEEE sqrt and divide (1.5 ULP), exp2/log2 minimax 6 / atanh 3 (~1e-7)
  Rsqrt3,      ///< rsqrt with 3 Newton steps (shipping until docs/performance.md section 10)
  Rsqrt2,      ///< rsqrt with 2 Newton steps
  Rsqrt1,      ///< rsqrt with 1 Newton step
  FastExpLog,  ///< exp2/log2 (and pow) by degree-5 polynomials (~1e-5)
  PrevExpLog,  ///< exp2/log2 by degree 7/9 (~1e-7; shipping until docs/performance.md section 18)
};

/// The host-linked übershader for an ISA and specular mode (and math tier: a tier other than
/// Shipping exists for exact specular only; null for sg).
ts_KernelEntry uberKernel(KernelIsa isa, bool specular_sg, KernelMath math = KernelMath::Shipping);

/// The static übershader (exact specular): every feature evaluated on every quad, branch-free,
/// selected by masks (master_shader.c, TS_STATIC_UBER). Only `tileshade bench` runs it.
ts_KernelEntry staticUberKernel(KernelIsa isa);

/// Always the übershader (--mode uber); static_uber: the static one (RenderOptions::static_uber);
/// math: the accuracy tier (RenderOptions::kernel_math; not with static_uber).
class UberResolver final : public KernelResolver {
 public:
  UberResolver(KernelIsa isa, bool specular_sg, bool static_uber = false, KernelMath math = KernelMath::Shipping);
  KernelChoice resolve(PermutationKey) override {
    return {entry_, KernelResolution::Uber, false, CacheEvent::None, 0, uber_bits_};
  }

 private:
  ts_KernelEntry entry_;
  uint32_t uber_bits_;
};

}  // namespace tileshade
