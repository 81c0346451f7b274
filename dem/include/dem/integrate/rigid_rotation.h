#pragma once
// Free rotation of an asymmetric rigid body over one step by the symplectic splitting of
// Dullweber, Leimkuhler & McLachlan (1997, J. Chem. Phys. 107:5840, "NO_SQUISH"): the free
// rotor Hamiltonian sum_k pi_k^2 / (2 I_k) is split into its three principal-axis terms, each
// solved exactly (a rotation about one body axis), composed as R1(h/2) R2(h/2) R3(h) R2(h/2)
// R1(h/2). The world angular momentum L is untouched by the drift, so it is conserved to
// round-off; the energy error is bounded, O(h^2), with no drift.
#include "dem/core/types.h"

namespace dem {

/// Advances orientation q (body -> world) of a body with principal inertia `inertia` and world
/// angular momentum `angular_momentum` by a free rotation over `dt`.
Quat rotate_free_body(const Quat& q, const Vec3& angular_momentum, const Vec3& inertia, real dt);

}  // namespace dem
