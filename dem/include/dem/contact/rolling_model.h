#pragma once
// Rolling resistance, two sub-models (Ai, Chen, Rotter & Ooi 2011, Powder Technol. 206:269):
//  - type A, constant directional torque: M_r = -mu_r R* |F_n| omega_rel / |omega_rel|. No
//    history; at rest its sign follows the spin, which flips every step, so a held body chatters
//    and creeps at O(dt) (docs/dem-numerics.md).
//  - type C, the elastic-plastic spring-dashpot (EPSD): an incremental rolling spring
//    M_k -= k_r omega_rel dt, limited to |M_k| <= mu_r R* |F_n| (the same plastic torque as
//    type A), k_r = k_t R*^2 (Wensrich & Katterfeld 2012, Powder Technol. 217:409), plus a
//    viscous moment M_d = -C_r omega_rel while the spring is elastic (Ai's f = 0: none once
//    fully mobilised), C_r = 2 eta_r sqrt(I_r k_r). A held body is held by a static moment and
//    does not creep; a fully mobilised roll is type A's. eta_r = 0 (the default) is the spring
//    alone (Iwashita & Oda's form), which rings without loss below the limit.
//    I_r = (7/5) m* R*^2 is the inertia about the contact point of a sphere rocking on a wall,
//    where eta_r is the exact damping ratio of the rocking; the law sees only m* and R*, so
//    between two equal spheres C_r is half of Ai et al.'s [1/(I_i + m_i r_i^2) + ...]^-1 form.
// Optional per material (mu_r = 0 switches either off); coke grains are clumps whose shape
// already resists rolling, so rolling resistance is off by default.
#include <cmath>

#include "dem/contact/contact_geometry.h"

namespace dem {

/// Which rolling-resistance sub-model the contacts use when rolling resistance is on.
enum class RollingModel { constant_torque, elastic_plastic_spring };

struct ConstantRollingTorque {
  static constexpr const char* name = "constant_torque";
  static Vec3 torque(const ContactGeometry& g, const ContactKinematics& k, real normal_force,
                     real rolling_friction) {
    // Only the rolling part of the relative spin (perpendicular to the normal) is resisted.
    Vec3 w = k.relative_angular_velocity;
    w -= w.dot(g.normal) * g.normal;
    const real magnitude = w.norm();
    if (magnitude < 1e-12 || rolling_friction == 0) return Vec3::Zero();
    return -(rolling_friction * g.effective_radius * std::abs(normal_force) / magnitude) * w;
  }
};

struct ElasticPlasticRollingSpring {
  static constexpr const char* name = "epsd";
  /// History: the rolling moment on body i (3 doubles), kept in the current tangent plane.
  static constexpr std::size_t history_size = 3;

  /// The moment on body i (spring and dashpot); the history keeps the spring part only.
  static Vec3 torque(const ContactGeometry& g, const ContactKinematics& k, real normal_force,
                     real tangential_stiffness, real rolling_friction, real rolling_damping_ratio,
                     real* history) {
    Vec3 moment(history[0], history[1], history[2]);
    rotate_into_plane(g.normal, moment);
    Vec3 w = k.relative_angular_velocity;
    w -= w.dot(g.normal) * g.normal;
    const real r = g.effective_radius;
    moment -= (tangential_stiffness * r * r * k.dt) * w;
    const real limit = rolling_friction * r * std::abs(normal_force);
    const real magnitude2 = moment.squaredNorm();
    const bool mobilised = magnitude2 > limit * limit;
    if (mobilised) moment *= limit / std::sqrt(magnitude2);  // rolling: plastic
    history[0] = moment.x();
    history[1] = moment.y();
    history[2] = moment.z();
    if (mobilised || rolling_damping_ratio == 0) return moment;
    // C_r = 2 eta_r sqrt(I_r k_r) with I_r = 1.4 m* R*^2 and k_r = k_t R*^2.
    const real c_r = 2 * rolling_damping_ratio * r * r * std::sqrt(1.4 * g.effective_mass * tangential_stiffness);
    return moment - c_r * w;
  }
};

}  // namespace dem
