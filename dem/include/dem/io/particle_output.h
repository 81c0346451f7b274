#pragma once
// ParaView output of a DEM state: spheres (members of clumps included, with their body id),
// clump bodies (centre of mass, orientation), and the contact network as line cells.
#include <filesystem>

#include "dem/integrate/simulation.h"

namespace dem::io {

/// Spheres as points with radius, body_id (clump index, or n_clumps + sphere index for a free
/// sphere), clump (-1 = free), material, velocity, angular_velocity, coordination, force.
void write_spheres_vtu(const Simulation& sim, const std::filesystem::path& path);
/// Clump centres of mass with mass, principal moments of inertia (about principal_axis_1..3),
/// shape index, velocity, angular velocity and the body's principal axes.
void write_clumps_vtu(const Simulation& sim, const std::filesystem::path& path);
/// Contacts as lines from sphere centre to sphere centre (to the contact point for walls), with
/// normal_force, tangential_force, overlap, contact_radius per cell.
void write_contacts_vtu(const Simulation& sim, const std::filesystem::path& path);

}  // namespace dem::io
