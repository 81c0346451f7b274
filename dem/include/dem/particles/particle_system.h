#pragma once
// Storage of all bodies as structure-of-arrays (fast force loops, style: no virtual call per
// contact). Spheres are the contact primitives; a sphere is either free (clump = -1, integrated
// directly) or a member of a rigid clump (its state is derived from the clump's each step).
// Members of one clump are stored contiguously.
#include <cstdint>
#include <vector>

#include "dem/core/types.h"
#include "dem/particles/clump_template.h"
#include "dem/particles/material.h"

namespace dem {

struct SphereArrays {
  std::vector<Vec3> position, velocity, angular_velocity, force, torque;
  std::vector<real> radius;
  std::vector<real> body_mass;     ///< mass of the body the sphere belongs to [kg]
  std::vector<real> inverse_inertia;  ///< 1 / (2/5 m r^2) for free spheres, 0 for members
  std::vector<std::uint16_t> material;
  std::vector<std::int32_t> clump;  ///< owning clump, -1 for a free sphere
  std::vector<Vec3> body_offset;    ///< member centre in the clump's principal frame [m]
  std::size_t size() const { return radius.size(); }
};

struct ClumpArrays {
  std::vector<Vec3> position, velocity, force, torque;
  std::vector<Vec3> angular_momentum;   ///< world frame [kg m^2/s]
  std::vector<Quat> orientation;        ///< principal (body) frame -> world
  std::vector<Vec3> principal_inertia;  ///< [kg m^2]
  std::vector<real> mass;               ///< [kg]
  std::vector<index_t> first_member, n_members;
  std::vector<std::uint32_t> shape;     ///< index of the template it was made from
  std::size_t size() const { return mass.size(); }
};

class ParticleSystem {
 public:
  /// `materials` must outlive the system; masses use density x density_scale.
  explicit ParticleSystem(const MaterialTable& materials, real density_scale = 1.0);

  index_t add_sphere(const Vec3& centre, real radius, std::uint16_t material,
                     const Vec3& velocity = Vec3::Zero(),
                     const Vec3& angular_velocity = Vec3::Zero());
  /// Adds a clump of template `shape` with its centroid at `position`; returns the clump index.
  index_t add_clump(const ClumpTemplate& shape, std::uint32_t shape_id, const Vec3& position,
                    const Quat& orientation, std::uint16_t material,
                    const Vec3& velocity = Vec3::Zero(),
                    const Vec3& angular_velocity = Vec3::Zero());

  /// Recomputes member sphere positions, velocities and spins from their clumps.
  void update_members();
  /// The same for the members of clump c only.
  void update_members(std::size_t c);
  /// Angular velocity of clump c in the world frame.
  Vec3 clump_angular_velocity(std::size_t c) const;

  std::size_t n_spheres() const { return spheres.size(); }
  std::size_t n_clumps() const { return clumps.size(); }
  std::size_t n_free_spheres() const { return n_free_; }
  std::size_t n_bodies() const { return n_free_ + clumps.size(); }
  real density_scale() const { return density_scale_; }
  const MaterialTable& materials() const { return *materials_; }

  /// Total mass, linear momentum, angular momentum about the origin, kinetic energy.
  real total_mass() const;
  Vec3 linear_momentum() const;
  Vec3 angular_momentum() const;
  real kinetic_energy() const;
  /// Smallest effective mass a contact on any body can see (for the time step estimate):
  /// for a clump, 1/(1/m + l^2/I_min) with l the largest member lever arm.
  real smallest_contact_mass() const;

  SphereArrays spheres;
  ClumpArrays clumps;

 private:
  const MaterialTable* materials_;
  real density_scale_;
  std::size_t n_free_ = 0;
};

}  // namespace dem
