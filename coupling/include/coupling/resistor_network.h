#pragma once
// A network of resistors between grain centres (nodes) through their contacts (edges), as
// in the contact-network models of granular conduction (Batchelor & O'Brien, Proc. R. Soc. A
// 355, 1977; Argento & Bouvard, Int. J. Heat Mass Transfer 39, 1996). Two sets of electrode
// nodes are held at phi = V and phi = 0; Kirchhoff's current law at every other node gives the
// weighted graph Laplacian system
//
//   sum_{e = (i,j)} g_e (phi_i - phi_j) = 0   for every free node i,
//
// solved with Eigen's sparse Cholesky (SimplicialLDLT) or, for large networks, conjugate
// gradients preconditioned by incomplete Cholesky. Nodes of components that touch no electrode
// are "floating": their potential is undefined (NaN) and they carry no current.
#include <cstddef>
#include <vector>

namespace coupling {

class ResistorNetwork {
 public:
  enum class LinearSolver { automatic, direct, conjugate_gradient };

  /// @param n_nodes number of nodes (grains); more can be added with add_node()
  explicit ResistorNetwork(std::size_t n_nodes = 0);

  /// @return the index of the new node
  std::size_t add_node();
  /// Adds a resistor between nodes a and b.
  /// @param conductance g [S], finite and >= 0 (0 = open contact)
  /// @return the edge index; its current is counted positive from a to b
  /// @throws dem::InputError for a bad node index or conductance
  std::size_t add_edge(std::size_t a, std::size_t b, double conductance);
  /// Nodes held at phi = V (`high`) and at phi = 0 (`ground`); the sets must be disjoint.
  void set_electrodes(std::vector<std::size_t> high, std::vector<std::size_t> ground);

  /// Solves for the node potentials.
  /// @param voltage   V [V] applied to the high electrode, finite and != 0
  /// @param solver    direct (sparse LDL^T), CG + incomplete Cholesky, or automatic (direct
  ///                  below 50000 free nodes)
  /// @param tolerance relative residual of CG (ignored by the direct solver)
  /// @throws dem::InputError for an empty electrode set, or if CG does not converge
  void solve(double voltage, LinearSolver solver = LinearSolver::automatic,
             double tolerance = 1e-13);

  std::size_t n_nodes() const { return n_nodes_; }
  std::size_t n_edges() const { return edges_.size(); }
  /// Nodes in components without an electrode (after solve()).
  std::size_t n_floating_nodes() const { return n_floating_; }

  /// Node potentials [V] (NaN for floating nodes), after solve().
  const std::vector<double>& potentials() const { return potentials_; }
  /// Current through edge e from its first to its second node, I_e = g_e (phi_a - phi_b) [A].
  double edge_current(std::size_t e) const;
  std::vector<double> edge_currents() const;
  /// Net current leaving node n through its edges [A]: zero (to round-off) at free nodes.
  double net_current_out(std::size_t n) const;
  /// Current entering the network through the high electrode [A].
  double total_current() const;
  /// Current leaving through the ground electrode [A] (= total_current() by conservation).
  double ground_current() const;
  /// G_eff = I / V [S].
  double effective_conductance() const;

 private:
  struct Edge {
    std::size_t a, b;
    double conductance;
  };
  enum class Role : unsigned char { free, high, ground, floating };
  void check_solved() const;

  std::size_t n_nodes_;
  std::vector<Edge> edges_;
  std::vector<std::size_t> high_, ground_;
  std::vector<Role> role_;
  std::vector<double> potentials_;
  std::vector<std::vector<std::size_t>> incident_;  ///< edges at each node (built by solve)
  double voltage_ = 0;
  std::size_t n_floating_ = 0;
  bool solved_ = false;
};

}  // namespace coupling
