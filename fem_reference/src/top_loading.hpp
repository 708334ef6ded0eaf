#pragma once
// How the FEM block is loaded on its top, one object per loading kind (Loading in
// problem_setup.hpp): a traction patch, a rigid punch, an elastic grain. The driver
// (contact_problem.cc) owns the mesh, the dofs, the Newton and active-set loops; it asks the
// loading only what differs between kinds. Kept free of deal.II's finite-element and Trilinos
// headers, so this file compiles in seconds and the kinds read side by side.

#include "msdm_fem/problem_setup.hpp"

#include <deal.II/base/types.h>

#include <functional>
#include <memory>
#include <utility>
#include <vector>

namespace msdm::fem::detail {

using Dof = dealii::types::global_dof_index;
using NodesByX = std::vector<std::pair<double, Dof>>; // (x of the node, dof), sorted by x

// Boundary ids, set by the driver when it meshes the bodies.
constexpr dealii::types::boundary_id kFixed = 1, kBlockTop = 2, kGrainBottom = 3, kGrainTop = 4;

// A node pair that may touch: 'slave' is constrained to 'master' (+ offset) while active.
struct ContactPair {
  Dof slave, master;
  double x;
  double offset; // punch profile relative to the master node, h(x) - h(x_master)
  bool active = true;
  bool is_master = false; // the punch's own reference node: always in contact
  double lambda = 0.0, gap = 0.0;
};

// The nodes of one displacement component on the faces with a boundary id, sorted by x, every
// rank the same list; hanging nodes dropped unless keep_hanging (they follow their parents, so
// they are no contact candidates or loaded nodes of their own).
using BoundaryNodes =
    std::function<NodesByX(dealii::types::boundary_id, unsigned component, bool keep_hanging)>;

class TopLoading {
public:
  explicit TopLoading(const ProblemSetup& s) : s_(s) {}
  virtual ~TopLoading() = default;

  // A second meshed body above the block (the grain), or none.
  virtual const MeshedRect* second_body() const { return nullptr; }
  // Candidate contact pairs, found again after every distribution of dofs (the adaptive
  // cycles change the nodes); tol_m tells nodes at the same x apart.
  virtual std::vector<ContactPair> find_pairs(const BoundaryNodes&, double /*tol_m*/) { return {}; }
  // Dofs held at zero besides the fixed edges (a guided grain's top in x).
  virtual std::vector<Dof> guided_dofs() const { return {}; }
  // Pressure on the block's top at x for a total force F_per_m (per unit thickness); only a
  // traction patch has one, so the driver integrates top faces only when has_traction().
  virtual bool has_traction() const { return false; }
  virtual double traction_Pa(double /*x_m*/, double /*F_per_m*/) const { return 0.0; }
  // Nodal forces (dof, force per unit thickness) for the total force F_per_m; they act on
  // unconstrained dofs, so the driver adds them after condensation.
  virtual std::vector<std::pair<Dof, double>> nodal_forces(double /*F_per_m*/,
                                                           const std::vector<ContactPair>&) const {
    return {};
  }
  // A pair's compressive force (per unit thickness) and gap, from the condensed internal force
  // at its slave node and the two nodes' displacements. Which body the slave belongs to decides
  // the sign.
  virtual void measure(ContactPair& p, double f_slave, double u_slave, double u_master) const = 0;

protected:
  const ProblemSetup& s_;
};

// Throws std::invalid_argument for a set-up the kind cannot load (a grain meshed into the block,
// a punch that covers no node is reported by find_pairs).
std::unique_ptr<TopLoading> make_top_loading(const ProblemSetup& s);

} // namespace msdm::fem::detail
