#pragma once
// Rolling resistance, "type A" constant directional torque (Ai, Chen, Rotter & Ooi 2011,
// Powder Technol. 206:269): M_r = -mu_r R* |F_n| omega_rel / |omega_rel|. No history. Optional
// per material (mu_r = 0 switches it off); coke grains are clumps whose shape already resists
// rolling, so it is off by default.
#include <cmath>

#include "dem/contact/contact_geometry.h"

namespace dem {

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

}  // namespace dem
