#pragma once
// Normal force sub-models. Each returns the signed normal force (positive pushes i away from j)
// and the tangential stiffness and damping coefficient that the friction model should use.
#include <cmath>

#include "dem/contact/contact_geometry.h"
#include "dem/particles/material.h"

namespace dem {

/// Linear spring-dashpot: F_n = k_n delta - c_n v_n, c_n = 2 zeta sqrt(m* k_n)
/// (k_n from the series rule, thesis eq 3.7; zeta from the restitution coefficient, so a binary
/// collision rebounds with exactly e). The total force may become tensile at the end of a
/// damped contact; it is not clipped, which keeps the restitution exact and matches LAMMPS and
/// LIGGGHTS "hooke" (see docs/contact-laws.md).
struct LinearSpringDashpot {
  static constexpr const char* name = "linear";
  struct Stiffness {
    real elastic_force;  ///< spring part of F_n [N], >= 0: sets the Coulomb limit
    real normal_damping, tangential_stiffness, tangential_damping;
  };
  [[gnu::always_inline]] static inline real force(const ContactGeometry& g, real normal_velocity,
                                                  const PairParameters& p, Stiffness& s) {
    const real c_n = p.linear_damping * std::sqrt(g.effective_mass * p.normal_stiffness);
    s.elastic_force = p.normal_stiffness * g.overlap;
    s.normal_damping = c_n;
    s.tangential_stiffness = p.tangential_stiffness;
    s.tangential_damping = p.tangential_damping_ratio * c_n;
    return s.elastic_force - c_n * normal_velocity;
  }
};

/// Hertz-Mindlin: F_n = (4/3) E* sqrt(R*) delta^{3/2} - c_n v_n, with the Tsuji-type dashpot
/// c_n = -2 sqrt(5/6) beta sqrt(S_n m*), S_n = 2 E* a, a = sqrt(R* delta) (Johnson 1985;
/// Tsuji et al. 1992). Tangential: Mindlin no-slip stiffness k_t = 8 G* a, damping
/// tangential_damping_ratio x (-2 sqrt(5/6) beta sqrt(k_t m*)).
struct HertzMindlin {
  static constexpr const char* name = "hertz";
  using Stiffness = LinearSpringDashpot::Stiffness;
  static real force(const ContactGeometry& g, real normal_velocity, const PairParameters& p,
                    Stiffness& s) {
    const real a = std::sqrt(g.effective_radius * g.overlap);  // contact radius
    const real normal_tangent_stiffness = 2 * p.effective_modulus * a;
    const real c_n = p.hertz_damping * std::sqrt(normal_tangent_stiffness * g.effective_mass);
    const real k_t = 8 * p.effective_shear_modulus * a;
    s.elastic_force = four_thirds * p.effective_modulus * a * g.overlap;
    s.normal_damping = c_n;
    s.tangential_stiffness = k_t;
    s.tangential_damping =
        p.tangential_damping_ratio * p.hertz_damping * std::sqrt(k_t * g.effective_mass);
    return s.elastic_force - c_n * normal_velocity;
  }
};

}  // namespace dem
