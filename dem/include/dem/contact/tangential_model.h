#pragma once
// Incremental tangential spring with Coulomb limit (Cundall & Strack 1979).
// History: the tangential spring displacement xi (3 doubles), kept in the current tangent
// plane. Each step: rotate xi into the new tangent plane (keeping its length), add v_t dt,
// F_t = -k_t xi - c_t v_t; if |F_t| > mu F_n,el, scale F_t back onto the Coulomb cone and reset
// xi so that the spring alone would give the limited force (slip).
// The limit uses the elastic part F_n,el >= 0 of the normal force: the dashpot term integrates to
// zero over a contact (its coefficient depends on the overlap only), so the friction impulse of a
// sliding impact is exactly mu times the normal impulse (1 + e) m* v_n, as rigid-body impact
// theory has it (Chung & Ooi 2011 tests 4 and 6), and a contact pulled into tension by its dashpot
// carries no friction.
#include <algorithm>
#include <cmath>

#include "dem/contact/contact_geometry.h"

namespace dem {

struct CoulombTangential {
  static constexpr std::size_t history_size = 3;

  [[gnu::always_inline]] static inline Vec3 force(const Vec3& normal,
                                                  const Vec3& tangential_velocity,
                                                  real elastic_normal_force, real stiffness,
                                                  real damping, real friction, real dt,
                                                  real* history) {
    Vec3 spring(history[0], history[1], history[2]);
    // Keep the spring in the tangent plane of the current normal, preserving its length. The
    // normal turns little per step, so the rescale is skipped when it is below round-off.
    const real length2 = spring.squaredNorm();
    if (length2 > 0) {
      const real along = spring.dot(normal);
      if (along * along > 1e-14 * length2) {
        spring -= along * normal;
        const real projected2 = length2 - along * along;
        if (projected2 > 0) spring *= std::sqrt(length2 / projected2);
      }
    }
    spring += tangential_velocity * dt;

    Vec3 f = -stiffness * spring - damping * tangential_velocity;
    const real limit = friction * std::max(elastic_normal_force, real(0));
    const real magnitude2 = f.squaredNorm();
    if (magnitude2 > limit * limit) {  // sliding: the only case that needs |F_t|
      f *= limit / std::sqrt(magnitude2);
      // Spring consistent with the limited force: -k xi - c v = f.
      spring = stiffness > 0 ? Vec3(-(f + damping * tangential_velocity) / stiffness) : Vec3::Zero();
    }
    history[0] = spring.x();
    history[1] = spring.y();
    history[2] = spring.z();
    return f;
  }
};

}  // namespace dem
