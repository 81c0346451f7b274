#pragma once
// Rolling resistance, two sub-models (Ai, Chen, Rotter & Ooi 2011, Powder Technol. 206:269):
//  - type A, constant directional torque: M_r = -mu_r R* |F_n| omega_rel / |omega_rel|. No
//    history; at rest its sign follows the spin, which flips every step, so a held body chatters
//    and creeps at O(dt) (docs/dem-numerics.md).
//  - type C without its viscous part, the elastic-plastic spring (EPSD): an incremental rolling
//    spring M_r -= k_r omega_rel dt, limited to |M_r| <= mu_r R* |F_n| (the same plastic torque
//    as type A), k_r = k_t R*^2 (Wensrich & Katterfeld 2012, Powder Technol. 217:409). A held
//    body is held by a static moment and does not creep; a fully mobilised roll is type A's.
// Optional per material (mu_r = 0 switches either off); coke grains are clumps whose shape
// already resists rolling, so rolling resistance is off by default.
#include <cmath>

#include "dem/contact/contact_geometry.h"

namespace dem {

/// Which rolling-resistance sub-model the contacts use when rolling resistance is on.
enum class RollingModel { constant_torque, elastic_plastic_spring };

struct ConstantRollingTorque {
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
  /// History: the rolling moment on body i (3 doubles), kept in the current tangent plane.
  static constexpr std::size_t history_size = 3;

  static Vec3 torque(const ContactGeometry& g, const ContactKinematics& k, real normal_force,
                     real tangential_stiffness, real rolling_friction, real* history) {
    Vec3 moment(history[0], history[1], history[2]);
    rotate_into_plane(g.normal, moment);
    Vec3 w = k.relative_angular_velocity;
    w -= w.dot(g.normal) * g.normal;
    const real r = g.effective_radius;
    moment -= (tangential_stiffness * r * r * k.dt) * w;
    const real limit = rolling_friction * r * std::abs(normal_force);
    const real magnitude2 = moment.squaredNorm();
    if (magnitude2 > limit * limit) moment *= limit / std::sqrt(magnitude2);  // rolling: plastic
    history[0] = moment.x();
    history[1] = moment.y();
    history[2] = moment.z();
    return moment;
  }
};

}  // namespace dem
