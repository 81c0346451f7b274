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

  static Vec3 force(const Vec3& normal, const Vec3& tangential_velocity, real elastic_normal_force,
                    real stiffness, real damping, real friction, real dt, real* history) {
    Vec3 spring(history[0], history[1], history[2]);
    // Keep the spring in the tangent plane of the current normal, preserving its length.
    const real length = spring.norm();
    spring -= spring.dot(normal) * normal;
    const real projected = spring.norm();
    if (projected > 0) spring *= length / projected;
    spring += tangential_velocity * dt;

    Vec3 f = -stiffness * spring - damping * tangential_velocity;
    const real limit = friction * std::max(elastic_normal_force, real(0));
    const real magnitude = f.norm();
    if (magnitude > limit) {
      if (magnitude > 0) {
        f *= limit / magnitude;
        // Spring consistent with the limited force: -k xi - c v = f.
        spring = stiffness > 0 ? Vec3(-(f + damping * tangential_velocity) / stiffness)
                               : Vec3::Zero();
      }
    }
    history[0] = spring.x();
    history[1] = spring.y();
    history[2] = spring.z();
    return f;
  }
};

}  // namespace dem
