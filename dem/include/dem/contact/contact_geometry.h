#pragma once
// What a contact law sees: geometry and kinematics of one contact, passed as const structs
// (style G2). The law never knows whether the other body is a sphere or a wall.
#include <cmath>

#include "dem/core/types.h"

namespace dem {

struct ContactGeometry {
  Vec3 normal;             ///< unit normal pointing from body j (or the wall) to body i
  real overlap;            ///< delta = r_i + r_j - |x_i - x_j| > 0 [m]
  real effective_radius;   ///< R* = r_i r_j / (r_i + r_j); r_i for a wall [m]
  real effective_mass;     ///< m* = m_i m_j / (m_i + m_j); m_i for a wall [kg]
};

struct ContactKinematics {
  Vec3 relative_velocity;          ///< velocity of i minus velocity of j at the contact point [m/s]
  Vec3 relative_angular_velocity;  ///< omega_i - omega_j [rad/s]
  real dt;                         ///< time step [s]
};

/// Result of a contact law: the force on body i at the contact point (the force on j is its
/// negative) and an extra torque on i from rolling resistance (on j: its negative).
struct ContactForce {
  Vec3 force = Vec3::Zero();
  Vec3 rolling_torque = Vec3::Zero();
  real normal_force = 0;  ///< signed normal component (positive = repulsive) [N]
};

/// Turns a history vector into the tangent plane of the current normal, keeping its length: the
/// normal turns a little each step, and a spring stored in the old plane would gain a normal part.
/// Skipped when the normal part is below round-off.
inline void rotate_into_plane(const Vec3& normal, Vec3& v) {
  const real length2 = v.squaredNorm();
  if (length2 == 0) return;
  const real along = v.dot(normal);
  if (along * along <= 1e-14 * length2) return;
  v -= along * normal;
  const real projected2 = length2 - along * along;
  if (projected2 > 0) v *= std::sqrt(length2 / projected2);
}

}  // namespace dem
