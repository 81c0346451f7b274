#include "fem/conduction/sphere_contact_cell.h"

#include <deal.II/base/function.h>

#include <cmath>

#include "fem/conduction/conduction_solver.h"

namespace fem::conduction {

using namespace dealii;

namespace {
// sigma = 1/rho inside the grain |x| < R, pore_ratio/rho outside (at quadrature points).
class GrainConductivity : public Function<3> {
 public:
  GrainConductivity(double radius, double sigma, double pore) : r2_(radius * radius), sigma_(sigma), pore_(pore) {}
  double value(const Point<3>& p, const unsigned int = 0) const override {
    return p.norm_square() < r2_ ? sigma_ : pore_;
  }

 private:
  double r2_, sigma_, pore_;
};
}  // namespace

SphereContactCellResult solve_sphere_contact_cell(MPI_Comm communicator,
                                                  const SphereContactCellParameters& p) {
  AssertThrow(p.radius > 0 && p.contact_radius > 0 && p.contact_radius < p.radius &&
                  p.resistivity > 0 && p.pore_ratio > 0 && p.base_cells >= 1,
              ExcMessage("sphere contact cell: need R > 0, 0 < a < R, rho > 0, pore ratio > 0"));
  const double R = p.radius, a = p.contact_radius, h = std::sqrt(R * R - a * a);
  ConductionParameters cp;
  cp.box_size = Point<3>(h, h, h);
  cp.n_cells = {{p.base_cells, p.base_cells, p.base_cells}};
  cp.degree = p.degree;
  cp.voltage = 1.0;
  cp.verbose = p.verbose;
  cp.solver_tolerance = 1e-10;
  cp.max_iterations = 5000;
  // Refinement: rim_refinements levels within about a cell of the rim circle {z = h, r = a};
  // surface_refinements levels on cells cut by the grain surface.
  const unsigned int levels = std::max(p.rim_refinements, p.surface_refinements);
  const double base = h / p.base_cells;
  cp.n_pre_refinements = levels;
  cp.refine_cell = [=](const Point<3>& c, double diameter) {
    const double size = diameter / std::sqrt(3.0);
    const unsigned int level = unsigned(std::lround(std::log2(base / size)));
    const double rxy = std::hypot(c[0], c[1]);
    const double d_rim = std::hypot(rxy - a, c[2] - h);
    if (level < p.rim_refinements && d_rim < 1.5 * diameter) return true;
    if (level < p.surface_refinements && std::abs(c.norm() - R) < 0.5 * diameter) return true;
    return false;
  };
  cp.boundary_id = [=](const Point<3>& c, types::boundary_id colour) -> types::boundary_id {
    const double rxy = std::hypot(c[0], c[1]);
    if (colour == boundary::top_electrode) return rxy < a ? colour : types::boundary_id(6);
    if (colour == boundary::ground_electrode) return rxy < R ? colour : types::boundary_id(7);
    return colour;
  };
  GrainConductivity sigma(R, 1.0 / p.resistivity, p.pore_ratio / p.resistivity);
  ConductionSolver solver(communicator, cp, sigma);
  const ConductionResults r = solver.run().back();
  SphereContactCellResult out;
  const double r_octant = cp.voltage / r.current;
  out.cell_resistance = 0.5 * r_octant;
  out.holm_resistance = p.resistivity / (2 * a);
  out.conductivity_ratio = p.resistivity / (2 * h * out.cell_resistance);
  out.n_cells = r.n_active_cells;
  out.n_dofs = r.n_dofs;
  return out;
}

}  // namespace fem::conduction
