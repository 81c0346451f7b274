#pragma once
// Constriction (spreading) resistance of a circular contact spot between two grains.
//
// Current crossing a circular contact of radius a between two semi-infinite bodies squeezes
// through the spot; each side contributes the spreading resistance of a disc electrode on a
// half-space, R = rho / (4 a) (Holm, "Electric Contacts", 4th ed., Springer 1967, eq. 4.05;
// it follows from the potential of an equipotential disc, Maxwell 1873). In series:
//
//   R_c = rho_1 / (4 a) + rho_2 / (4 a),   G_c = 1 / R_c = 4 a / (rho_1 + rho_2),
//
// and for like grains (rho_1 = rho_2 = rho) G_c = 2 a / rho. Valid for a << grain radius and
// a clean (film-free) contact; film resistance, if any, adds in series.

namespace coupling {

/// Holm constriction conductance of a contact between two different grains.
/// @param contact_radius  a [m], > 0
/// @param resistivity_1   rho_1 of the first grain [Ohm m], > 0
/// @param resistivity_2   rho_2 of the second grain [Ohm m], > 0
/// @return G_c = 4 a / (rho_1 + rho_2) [S]
/// @throws dem::InputError for a non-positive or non-finite argument
double holm_constriction_conductance(double contact_radius, double resistivity_1,
                                     double resistivity_2);

/// Like grains: G_c = 2 a / rho [S].
/// @param contact_radius a [m], > 0
/// @param resistivity    rho [Ohm m], > 0
double holm_constriction_conductance(double contact_radius, double resistivity);

}  // namespace coupling
