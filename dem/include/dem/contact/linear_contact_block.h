#pragma once
// Structure-of-arrays kernel of the common elastic sphere-sphere contact: linear spring-dashpot
// + Coulomb tangential spring, no rolling (ContactLaw<LinearSpringDashpot, false> applied to the
// geometry of pair_state in simulation.cc). The force loop gathers the touching pairs of a block
// of listed pairs into a LinearContactBlock, evaluates it here on 4 (AVX2) or 2 (SSE2) contacts
// per instruction, and scatters forces, torques and histories back in pair order.
//
// Per lane the operations are those of the scalar law, in the same order, and the kernels are
// compiled without FMA contraction, so every result is bit-identical to the scalar path on any
// x86-64 CPU (tests/dem/test_contact_laws.cc checks this on random contacts, sliding ones
// included). The rare branches (spring rotation above round-off, Coulomb sliding) are evaluated
// for a group of lanes only if one of them needs it, and merged with masks.
#include "dem/core/types.h"

namespace dem {

struct LinearContactBlock {
  static constexpr int capacity = 64;          ///< contacts per block
  static constexpr int padded = capacity + 8;  ///< room for the last partial vector
  // Inputs, one entry per contact (i, j): the pair_state quantities.
  alignas(64) real dx[padded], dy[padded], dz[padded];  ///< x_i - x_j [m]
  alignas(64) real r_i[padded], r_j[padded];            ///< radii [m]
  alignas(64) real m_i[padded], m_j[padded];            ///< body masses [kg]
  alignas(64) real dvx[padded], dvy[padded], dvz[padded];  ///< v_i - v_j [m/s]
  alignas(64) real wix[padded], wiy[padded], wiz[padded];  ///< omega_i [rad/s]
  alignas(64) real wjx[padded], wjy[padded], wjz[padded];  ///< omega_j [rad/s]
  /// Tangential spring (CoulombTangential history): read, then overwritten with the new one [m].
  alignas(64) real hx[padded], hy[padded], hz[padded];
  // Pair parameters (PairParameters fields of the material pair).
  alignas(64) real kn[padded], kt[padded];      ///< normal_stiffness, tangential_stiffness [N/m]
  alignas(64) real damping[padded];             ///< linear_damping [-]
  alignas(64) real damping_ratio[padded];       ///< tangential_damping_ratio [-]
  alignas(64) real friction[padded];            ///< friction [-]
  // Outputs: force on i (on j: its negative), torque to add to i, torque to subtract from j.
  alignas(64) real fx[padded], fy[padded], fz[padded];
  alignas(64) real tix[padded], tiy[padded], tiz[padded];
  alignas(64) real tjx[padded], tjy[padded], tjz[padded];
};

enum class VectorIsa { best, sse2, avx2 };

/// Evaluates contacts [0, count) of `b` (count <= capacity, every contact touching) for the
/// time step dt [s]. `isa` = best picks AVX2 where the CPU has it, SSE2 otherwise.
void evaluate_linear_block(LinearContactBlock& b, int count, real dt, VectorIsa isa = VectorIsa::best);

/// True if this CPU runs the AVX2 kernel.
bool cpu_has_avx2();

}  // namespace dem
