// SIMD kernel of the linear spring-dashpot + Coulomb contact (see linear_contact_block.h).
// One body, written with GCC vector extensions, is instantiated for 2 lanes (SSE2, the x86-64
// baseline) and for 4 lanes in a function compiled with target("avx2") (no "fma": contraction
// would change the last bits against the scalar law). The CPU is asked once which one runs.
#include "dem/contact/linear_contact_block.h"

#include <cstring>

namespace dem {

namespace {

typedef double v2d __attribute__((vector_size(16)));
typedef long long v2m __attribute__((vector_size(16)));
typedef double v4d __attribute__((vector_size(32)));
typedef long long v4m __attribute__((vector_size(32)));

namespace sse2 {
struct Isa {
  static constexpr int width = 2;
  using V = v2d;
  using M = v2m;
  [[gnu::always_inline]] static inline V sqrt(V a) { return __builtin_ia32_sqrtpd(a); }
  [[gnu::always_inline]] static inline bool any(M m) { return __builtin_ia32_movmskpd(V(m)) != 0; }
};
#include "linear_contact_kernel.inc"
}  // namespace sse2

#pragma GCC push_options
#pragma GCC target("avx2")
namespace avx2 {
struct Isa {
  static constexpr int width = 4;
  using V = v4d;
  using M = v4m;
  [[gnu::always_inline]] static inline V sqrt(V a) { return __builtin_ia32_sqrtpd256(a); }
  [[gnu::always_inline]] static inline bool any(M m) { return __builtin_ia32_movmskpd256(V(m)) != 0; }
};
#include "linear_contact_kernel.inc"
}  // namespace avx2
#pragma GCC pop_options

bool detect_avx2() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
}

}  // namespace

bool cpu_has_avx2() {
  static const bool have = detect_avx2();
  return have;
}

void evaluate_linear_block(LinearContactBlock& b, int count, real dt, VectorIsa isa) {
  const bool have_avx2 = cpu_has_avx2();
  if (isa == VectorIsa::best) isa = have_avx2 ? VectorIsa::avx2 : VectorIsa::sse2;
  if (isa == VectorIsa::avx2 && have_avx2)
    avx2::kernel(b, count, dt);
  else
    sse2::kernel(b, count, dt);
}

}  // namespace dem
