#include "dem/particles/particle_system.h"

#include <cmath>
#include <limits>

#include "dem/core/error.h"

namespace dem {

ParticleSystem::ParticleSystem(const MaterialTable& materials, real density_scale)
    : materials_(&materials), density_scale_(density_scale) {
  if (!(density_scale > 0) || !std::isfinite(density_scale))
    throw InputError(cat("density_scale = ", density_scale, " must be > 0"));
}

index_t ParticleSystem::add_sphere(const Vec3& centre, real radius, std::uint16_t material,
                                   const Vec3& velocity, const Vec3& angular_velocity) {
  if (material >= materials_->size())
    throw InputError(cat("sphere material index ", material, " is not defined"));
  if (!(radius > 0) || !std::isfinite(radius))
    throw InputError(cat("sphere ", spheres.size(), ": radius = ", radius,
                         " must be > 0 (a body of zero mass cannot be integrated)"));
  if (!centre.allFinite() || !velocity.allFinite())
    throw InputError(cat("sphere ", spheres.size(), ": position or velocity is not finite"));
  const real mass = (*materials_)[material].density * density_scale_ * sphere_volume(radius);
  auto& s = spheres;
  s.position.push_back(centre);
  s.velocity.push_back(velocity);
  s.angular_velocity.push_back(angular_velocity);
  s.force.push_back(Vec3::Zero());
  s.torque.push_back(Vec3::Zero());
  s.radius.push_back(radius);
  s.body_mass.push_back(mass);
  s.inverse_inertia.push_back(1.0 / (two_fifths * mass * radius * radius));
  s.material.push_back(material);
  s.clump.push_back(-1);
  s.body_offset.push_back(Vec3::Zero());
  ++n_free_;
  return index_t(s.size() - 1);
}

index_t ParticleSystem::add_clump(const ClumpTemplate& shape, std::uint32_t shape_id,
                                  const Vec3& position, const Quat& orientation,
                                  std::uint16_t material, const Vec3& velocity,
                                  const Vec3& angular_velocity) {
  if (material >= materials_->size())
    throw InputError(cat("clump material index ", material, " is not defined"));
  if (shape.members.empty() || !(shape.volume > 0))
    throw InputError(cat("clump ", clumps.size(), " has no volume (a body of zero mass)"));
  const real density = (*materials_)[material].density * density_scale_;
  const real mass = density * shape.volume;
  const index_t c = index_t(clumps.size());
  const Quat q = orientation.normalized();
  const Vec3 inertia = shape.principal_inertia * density;
  clumps.position.push_back(position);
  clumps.velocity.push_back(velocity);
  clumps.force.push_back(Vec3::Zero());
  clumps.torque.push_back(Vec3::Zero());
  clumps.orientation.push_back(q);
  clumps.principal_inertia.push_back(inertia);
  // L_world = R I R^T omega
  const Mat3 r = q.toRotationMatrix();
  clumps.angular_momentum.push_back(r * inertia.asDiagonal() * r.transpose() * angular_velocity);
  clumps.mass.push_back(mass);
  clumps.first_member.push_back(index_t(spheres.size()));
  clumps.n_members.push_back(index_t(shape.members.size()));
  clumps.shape.push_back(shape_id);
  for (const auto& m : shape.members) {
    auto& s = spheres;
    s.position.push_back(position + r * m.centre);
    s.velocity.push_back(Vec3::Zero());
    s.angular_velocity.push_back(Vec3::Zero());
    s.force.push_back(Vec3::Zero());
    s.torque.push_back(Vec3::Zero());
    s.radius.push_back(m.radius);
    s.body_mass.push_back(mass);
    s.inverse_inertia.push_back(0);
    s.material.push_back(material);
    s.clump.push_back(std::int32_t(c));
    s.body_offset.push_back(m.centre);
  }
  update_members();
  return c;
}

Vec3 ParticleSystem::clump_angular_velocity(std::size_t c) const {
  const Mat3 r = clumps.orientation[c].toRotationMatrix();
  const Vec3 body_l = r.transpose() * clumps.angular_momentum[c];
  return r * body_l.cwiseQuotient(clumps.principal_inertia[c]);
}

void ParticleSystem::update_members(std::size_t c) {
  const Mat3 r = clumps.orientation[c].toRotationMatrix();
  const Vec3 omega = clump_angular_velocity(c);
  const index_t first = clumps.first_member[c], end = first + clumps.n_members[c];
  for (index_t s = first; s < end; ++s) {
    const Vec3 arm = r * spheres.body_offset[s];
    spheres.position[s] = clumps.position[c] + arm;
    spheres.velocity[s] = clumps.velocity[c] + omega.cross(arm);
    spheres.angular_velocity[s] = omega;
  }
}

void ParticleSystem::update_members() {
  const std::ptrdiff_t n = std::ptrdiff_t(clumps.size());
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
  for (std::ptrdiff_t c = 0; c < n; ++c) update_members(std::size_t(c));
}

real ParticleSystem::total_mass() const {
  real m = 0;
  for (std::size_t i = 0; i < spheres.size(); ++i)
    if (spheres.clump[i] < 0) m += spheres.body_mass[i];
  for (const real cm : clumps.mass) m += cm;
  return m;
}

Vec3 ParticleSystem::linear_momentum() const {
  Vec3 p = Vec3::Zero();
  for (std::size_t i = 0; i < spheres.size(); ++i)
    if (spheres.clump[i] < 0) p += spheres.body_mass[i] * spheres.velocity[i];
  for (std::size_t c = 0; c < clumps.size(); ++c) p += clumps.mass[c] * clumps.velocity[c];
  return p;
}

Vec3 ParticleSystem::angular_momentum() const {
  Vec3 l = Vec3::Zero();
  for (std::size_t i = 0; i < spheres.size(); ++i)
    if (spheres.clump[i] < 0) {
      const real inertia = 1.0 / spheres.inverse_inertia[i];
      l += spheres.body_mass[i] * spheres.position[i].cross(spheres.velocity[i]) +
           inertia * spheres.angular_velocity[i];
    }
  for (std::size_t c = 0; c < clumps.size(); ++c)
    l += clumps.mass[c] * clumps.position[c].cross(clumps.velocity[c]) +
         clumps.angular_momentum[c];
  return l;
}

real ParticleSystem::kinetic_energy() const {
  real e = 0;
  for (std::size_t i = 0; i < spheres.size(); ++i)
    if (spheres.clump[i] < 0)
      e += 0.5 * spheres.body_mass[i] * spheres.velocity[i].squaredNorm() +
           0.5 * spheres.angular_velocity[i].squaredNorm() / spheres.inverse_inertia[i];
  for (std::size_t c = 0; c < clumps.size(); ++c) {
    const Mat3 r = clumps.orientation[c].toRotationMatrix();
    const Vec3 body_l = r.transpose() * clumps.angular_momentum[c];
    e += 0.5 * clumps.mass[c] * clumps.velocity[c].squaredNorm() +
         0.5 * body_l.cwiseProduct(body_l).cwiseQuotient(clumps.principal_inertia[c]).sum();
  }
  return e;
}

real ParticleSystem::smallest_contact_mass() const {
  real m = std::numeric_limits<real>::infinity();
  for (std::size_t i = 0; i < spheres.size(); ++i)
    if (spheres.clump[i] < 0) m = std::min(m, spheres.body_mass[i]);
  for (std::size_t c = 0; c < clumps.size(); ++c) {
    real lever = 0;
    for (index_t s = clumps.first_member[c]; s < clumps.first_member[c] + clumps.n_members[c]; ++s)
      lever = std::max(lever, spheres.body_offset[s].norm() + spheres.radius[s]);
    const real i_min = clumps.principal_inertia[c].minCoeff();
    m = std::min(m, 1.0 / (1.0 / clumps.mass[c] + lever * lever / i_min));
  }
  return m;
}

}  // namespace dem
