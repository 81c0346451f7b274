#pragma once
// Small builders shared by the DEM tests.
#include <memory>

#include "dem/integrate/simulation.h"
#include "dem/core/error.h"
#include "dem/particles/material.h"
#include "dem/particles/particle_system.h"

namespace dem::test {

/// A material table and particle system that live together.
struct Scene {
  MaterialTable materials;
  std::unique_ptr<ParticleSystem> system;
  void finalize(real density_scale = 1.0) {
    materials.finalize();
    system = std::make_unique<ParticleSystem>(materials, density_scale);
  }
};

/// A material described by its elastic constants (Hertz tests).
inline Material elastic_material(const char* name, real E, real nu, real rho, real e, real mu) {
  Material m;
  m.name = name;
  m.youngs_modulus = E;
  m.poisson_ratio = nu;
  m.density = rho;
  m.restitution = e;
  m.friction = mu;
  m.tangential_damping_ratio = 0.0;  // no tangential dashpot, as in the benchmark references
  return m;
}

/// A wall material many orders stiffer than any particle (a rigid plane).
inline Material rigid_wall(const Material& like) {
  Material w = like;
  w.name = "rigid";
  w.youngs_modulus = like.youngs_modulus * 1e9;
  w.normal_stiffness = like.normal_stiffness * 1e9;
  w.tangential_stiffness = like.tangential_stiffness * 1e9;
  return w;
}

}  // namespace dem::test
