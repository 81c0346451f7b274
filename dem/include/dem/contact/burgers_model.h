#pragma once
// Burger's viscoelastic cohesive contact law (thesis section 3.3, used for pitch in chapters 7
// and 8), normal and tangential, with the centred finite-difference scheme of eqs 3.19-3.29.
//
// For one direction, with u the contact displacement (normal: overlap; tangential: the
// tangential displacement), f the Burger's force resisting it, u_k the Kelvin displacement:
//   A = 1 + Kk dt / (2 Ck),  B = 1 - Kk dt / (2 Ck)                                 (eq 3.20)
//   C = dt / (2 Ck A) + 1/Km + dt / (2 Cm),  D = dt / (2 Ck A) - 1/Km + dt / (2 Cm)  (eq 3.29)
//   f^{t+1}   = [u^{t+1} - u^t + (1 - B/A) u_k^t - D f^t] / C                      (eq 3.29)
//   u_k^{t+1} = [B u_k^t + dt (f^{t+1} + f^t) / (2 Ck)] / A                          (eq 3.20)
// i.e. the trapezoidal (Crank-Nicolson) rule on the Kelvin and Maxwell rate equations
// (eqs 3.18, 3.24): second order in dt for smooth loading, unconditionally stable.
//
// The increment u^{t+1} - u^t is the relative displacement over the step, v dt, with v the
// relative velocity at the contact (the velocity of the half step in velocity Verlet). A new
// contact therefore starts free of force whatever its initial overlap: an hcp pitch body with
// overlapping elements is stress free at t = 0 and cohesive as long as its contacts overlap.
//
// Contact parameters (eqs 7.14, 7.15): an element of diameter L has P_micro = L P_macro, and
// the contact of elements 1, 2 has 2 P1 P2 / (P1 + P2). For two elements of one material this
// is 4 R* P_macro with R* = r1 r2 / (r1 + r2), which is what the law uses: P_contact = 4 R*
// P_pair. P_pair is the material's macro value for pitch-pitch (eq 7.15 of two materials on
// the macro values when both are Burger's), and the Burger's material's own value when the
// partner is elastic (coke, a plate): the rigid partner adds no compliance, eq 7.15 with
// P2 -> infinity. Against a wall (R* = r) this is exactly 2 L P_macro, the rigid limit of
// eq 7.15; for coke-pitch spheres (r_c, r_p) it is softer than that limit by r_c/(r_c + r_p)
// (docs/rheology.md; a PairOverride can set the pair's values).
//
// Cohesion: the normal force may be tensile. Tension beyond sigma_t pi R*^2 breaks the bond
// (force and Kelvin displacement reset, history slot `broken` = 1); a broken contact carries
// compression only. Every contact ends when the spheres separate (zero overlap): the neighbour
// list then clears its history. Tangential: |F_t| <= mu max(F_n, 0) + tau_c pi R*^2.
//
// History per contact (history_size = 9): [0] normal Kelvin displacement u_k [m], [1] previous
// normal force f [N], [2] broken flag, [3..5] tangential Kelvin displacement (vector) [m],
// [6..8] previous tangential resisting force (vector) [N]. Tangential vectors are kept in the
// current tangent plane (rotated with the normal, lengths preserved), as in the Coulomb spring.
#include <algorithm>
#include <cmath>

#include "dem/contact/burgers_parameters.h"
#include "dem/contact/contact_geometry.h"
#include "dem/contact/rolling_model.h"
#include "dem/particles/material.h"

namespace dem {

/// Coefficients of the centred scheme for one set of contact elements and time step.
struct BurgersScheme {
  real a, b, c, d;       ///< A, B, C, D of eqs 3.20 and 3.29
  real kelvin_factor;    ///< dt / (2 Ck)

