#include "dem/integrate/rigid_rotation.h"

#include <cmath>

namespace dem {

namespace {
// Exact flow of H_k = pi_k^2 / (2 I_k) for time h: the body turns about its axis k by
// phi = h pi_k / I_k, so q <- q (cos phi/2, sin phi/2 e_k) and the body-frame momentum turns
// the other way, pi <- Rot_k(-phi) pi.
void axis_flow(int k, real h, const Vec3& inertia, Quat& q, Vec3& body_momentum) {
  const real phi = h * body_momentum[k] / inertia[k];
  const real c = std::cos(phi), s = std::sin(phi);
  const int a = (k + 1) % 3, b = (k + 2) % 3;
  const real pa = body_momentum[a], pb = body_momentum[b];
  body_momentum[a] = c * pa + s * pb;
  body_momentum[b] = -s * pa + c * pb;
  Quat turn;
  turn.w() = std::cos(0.5 * phi);
  turn.vec() = Vec3::Zero();
  turn.vec()[k] = std::sin(0.5 * phi);
  q = q * turn;
}
}  // namespace

Quat rotate_free_body(const Quat& q0, const Vec3& angular_momentum, const Vec3& inertia,
                      real dt) {
  Quat q = q0;
  Vec3 pi_body = q.conjugate() * angular_momentum;
  axis_flow(0, 0.5 * dt, inertia, q, pi_body);
  axis_flow(1, 0.5 * dt, inertia, q, pi_body);
  axis_flow(2, dt, inertia, q, pi_body);
  axis_flow(1, 0.5 * dt, inertia, q, pi_body);
  axis_flow(0, 0.5 * dt, inertia, q, pi_body);
  q.normalize();
  return q;
}

}  // namespace dem
