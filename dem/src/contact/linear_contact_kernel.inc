// The body of the linear contact kernel (see linear_contact_block.cc): included once per
// instruction set, inside a namespace that defines `Isa` (vector types V and M, sqrt, any).
// Not a header: no include guard on purpose.
[[gnu::always_inline]] inline Isa::V load(const real* p) {
  Isa::V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void store(real* p, Isa::V v) {
  std::memcpy(p, &v, sizeof v);
}

// The scalar law is pair_state + ContactLaw<LinearSpringDashpot, false>::evaluate +
// CoulombTangential::force + the torque arms of Simulation::contact_forces; each line below
// names the scalar expression it repeats (same operands, same order).
void kernel(LinearContactBlock& b, int count, real dt_s) {
  using V = Isa::V;
  using M = Isa::M;
  constexpr int W = Isa::width;
  const V zero = V{} + 0.0, half = zero + 0.5, dt = zero + dt_s, one = zero + 1.0;
  const V round_off = zero + 1e-14;
  for (int k = 0; k < count; k += W) {
    // pair_state
    const V dx = load(b.dx + k), dy = load(b.dy + k), dz = load(b.dz + k);
    const V ri = load(b.r_i + k), rj = load(b.r_j + k);
    const V r_sum = ri + rj;
    const V dist2 = dx * dx + dy * dy + dz * dz;  // d.squaredNorm()
    const V dist = Isa::sqrt(dist2);
    const V inv = one / dist;  // n = d * (1.0 / dist)
    const V nx = dx * inv, ny = dy * inv, nz = dz * inv;
    const V overlap = r_sum - dist;
    const V arm_i = ri - half * overlap, arm_j = rj - half * overlap;
    const V mi = load(b.m_i + k), mj = load(b.m_j + k);
    const V meff = mi * mj / (mi + mj);
    // relative_velocity = (v_i - v_j) - (arm_i w_i + arm_j w_j).cross(n)
    const V ax = arm_i * load(b.wix + k) + arm_j * load(b.wjx + k);
    const V ay = arm_i * load(b.wiy + k) + arm_j * load(b.wjy + k);
    const V az = arm_i * load(b.wiz + k) + arm_j * load(b.wjz + k);
    const V rvx = load(b.dvx + k) - (ay * nz - az * ny);
    const V rvy = load(b.dvy + k) - (az * nx - ax * nz);
    const V rvz = load(b.dvz + k) - (ax * ny - ay * nx);
    // ContactLaw::evaluate, LinearSpringDashpot::force
    const V vn = rvx * nx + rvy * ny + rvz * nz;
    const V kn = load(b.kn + k), kt = load(b.kt + k);
    const V c_n = load(b.damping + k) * Isa::sqrt(meff * kn);
    const V elastic = kn * overlap;
    const V c_t = load(b.damping_ratio + k) * c_n;
    const V fn = elastic - c_n * vn;
    const V vtx = rvx - vn * nx, vty = rvy - vn * ny, vtz = rvz - vn * nz;
    // CoulombTangential::force: the spring rotated into the current tangent plane
    V sx = load(b.hx + k), sy = load(b.hy + k), sz = load(b.hz + k);
    const V length2 = sx * sx + sy * sy + sz * sz;
    const V along = sx * nx + sy * ny + sz * nz;
    const M rotate = (length2 > zero) & (along * along > round_off * length2);
    if (Isa::any(rotate)) {
      const V px = sx - along * nx, py = sy - along * ny, pz = sz - along * nz;
      const V projected2 = length2 - along * along;
      const M rescale = projected2 > zero;
      const V scale = Isa::sqrt(length2 / projected2);
      const V qx = rescale ? px * scale : px, qy = rescale ? py * scale : py,
              qz = rescale ? pz * scale : pz;
      sx = rotate ? qx : sx;
      sy = rotate ? qy : sy;
      sz = rotate ? qz : sz;
    }
    sx = sx + vtx * dt;
    sy = sy + vty * dt;
    sz = sz + vtz * dt;
    const V minus_kt = -kt;
    V ftx = minus_kt * sx - c_t * vtx, fty = minus_kt * sy - c_t * vty, ftz = minus_kt * sz - c_t * vtz;
    const V mu = load(b.friction + k);
    const V limit = mu * (elastic < zero ? zero : elastic);  // friction * max(F_n,el, 0)
    const V magnitude2 = ftx * ftx + fty * fty + ftz * ftz;
    const M slide = magnitude2 > limit * limit;
    if (Isa::any(slide)) {
      const V scale = limit / Isa::sqrt(magnitude2);
      ftx = slide ? ftx * scale : ftx;
      fty = slide ? fty * scale : fty;
      ftz = slide ? ftz * scale : ftz;
      // spring = stiffness > 0 ? -(f + damping v_t) / stiffness : 0
      const M elastic_spring = kt > zero;
      const V ex = -(ftx + c_t * vtx) / kt, ey = -(fty + c_t * vty) / kt,
              ez = -(ftz + c_t * vtz) / kt;
      sx = slide ? (elastic_spring ? ex : zero) : sx;
      sy = slide ? (elastic_spring ? ey : zero) : sy;
      sz = slide ? (elastic_spring ? ez : zero) : sz;
    }
    store(b.hx + k, sx);
    store(b.hy + k, sy);
    store(b.hz + k, sz);
    // force = fn n + ft; torques: rolling (zero) -/+ arm (n x force)
    const V fx = fn * nx + ftx, fy = fn * ny + fty, fz = fn * nz + ftz;
    store(b.fx + k, fx);
    store(b.fy + k, fy);
    store(b.fz + k, fz);
    const V cx = ny * fz - nz * fy, cy = nz * fx - nx * fz, cz = nx * fy - ny * fx;
    store(b.tix + k, zero - arm_i * cx);
    store(b.tiy + k, zero - arm_i * cy);
    store(b.tiz + k, zero - arm_i * cz);
    store(b.tjx + k, zero + arm_j * cx);
    store(b.tjy + k, zero + arm_j * cy);
    store(b.tjz + k, zero + arm_j * cz);
  }
  (void)W;
}