  /// @param contact  contact-scale elements [N/m, N.s/m]
  /// @param dt       time step [s] (dt = 0 gives f^{t+1} = f^t: a read-only evaluation)
  static BurgersScheme make(const BurgersElements& contact, real dt) {
    BurgersScheme s;
    s.kelvin_factor = dt / (2 * contact.kelvin_viscosity);
    s.a = 1 + contact.kelvin_stiffness * s.kelvin_factor;
    s.b = 1 - contact.kelvin_stiffness * s.kelvin_factor;
    const real maxwell_dashpot = dt / (2 * contact.maxwell_viscosity);
    s.c = s.kelvin_factor / s.a + 1 / contact.maxwell_stiffness + maxwell_dashpot;
    s.d = s.kelvin_factor / s.a - 1 / contact.maxwell_stiffness + maxwell_dashpot;
    return s;
  }
  /// New force for the displacement increment `du` (eq 3.29); updates `kelvin` (eq 3.20).
  /// `force` holds f^t on entry and f^{t+1} on return.
  [[gnu::always_inline]] inline void advance(real du, real& kelvin, real& force) const {
    const real f_new = (du + (1 - b / a) * kelvin - d * force) / c;
    kelvin = (b * kelvin + kelvin_factor * (f_new + force)) / a;
    force = f_new;
  }
  /// Kelvin update alone for an imposed new force (after a limit clipped it).
  [[gnu::always_inline]] inline real kelvin_for(real kelvin_old, real force_old, real force_new) const {
    return (b * kelvin_old + kelvin_factor * (force_new + force_old)) / a;
  }
};

/// Contact-scale elements from the pair's macro values (eqs 7.14-7.15): 4 R* P_pair.
inline BurgersElements burgers_contact_elements(const BurgersElements& pair, real effective_radius) {
  const real scale = 4 * effective_radius;
  return {scale * pair.maxwell_stiffness, scale * pair.maxwell_viscosity, scale * pair.kelvin_stiffness,
          scale * pair.kelvin_viscosity};
}

template <bool with_rolling>
struct BurgersContactLaw {
  static constexpr std::size_t history_size = 9;
  static constexpr const char* name = "burgers";

  ContactForce operator()(const ContactGeometry& g, const ContactKinematics& k, const PairParameters& p,
                          real* history) const {
    return evaluate(g, k, p, history);
  }

  static ContactForce evaluate(const ContactGeometry& g, const ContactKinematics& k, const PairParameters& p,
                               real* history) {
    ContactForce out;
    const real dt = k.dt;
    const real area = pi * g.effective_radius * g.effective_radius;
    const real normal_velocity = k.relative_velocity.dot(g.normal);  // < 0 approaching

    // Normal direction: overlap increment -v_n dt.
    const BurgersScheme sn =
        BurgersScheme::make(burgers_contact_elements(p.burgers_normal, g.effective_radius), dt);
    real kelvin = history[0], fn = history[1];
    bool broken = history[2] != 0;
    const real fn_old = fn, kelvin_old = kelvin;
    sn.advance(-normal_velocity * dt, kelvin, fn);
    if (!broken && fn < -p.tensile_strength * area) {
      broken = true;  // the bond fails: no force, no Kelvin memory from here on
      fn = 0;
      kelvin = 0;
    } else if (broken && fn < 0) {
      fn = 0;  // a broken contact carries compression only
      kelvin = sn.kelvin_for(kelvin_old, fn_old, fn);
    }
    history[0] = kelvin;
    history[1] = fn;
    history[2] = broken ? 1 : 0;

    // Tangential direction: vectors in the current tangent plane.
    const Vec3 tangential_velocity = k.relative_velocity - normal_velocity * g.normal;
    Vec3 kelvin_t(history[3], history[4], history[5]), ft(history[6], history[7], history[8]);
    rotate_into_plane(g.normal, kelvin_t);
    rotate_into_plane(g.normal, ft);
    const BurgersScheme st =
        BurgersScheme::make(burgers_contact_elements(p.burgers_tangential, g.effective_radius), dt);
    const Vec3 ft_old = ft, kelvin_t_old = kelvin_t;
    const Vec3 du = tangential_velocity * dt;
    for (int c = 0; c < 3; ++c) st.advance(du[c], kelvin_t[c], ft[c]);
    const real limit = p.friction * std::max(fn, real(0)) + (broken ? real(0) : p.shear_strength * area);
    const real magnitude2 = ft.squaredNorm();
    if (magnitude2 > limit * limit) {  // slip: the force stays on the limit
      ft *= limit / std::sqrt(magnitude2);
      for (int c = 0; c < 3; ++c) kelvin_t[c] = st.kelvin_for(kelvin_t_old[c], ft_old[c], ft[c]);
    }
    for (int c = 0; c < 3; ++c) {
      history[3 + c] = kelvin_t[c];
      history[6 + c] = ft[c];
    }

    out.normal_force = fn;
    out.force = fn * g.normal - ft;  // ft resists the tangential displacement of i
    if constexpr (with_rolling)
      out.rolling_torque = ConstantRollingTorque::torque(g, k, std::max(fn, real(0)), p.rolling_friction);
    return out;
  }
};

}  // namespace dem
