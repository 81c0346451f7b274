#pragma once
// A rigid clump of overlapping spheres and its mass properties (thesis section 5.4.2).
// Eqs 5.5-5.8 sum the member spheres' masses and inertias, which double counts the overlaps;
// here the union of the spheres is integrated instead: on an n x n grid of columns parallel to
// z, the union of the spheres' chords is found exactly and the z-integrals of 1, z, z^2 are
// taken in closed form, so only the x-y quadrature is approximate (midpoint rule; the error
// estimate compares n and n/2).
#include <vector>

#include "dem/core/types.h"

namespace dem {

struct MemberSphere {
  Vec3 centre;  ///< position in the template's frame [m]
  real radius;  ///< [m]
};

/// Mass properties of a solid of uniform density (per unit density: volume, centroid, inertia).
struct UnionMassProperties {
  real volume = 0;               ///< [m^3]
  Vec3 centroid = Vec3::Zero();  ///< [m]
  Mat3 inertia = Mat3::Zero();   ///< about the centroid, per unit density [m^5]
  real relative_error = 0;       ///< estimated relative error of the volume
};

/// Integrates the union of spheres with `columns` x `columns` quadrature columns.
UnionMassProperties integrate_sphere_union(const std::vector<MemberSphere>& spheres,
                                           int columns = 400);

/// Sum over members as if they did not overlap (thesis eqs 5.5-5.8), for comparison.
UnionMassProperties sum_of_spheres(const std::vector<MemberSphere>& spheres);

/// A clump shape in its principal frame: centroid at the origin, inertia diagonal.
struct ClumpTemplate {
  std::vector<MemberSphere> members;  ///< in the principal frame
  real volume = 0;                    ///< union volume [m^3]
  Vec3 principal_inertia = Vec3::Zero();  ///< per unit density [m^5], ascending
  real volume_error = 0;                  ///< estimated relative quadrature error
  real bounding_radius = 0;               ///< max |centre| + radius [m]

  /// Builds a template from spheres given in any frame: integrates the union, moves the
  /// centroid to the origin and rotates to principal axes. `rotation_to_input` receives the
  /// rotation that maps the principal frame back to the input frame.
  static ClumpTemplate from_spheres(std::vector<MemberSphere> spheres, int columns = 400,
                                    Mat3* rotation_to_input = nullptr,
                                    Vec3* centroid_in_input = nullptr);
};

}  // namespace dem
