#include "msdm_fem/contact_problem.hpp"
#include "msdm_fem/fem_vtu_arrays.hpp"
#include "top_loading.hpp"

#include <deal.II/base/index_set.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/shared_tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_refinement.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/error_estimator.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numeric>
#include <stdexcept>
#include <unistd.h>

namespace msdm::fem {

using namespace dealii;
using PVector = TrilinosWrappers::MPI::Vector;

double MeshedRect::x1() const {
  return x0 + std::accumulate(dx.begin(), dx.end(), 0.0);
}
double MeshedRect::y1() const {
  return y0 + std::accumulate(dy.begin(), dy.end(), 0.0);
}
MeshedRect MeshedRect::uniform(double x0, double y0, double width, double height, unsigned nx,
                               unsigned ny) {
  MeshedRect r;
  r.x0 = x0;
  r.y0 = y0;
  r.dx.assign(nx, width / nx);
  r.dy.assign(ny, height / ny);
  return r;
}

using detail::ContactPair;
using detail::kBlockTop;
using detail::kFixed;
using detail::kGrainBottom;
using detail::kGrainTop;

namespace {
constexpr types::material_id kBlock = 0, kGrain = 1;

// Appends a structured rectangle's vertices and cells (x fastest, deal.II's vertex order) with
// the given material. Both bodies go into one create_triangulation call: merging two
// triangulations searches for shared vertices, which costs seconds at a million cells, and the
// grain never shares a vertex with the block (it starts a gap above it).
void append_rect(const MeshedRect& r, types::material_id material, std::vector<Point<2>>& vertices,
                 std::vector<CellData<2>>& cells) {
  std::vector<double> xs{r.x0}, ys{r.y0};
  for (const double d : r.dx)
    xs.push_back(xs.back() + d);
  for (const double d : r.dy)
    ys.push_back(ys.back() + d);
  const auto first = static_cast<unsigned>(vertices.size());
  const auto nx = static_cast<unsigned>(xs.size());
  for (const double y : ys)
    for (const double x : xs)
      vertices.emplace_back(x, y);
  for (unsigned j = 0; j + 1 < ys.size(); ++j)
    for (unsigned i = 0; i + 1 < nx; ++i) {
      CellData<2> c;
      const unsigned v0 = first + j * nx + i;
      c.vertices = {v0, v0 + 1, v0 + nx, v0 + nx + 1};
      c.material_id = material;
      cells.push_back(c);
    }
}

using CellIt = DoFHandler<2>::cell_iterator;
using ActiveIt = DoFHandler<2>::active_cell_iterator;

// Distance from p to an axis-aligned cell (0 inside); vertex 0 is the lower left corner and
// vertex 3 the upper right one.
double box_distance(const CellIt& c, const Point<2>& p) {
  const Point<2> lo = c->vertex(0), hi = c->vertex(3);
  const double dx = std::max({0.0, lo[0] - p[0], p[0] - hi[0]});
  const double dy = std::max({0.0, lo[1] - p[1], p[1] - hi[1]});
  return std::hypot(dx, dy);
}
} // namespace

struct ContactProblem::Impl {
  ProblemSetup s;
  std::unique_ptr<detail::TopLoading> loading; // what differs between the loading kinds
  MPI_Comm comm;
  unsigned rank = 0;
  parallel::shared::Triangulation<2> tria;
  FESystem<2> fe;
  FE_Q<2> fe_scalar;
  DoFHandler<2> dof, dof_scalar;
  MappingQ<2> mapping{1};
  QGauss<2> quad;
  QGauss<1> face_quad;
  const FEValuesExtractors::Vector disp{0};

  PhaseSeconds phases;
  // Adds the wall time of its scope to one phase.
  struct PhaseTimer {
    double& total;
    std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
    ~PhaseTimer() {
      total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  };

  IndexSet owned, all, owned_s, all_s;
  AffineConstraints<double> hanging, constraints, hanging_s;
  TrilinosWrappers::SparseMatrix K;
  PVector u_owned, rhs, f_int_owned;
  PVector u, f_int; // every dof on every rank (ghosted copies)
  PVector tr_eps_nodal;
  std::vector<Point<2>> support; // support point of every dof
  std::vector<PointState> state, trial;
  std::vector<SymmetricTensor<2, 2>> stress_q;
  std::vector<types::global_dof_index> fixed, fixed_y;
  std::vector<ContactPair> pairs;
  std::vector<ContactNode> contact_out;
  double h_min = 0.0;
  unsigned linear_solves = 0, linear_iterations = 0;

  explicit Impl(const ProblemSetup& setup)
      : s(setup), loading(detail::make_top_loading(s)), comm(setup.comm),
        rank(Utilities::MPI::this_mpi_process(setup.comm)),
        tria(setup.comm, Triangulation<2>::none, false,
             parallel::shared::Triangulation<2>::partition_metis),
        fe(FE_Q<2>(setup.degree), 2), fe_scalar(setup.degree), quad(setup.degree + 1),
        face_quad(setup.degree + 1) {}

  // Point location: the coarse cells of each structured rectangle by two binary searches, then
  // down the refinement tree to the active cell holding the point.
  struct Lattice2 {
    std::vector<double> xs, ys; // coarse cell edges
    std::vector<CellIt> cell;   // coarse cells, ix fastest
  };
  std::vector<Lattice2> locators;

  // The driver, in the order a solve calls it (step-42's setup, assemble, solve, output); each
  // is defined below with why it is done that way.
  void make_grid();
  SolveReport solve_on_mesh(); // one mesh: dofs, load steps, active-set and Newton loops
  void setup_dofs();
  void map_support_points();
  std::vector<std::pair<double, types::global_dof_index>> boundary_dofs(types::boundary_id id,
                                                                        unsigned component) const;
  void build_locators();
  void make_constraints();
  void rebuild_pattern();
  int newton(double load_factor, double& rel_residual);
  double assemble(double load_factor, bool with_matrix);
  void add_external(double load_factor, PVector& v) const;
  void solve_linear(PVector& du);
  std::vector<double> condensed_internal_force() const;
  bool update_active_set();
  void project_volumetric_strain();
  void refine_mesh();
  bool match_interface_flags();
  // Post-processing.
  std::pair<ActiveIt, Point<2>> locate(const Point<2>& p) const;
  void cell_averages(FEValues<2>& fv, const ActiveIt& cell, double* v) const;

  const ElasticPlasticMaterial& material(const ActiveIt& c) const {
    return c->material_id() == kGrain ? s.grain_material : s.block_material;
  }
  double load_scale(double load_factor) const {
    return std::max(1e-300, load_factor * s.force_N / s.thickness_m);
  }
  // A direct solve grows superlinearly in time and memory: AMG above 200 000 dofs.
  bool use_amg() const {
    return s.linear_solver == LinearSolver::amg ||
           (s.linear_solver == LinearSolver::automatic && dof.n_dofs() > 200000);
  }
  static std::string fmt_point(const char* what, const Point<2>& p) {
    return std::string(what) + " (" + std::to_string(p[0]) + ", " + std::to_string(p[1]) + ")";
  }
};

// Both bodies as structured rectangles in one triangulation, their edges tagged: fixed block
// sides and bottom, the block's top (contact or traction), the grain's bottom and top.
void ContactProblem::Impl::make_grid() {
  const double tol = 1e-9 * std::min(*std::min_element(s.block.dx.begin(), s.block.dx.end()),
                                     *std::min_element(s.block.dy.begin(), s.block.dy.end()));
  std::vector<Point<2>> vertices;
  std::vector<CellData<2>> cells;
  append_rect(s.block, kBlock, vertices, cells);
  if (const MeshedRect* grain = loading->second_body())
    append_rect(*grain, kGrain, vertices, cells);
  tria.create_triangulation(vertices, cells, SubCellData());
  for (auto& c : tria.active_cell_iterators())
    for (const unsigned f : c->face_indices()) {
      if (!c->face(f)->at_boundary())
        continue;
      const Point<2> m = c->face(f)->center();
      if (c->material_id() == kBlock) {
        if (std::abs(m[0] - s.block.x0) < tol || std::abs(m[0] - s.block.x1()) < tol ||
            std::abs(m[1] - s.block.y0) < tol)
          c->face(f)->set_boundary_id(kFixed);
        else if (std::abs(m[1] - s.block.y1()) < tol)
          c->face(f)->set_boundary_id(kBlockTop);
      } else {
        if (std::abs(m[1] - s.grain.y0) < tol)
          c->face(f)->set_boundary_id(kGrainBottom);
        else if (std::abs(m[1] - s.grain.y1()) < tol)
          c->face(f)->set_boundary_id(kGrainTop);
        else
          c->face(f)->set_boundary_id(0);
      }
    }
}

// The coarse cells of each rectangle indexed by (ix, iy), so locate() needs no search over
// cells: point evaluation at 10^5 MSDM sites stays cheap.
void ContactProblem::Impl::build_locators() {
  locators.clear();
  const std::vector<const MeshedRect*> bodies{&s.block, loading->second_body()};
  for (const MeshedRect* r : bodies) {
    if (!r)
      break;
    Lattice2 L;
    L.xs.push_back(r->x0);
    for (double d : r->dx)
      L.xs.push_back(L.xs.back() + d);
    L.ys.push_back(r->y0);
    for (double d : r->dy)
      L.ys.push_back(L.ys.back() + d);
    L.cell.resize(r->dx.size() * r->dy.size());
    locators.push_back(std::move(L));
  }
  for (const auto& c : dof.cell_iterators_on_level(0)) {
    Lattice2& L = locators[c->material_id() == kGrain ? 1 : 0];
    const Point<2> m = c->center();
    const auto ix = unsigned(std::upper_bound(L.xs.begin(), L.xs.end(), m[0]) - L.xs.begin() - 1);
    const auto iy = unsigned(std::upper_bound(L.ys.begin(), L.ys.end(), m[1]) - L.ys.begin() - 1);
    L.cell[std::size_t(iy) * (L.xs.size() - 1) + ix] = c;
  }
}

// The active cell holding p (points on shared edges go to either neighbour: the fields
// sampled are continuous) and p's reference coordinates in it. Throws outside the mesh.
std::pair<ActiveIt, Point<2>> ContactProblem::Impl::locate(const Point<2>& p) const {
  const double tol = 1e-9 * h_min;
  for (const Lattice2& L : locators) {
    if (p[0] < L.xs.front() - tol || p[0] > L.xs.back() + tol || p[1] < L.ys.front() - tol ||
        p[1] > L.ys.back() + tol)
      continue;
    auto find = [](const std::vector<double>& e, double v) {
      const auto k = std::upper_bound(e.begin(), e.end(), v) - e.begin() - 1;
      return unsigned(std::clamp<long>(long(k), 0, long(e.size()) - 2));
    };
    const unsigned ix = find(L.xs, p[0]), iy = find(L.ys, p[1]);
    CellIt cell = L.cell[std::size_t(iy) * (L.xs.size() - 1) + ix];
    while (cell->has_children()) {
      unsigned best = 0;
      double best_d = std::numeric_limits<double>::max();
      for (unsigned k = 0; k < cell->n_children(); ++k) {
        const double d = box_distance(cell->child(k), p);
        if (d < best_d) {
          best_d = d;
          best = k;
        }
      }
      cell = cell->child(best);
    }
    const Point<2> lo = cell->vertex(0), hi = cell->vertex(3);
    const Point<2> ref(std::clamp((p[0] - lo[0]) / (hi[0] - lo[0]), 0.0, 1.0),
                       std::clamp((p[1] - lo[1]) / (hi[1] - lo[1]), 0.0, 1.0));
    return {ActiveIt(cell), ref};
  }
  throw std::invalid_argument(fmt_point("point outside the FEM mesh", p));
}

// Support points of every dof, on every rank (the cells are axis-aligned rectangles).
void ContactProblem::Impl::map_support_points() {
  support.assign(dof.n_dofs(), Point<2>());
  const auto& unit = fe.get_unit_support_points();
  std::vector<types::global_dof_index> ids(fe.n_dofs_per_cell());
  for (const auto& c : dof.active_cell_iterators()) {
    c->get_dof_indices(ids);
    const Point<2> lo = c->vertex(0), hi = c->vertex(3);
    for (unsigned i = 0; i < ids.size(); ++i)
      support[ids[i]] =
          Point<2>(lo[0] + unit[i][0] * (hi[0] - lo[0]), lo[1] + unit[i][1] * (hi[1] - lo[1]));
  }
}

// The dofs of one displacement component on the faces with boundary id 'id', sorted by x,
// taken from every cell (not only this rank's): every rank gets the same list.
std::vector<std::pair<double, types::global_dof_index>>
ContactProblem::Impl::boundary_dofs(types::boundary_id id, unsigned component) const {
  std::vector<std::pair<double, types::global_dof_index>> out;
  std::vector<types::global_dof_index> ids(fe.n_dofs_per_cell());
  const double tol = 1e-9 * h_min;
  for (const auto& c : dof.active_cell_iterators())
    for (const unsigned f : c->face_indices()) {
      if (!c->face(f)->at_boundary() || c->face(f)->boundary_id() != id)
        continue;
      c->get_dof_indices(ids);
      const Point<2> a = c->face(f)->vertex(0), b = c->face(f)->vertex(1);
      for (unsigned i = 0; i < ids.size(); ++i) {
        if (fe.system_to_component_index(i).first != component)
          continue;
        const Point<2>& p = support[ids[i]];
        const bool on =
            std::abs(a[0] - b[0]) < tol ? std::abs(p[0] - a[0]) < tol : std::abs(p[1] - a[1]) < tol;
        if (on)
          out.emplace_back(p[0], ids[i]);
      }
    }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// After every (re)meshing: dofs, hanging-node constraints, the loading's contact pairs and the
// fixed dofs, all built from replicated data so every rank holds the same lists.
void ContactProblem::Impl::setup_dofs() {
  const PhaseTimer timer{phases.setup};
  h_min = std::numeric_limits<double>::max();
  for (auto& c : tria.active_cell_iterators())
    h_min = std::min(h_min, c->minimum_vertex_distance());
  dof.reinit(tria);
  dof.distribute_dofs(fe);
  dof_scalar.reinit(tria);
  dof_scalar.distribute_dofs(fe_scalar);
  owned = dof.locally_owned_dofs();
  all = complete_index_set(dof.n_dofs());
  owned_s = dof_scalar.locally_owned_dofs();
  all_s = complete_index_set(dof_scalar.n_dofs());
  hanging.clear();
  hanging.reinit(all);
  DoFTools::make_hanging_node_constraints(dof, hanging);
  hanging.close();
  hanging_s.clear();
  hanging_s.reinit(all_s);
  DoFTools::make_hanging_node_constraints(dof_scalar, hanging_s);
  hanging_s.close();
  map_support_points();

  const detail::BoundaryNodes nodes = [this](types::boundary_id id, unsigned component,
                                             bool keep_hanging) {
    auto v = boundary_dofs(id, component);
    if (!keep_hanging)
      v.erase(std::remove_if(v.begin(), v.end(),
                             [&](const auto& e) { return hanging.is_constrained(e.second); }),
              v.end());
    return v;
  };
  pairs = loading->find_pairs(nodes, 1e-6 * h_min);
  fixed.clear();
  fixed_y.clear();
  for (unsigned comp = 0; comp < 2; ++comp)
    for (const auto& [x, d] : boundary_dofs(kFixed, comp)) {
      fixed.push_back(d);
      if (comp == 1)
        fixed_y.push_back(d);
    }

  // Every candidate pair starts active; the pattern is made by newton() for each active set.
  for (auto& p : pairs)
    p.active = true;
  u_owned.reinit(owned, comm);
  rhs.reinit(owned, comm);
  f_int_owned.reinit(owned, comm);
  u.reinit(owned, all, comm);
  f_int.reinit(owned, all, comm);
  state.assign(tria.n_active_cells() * quad.size(), PointState{});
  trial = state;
  stress_q.assign(state.size(), SymmetricTensor<2, 2>());
}

// Constraints on the Newton increment: hanging nodes; zero on fixed boundaries (and the
// guided grain top in x); for active pairs du_slave = du_master + (u_master + offset -
// u_slave), which restores the contact condition exactly after the step. Every rank builds
// all of them from the same replicated data.
void ContactProblem::Impl::make_constraints() {
  constraints.clear();
  constraints.reinit(all);
  constraints.merge(hanging);
  auto fix = [&](types::global_dof_index d) {
    if (!constraints.is_constrained(d)) {
      constraints.add_line(d);
    }
  };
  for (const auto d : fixed)
    fix(d);
  for (const auto d : loading->guided_dofs())
    fix(d);
  for (const ContactPair& p : pairs) {
    if (!p.active || p.is_master || constraints.is_constrained(p.slave))
      continue;
    constraints.add_line(p.slave);
    constraints.add_entry(p.slave, p.master, 1.0);
    constraints.set_inhomogeneity(p.slave, u[p.master] + p.offset - u[p.slave]);
  }
  constraints.close();
}

// Nodal external forces (grain top, punch reference node), added once (by the first rank).
void ContactProblem::Impl::add_external(double load_factor, PVector& v) const {
  if (rank != 0)
    return;
  for (const auto& [d, f] : loading->nodal_forces(load_factor * s.force_N / s.thickness_m, pairs))
    v(d) += f;
}

// Assembles, over this rank's cells, the condensed tangent (when with_matrix) and residual
// f_ext - f_int, the raw internal force f_int and the trial states. Returns the norm of the
// free residual.
double ContactProblem::Impl::assemble(double load_factor, bool with_matrix) {
  const PhaseTimer timer{phases.assembly};
  if (with_matrix)
    K = 0;
  rhs = 0;
  f_int_owned = 0;
  FEValues<2> fv(mapping, fe, quad,
                 update_values | update_gradients | update_JxW_values | update_quadrature_points);
  FEFaceValues<2> ffv(mapping, fe, face_quad,
                      update_values | update_JxW_values | update_quadrature_points);
  const unsigned dpc = fe.n_dofs_per_cell(), nq = quad.size();
  FullMatrix<double> cell_K(dpc, dpc);
  Vector<double> cell_r(dpc), cell_f(dpc);
  std::vector<types::global_dof_index> ids(dpc);
  std::vector<SymmetricTensor<2, 2>> eps(nq);
  std::vector<SymmetricTensor<2, 2>> B(dpc);
  for (const auto& cell : dof.active_cell_iterators()) {
    if (!cell->is_locally_owned())
      continue;
    fv.reinit(cell);
    cell_K = 0;
    cell_r = 0;
    cell_f = 0;
    fv[disp].get_function_symmetric_gradients(u, eps);
    const ElasticPlasticMaterial& m = material(cell);
    for (unsigned q = 0; q < nq; ++q) {
      const std::size_t k = cell->active_cell_index() * nq + q;
      const PointResponse r = respond(m, s.plane, eps[q], state[k]);
      trial[k] = r.state;
      stress_q[k] = r.stress;
      for (unsigned i = 0; i < dpc; ++i)
        B[i] = fv[disp].symmetric_gradient(i, q);
      const double w = fv.JxW(q);
      for (unsigned i = 0; i < dpc; ++i)
        cell_f(i) += (r.stress * B[i]) * w;
      if (with_matrix)
        for (unsigned j = 0; j < dpc; ++j) {
          // K_ij = B_i : C : B_j = d f_i / d u_j.
          const SymmetricTensor<2, 2> CB = r.tangent * B[j];
          for (unsigned i = 0; i < dpc; ++i)
            cell_K(i, j) += (B[i] * CB) * w;
        }
    }
    for (unsigned i = 0; i < dpc; ++i)
      cell_r(i) = -cell_f(i);
    if (loading->has_traction())
      for (const unsigned f : cell->face_indices())
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == kBlockTop) {
          ffv.reinit(cell, f);
          for (unsigned q = 0; q < face_quad.size(); ++q) {
            const double p = loading->traction_Pa(ffv.quadrature_point(q)[0],
                                                  load_factor * s.force_N / s.thickness_m);
            for (unsigned i = 0; i < dpc; ++i)
              cell_r(i) += -p * ffv[disp].value(i, q)[1] * ffv.JxW(q);
          }
        }
    cell->get_dof_indices(ids);
    f_int_owned.add(ids, cell_f);
    if (with_matrix)
      constraints.distribute_local_to_global(cell_K, cell_r, ids, K, rhs, true);
    else
      constraints.distribute_local_to_global(cell_r, ids, rhs);
  }
  // Nodal forces act on unconstrained dofs (grain top in y, the punch's reference node), so
  // they need no condensation.
  add_external(load_factor, rhs);
  if (with_matrix)
    K.compress(VectorOperation::add);
  rhs.compress(VectorOperation::add);
  f_int_owned.compress(VectorOperation::add);
  f_int = f_int_owned;
  PVector free = rhs;
  constraints.set_zero(free);
  return free.l2_norm();
}

// Direct (MUMPS through Amesos, parallel) for small systems; CG with smoothed-aggregation AMG
// (Trilinos ML, the rigid-body translations as near-null space) for large ones, where a direct
// solve grows superlinearly in time and memory. The condensed tangent is symmetric positive
// definite.
void ContactProblem::Impl::solve_linear(PVector& du) {
  const PhaseTimer timer{phases.linear_solve};
  if (!use_amg()) {
    SolverControl control(1, 0);
    TrilinosWrappers::SolverDirect direct(
        control, TrilinosWrappers::SolverDirect::AdditionalData(false, "Amesos_Mumps"));
    direct.initialize(K);
    direct.solve(du, rhs);
    return;
  }
  TrilinosWrappers::PreconditionAMG amg;
  TrilinosWrappers::PreconditionAMG::AdditionalData data;
  data.elliptic = true;
  data.higher_order_elements = s.degree > 1;
  data.smoother_sweeps = 2;
  data.aggregation_threshold = 0.02;
  DoFTools::extract_constant_modes(dof, ComponentMask(), data.constant_modes);
  amg.initialize(K, data);
  SolverControl control(10000, 1e-13 * rhs.l2_norm());
  SolverCG<PVector> cg(control);
  cg.solve(K, du, rhs, amg);
  linear_iterations += control.last_step();
}

// The sparsity follows the active set: ties condense rows into their masters' rows.
void ContactProblem::Impl::rebuild_pattern() {
  DynamicSparsityPattern dsp(all);
  DoFTools::make_sparsity_pattern(dof, dsp, constraints, false);
  SparsityTools::distribute_sparsity_pattern(dsp, owned, comm, all);
  K.reinit(owned, owned, dsp, comm);
}

// Newton for the current active set. Returns iterations, or -1 on failure.
int ContactProblem::Impl::newton(double load_factor, double& rel_residual) {
  for (unsigned it = 0; it < s.max_newton_iterations; ++it) {
    make_constraints();
    // The active set decides which rows are condensed into which: the matrix pattern
    // follows it (a pattern made once for all pairs active misses entries after releases).
    if (it == 0)
      rebuild_pattern();
    double res = assemble(load_factor, true);
    double inhom = 0.0;
    for (const ContactPair& p : pairs)
      if (p.active && !p.is_master)
        inhom = std::max(inhom, std::abs(u[p.master] + p.offset - u[p.slave]));
    rel_residual = res / load_scale(load_factor);
    if (!std::isfinite(rel_residual)) // a NaN would pass no test below and loop to the limit
      throw std::runtime_error("the FEM residual is not finite (" + std::to_string(rel_residual) +
                               ") at Newton iteration " + std::to_string(it) + " of load factor " +
                               std::to_string(load_factor) + ": the solve is stopped");
    if (std::getenv("MSDM_FEM_DEBUG") && rank == 0)
      std::fprintf(stderr, "newton %u: rel residual %.3e, tie violation %.3e\n", it, rel_residual,
                   inhom);
    if (rel_residual < s.newton_tolerance && inhom <= 1e-12 * h_min)
      return int(it);
    PVector du(owned, comm);
    solve_linear(du);
    ++linear_solves;
    constraints.distribute(du);
    // Backtracking on the residual (plastic steps); a constraint-restoring step is taken
    // whole, since the residual with violated ties is not comparable.
    const PVector u0 = u_owned;
    double step = 1.0;
    u_owned.add(step, du);
    u = u_owned;
    if (inhom <= 1e-12 * h_min) {
      for (int ls = 0; ls < 6; ++ls) {
        make_constraints();
        const double trial_res = assemble(load_factor, false);
        if (trial_res <= res || ls == 5)
          break;
        step *= 0.5;
        u_owned = u0;
        u_owned.add(step, du);
        u = u_owned;
      }
    }
  }
  return -1;
}

// The internal force of every dof with each hanging node's share handed to its parents, as
// the condensed equations see it (a raw force at a hanging node belongs to its parents,
// which may be contact or fixed nodes).
std::vector<double> ContactProblem::Impl::condensed_internal_force() const {
  std::vector<double> f(f_int.size());
  for (types::global_dof_index i = 0; i < f.size(); ++i)
    f[i] = f_int[i];
  for (const auto& line : hanging.get_lines()) {
    for (const auto& [j, c] : line.entries)
      f[j] += c * f[line.index];
    f[line.index] = 0.0;
  }
  return f;
}

// Contact forces and gaps from the internal forces; returns whether the set changed.
bool ContactProblem::Impl::update_active_set() {
  bool changed = false;
  const std::vector<double> f = condensed_internal_force();
  // lambda is a nodal force per unit thickness (N/m) and E * gap has the same unit: a node's
  // stiffness is of order E (per unit thickness), whatever the mesh size.
  const double c =
      s.block_material.lattice_constants ? s.block_material.C11_Pa : s.block_material.E_Pa;
  for (ContactPair& p : pairs) {
    loading->measure(p, f[p.slave], u[p.slave], u[p.master]);
    if (p.is_master)
      continue;
    const bool now = p.lambda - c * p.gap > 0.0;
    changed = changed || now != p.active;
    p.active = now;
  }
  if (std::getenv("MSDM_FEM_DEBUG") && rank == 0) {
    std::size_t n = 0;
    for (const ContactPair& p : pairs)
      n += p.active || p.is_master;
    std::fprintf(stderr, "active set: %zu of %zu nodes%s\n", n, pairs.size(),
                 changed ? " (changed)" : "");
  }
  return changed;
}

// L2 projection of the in-plane trace of the strain onto the continuous scalar space.
void ContactProblem::Impl::project_volumetric_strain() {
  const PhaseTimer timer{phases.projection};
  DynamicSparsityPattern dsp(all_s);
  DoFTools::make_sparsity_pattern(dof_scalar, dsp, hanging_s, false);
  SparsityTools::distribute_sparsity_pattern(dsp, owned_s, comm, all_s);
  TrilinosWrappers::SparseMatrix M;
  M.reinit(owned_s, owned_s, dsp, comm);
  PVector b(owned_s, comm), x(owned_s, comm);
  FEValues<2> fv(mapping, fe, quad, update_gradients | update_JxW_values);
  FEValues<2> fs(mapping, fe_scalar, quad, update_values | update_JxW_values);
  const unsigned dpc = fe_scalar.n_dofs_per_cell(), nq = quad.size();
  FullMatrix<double> cm(dpc, dpc);
  Vector<double> cb(dpc);
  std::vector<types::global_dof_index> ids(dpc);
  std::vector<SymmetricTensor<2, 2>> eps(nq);
  auto cell_s = dof_scalar.begin_active();
  for (const auto& cell : dof.active_cell_iterators()) {
    if (cell->is_locally_owned()) {
      fv.reinit(cell);
      fs.reinit(cell_s);
      fv[disp].get_function_symmetric_gradients(u, eps);
      cm = 0;
      cb = 0;
      for (unsigned q = 0; q < nq; ++q)
        for (unsigned i = 0; i < dpc; ++i) {
          cb(i) += fs.shape_value(i, q) * trace(eps[q]) * fs.JxW(q);
          for (unsigned j = 0; j < dpc; ++j)
            cm(i, j) += fs.shape_value(i, q) * fs.shape_value(j, q) * fs.JxW(q);
        }
      cell_s->get_dof_indices(ids);
      hanging_s.distribute_local_to_global(cm, cb, ids, M, b);
    }
    ++cell_s;
  }
  M.compress(VectorOperation::add);
  b.compress(VectorOperation::add);
  SolverControl control(10000, 1e-14 * b.l2_norm() + 1e-300);
  SolverCG<PVector> cg(control);
  TrilinosWrappers::PreconditionJacobi jacobi;
  jacobi.initialize(M);
  cg.solve(M, x, b, jacobi);
  hanging_s.distribute(x);
  tr_eps_nodal.reinit(owned_s, all_s, comm);
  tr_eps_nodal = x;
}

// Kelly's indicator on every cell (each rank computes its own, all get all), then the top
// fraction refined, with the cells across the grain-block interface kept matching.
void ContactProblem::Impl::refine_mesh() {
  Vector<float> mine(tria.n_active_cells()), err(tria.n_active_cells());
  KellyErrorEstimator<2>::estimate(mapping, dof, face_quad, {}, u, mine);
  Utilities::MPI::sum(mine, comm, err);
  GridRefinement::refine_and_coarsen_fixed_number(tria, err, s.adaptive_fraction, 0.0);
  while (true) {
    tria.prepare_coarsening_and_refinement();
    if (!match_interface_flags())
      break;
  }
  tria.execute_coarsening_and_refinement();
}

// Makes the refine flags of the block's top cells and the grain's bottom cells agree where
// they face each other (same x extent); returns whether a flag was added.
bool ContactProblem::Impl::match_interface_flags() {
  if (!loading->second_body())
    return false;
  const double tol = 1e-6 * h_min;
  std::map<long long, std::vector<Triangulation<2>::active_cell_iterator>> facing;
  for (const auto& c : tria.active_cell_iterators())
    for (const unsigned f : c->face_indices())
      if (c->face(f)->at_boundary() &&
          (c->face(f)->boundary_id() == kBlockTop || c->face(f)->boundary_id() == kGrainBottom))
        facing[std::llround(c->face(f)->center()[0] / tol)].push_back(c);
  bool added = false;
  for (auto& [x, cells] : facing) {
    if (cells.size() < 2)
      continue;
    const bool any =
        std::any_of(cells.begin(), cells.end(), [](const auto& c) { return c->refine_flag_set(); });
    for (auto& c : cells)
      if (any && !c->refine_flag_set()) {
        c->set_refine_flag();
        added = true;
      }
  }
  return added;
}

// One mesh: load steps, each an active-set loop around Newton (the set is updated from the
// contact forces and gaps until it no longer changes), then the contact table, the reaction
// and the projected strain. A load step's plastic states are committed once its set settles.
SolveReport ContactProblem::Impl::solve_on_mesh() {
  SolveReport rep;
  setup_dofs();
  build_locators();
  rep.n_dofs = dof.n_dofs();
  rep.n_cells = tria.n_active_cells();
  rep.candidate_contacts = pairs.size();
  rep.converged = true;
  for (unsigned step = 1; step <= s.load_steps && rep.converged; ++step) {
    const double lf = double(step) / s.load_steps;
    bool settled = false;
    for (unsigned as = 0; as < s.max_active_set_iterations; ++as) {
      double rel = 0.0;
      const int its = newton(lf, rel);
      rep.relative_residual = rel;
      ++rep.active_set_iterations;
      if (its < 0) {
        rep.converged = false;
        break;
      }
      rep.newton_iterations += unsigned(its);
      if (!update_active_set()) {
        settled = true;
        break;
      }
    }
    rep.converged = rep.converged && settled;
    state = trial; // commit the load step
  }
  contact_out.clear();
  for (const ContactPair& p : pairs) {
    ContactNode n{p.x, p.lambda * s.thickness_m, p.gap, p.active || p.is_master};
    rep.active_contacts += n.active ? 1 : 0;
    rep.contact_force_N += n.force_N;
    contact_out.push_back(n);
  }
  for (std::size_t k = 0; k < contact_out.size(); ++k) { // pairs are sorted by x
    const double left = k > 0 ? contact_out[k].x_m - contact_out[k - 1].x_m : 0.0;
    const double right =
        k + 1 < contact_out.size() ? contact_out[k + 1].x_m - contact_out[k].x_m : 0.0;
    const double share = 0.5 * (left + right);
    if (share > 0)
      contact_out[k].pressure_Pa = contact_out[k].force_N / (share * s.thickness_m);
  }
  const std::vector<double> f = condensed_internal_force();
  for (const auto d : fixed_y)
    rep.reaction_N += f[d] * s.thickness_m;
  double alpha = 0.0;
  for (const auto& cell : dof.active_cell_iterators())
    if (cell->is_locally_owned())
      for (unsigned q = 0; q < quad.size(); ++q)
        alpha = std::max(alpha, state[cell->active_cell_index() * quad.size() + q].alpha);
  rep.max_plastic_strain = Utilities::MPI::max(alpha, comm);
  project_volumetric_strain();
  return rep;
}

ContactProblem::ContactProblem(const ProblemSetup& setup) : impl_(std::make_unique<Impl>(setup)) {}
ContactProblem::~ContactProblem() = default;

SolveReport ContactProblem::run() {
  Impl& m = *impl_;
  const auto t0 = std::chrono::steady_clock::now();
  {
    const Impl::PhaseTimer timer{m.phases.setup};
    m.make_grid();
  }
  SolveReport rep;
  std::vector<CycleReport> cycles;
  for (unsigned cycle = 0; cycle <= m.s.adaptive_cycles; ++cycle) {
    const auto tc = std::chrono::steady_clock::now();
    if (cycle > 0) {
      const Impl::PhaseTimer timer{m.phases.setup};
      m.refine_mesh();
    }
    const unsigned lin0 = m.linear_iterations;
    rep = m.solve_on_mesh();
    cycles.push_back(
        {rep.n_dofs, rep.n_cells, rep.newton_iterations, m.linear_iterations - lin0,
         rep.contact_force_N,
         std::chrono::duration<double>(std::chrono::steady_clock::now() - tc).count()});
    if (!rep.converged)
      break;
  }
  rep.cycles = cycles;
  rep.linear_solves = m.linear_solves;
  rep.linear_iterations = m.linear_iterations;
  rep.linear_solver =
      m.use_amg() ? "CG + AMG (Trilinos ML)" : "MUMPS (sparse direct, through Amesos)";
  rep.mpi_ranks = Utilities::MPI::n_mpi_processes(m.comm);
  rep.phases = m.phases;
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

// Structured point location and direct shape-function evaluation: RemotePointEvaluation
// costs milliseconds per point, too slow for the 10^5 sites of a convergence study.
std::vector<double>
ContactProblem::volumetric_strain_at(const std::vector<Point<2>>& points) const {
  const Impl& m = *impl_;
  std::vector<double> out(points.size());
  std::vector<types::global_dof_index> ids(m.fe_scalar.n_dofs_per_cell());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto [cell, ref] = m.locate(points[k]);
    typename DoFHandler<2>::active_cell_iterator sc(&m.tria, cell->level(), cell->index(),
                                                    &m.dof_scalar);
    sc->get_dof_indices(ids);
    double v = 0;
    for (unsigned i = 0; i < ids.size(); ++i)
      v += m.tr_eps_nodal[ids[i]] * m.fe_scalar.shape_value(i, ref);
    out[k] = v;
  }
  return out;
}

std::vector<Tensor<1, 2>>
ContactProblem::displacement_at(const std::vector<Point<2>>& points) const {
  const Impl& m = *impl_;
  std::vector<Tensor<1, 2>> out(points.size());
  std::vector<types::global_dof_index> ids(m.fe.n_dofs_per_cell());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto [cell, ref] = m.locate(points[k]);
    cell->get_dof_indices(ids);
    Tensor<1, 2> v;
    for (unsigned i = 0; i < ids.size(); ++i) {
      const unsigned comp = m.fe.system_to_component_index(i).first;
      v[comp] += m.u[ids[i]] * m.fe.shape_value_component(i, ref, comp);
    }
    out[k] = v;
  }
  return out;
}

const std::vector<ContactNode>& ContactProblem::contact_nodes() const {
  return impl_->contact_out;
}

namespace {
// Eight numbers a cell: stress xx, yy, xy, strain xx, yy, xy, tr eps, alpha (cell averages).
constexpr unsigned kCellValues = 8;

CellSample unpack_cell(const double* v, const Point<2>& centre, unsigned material) {
  CellSample c;
  c.centre = centre;
  c.material = material;
  c.stress[0][0] = v[0];
  c.stress[1][1] = v[1];
  c.stress[0][1] = v[2];
  c.strain[0][0] = v[3];
  c.strain[1][1] = v[4];
  c.strain[0][1] = v[5];
  c.tr_eps = v[6];
  c.alpha = v[7];
  return c;
}
} // namespace

// Adds an owned cell's averages to v[0..kCellValues).
void ContactProblem::Impl::cell_averages(FEValues<2>& fv, const ActiveIt& cell, double* v) const {
  const unsigned nq = quad.size();
  std::vector<SymmetricTensor<2, 2>> eps(nq);
  fv.reinit(cell);
  fv[disp].get_function_symmetric_gradients(u, eps);
  for (unsigned q = 0; q < nq; ++q) {
    const std::size_t k = cell->active_cell_index() * nq + q;
    v[0] += stress_q[k][0][0] / nq;
    v[1] += stress_q[k][1][1] / nq;
    v[2] += stress_q[k][0][1] / nq;
    v[3] += eps[q][0][0] / nq;
    v[4] += eps[q][1][1] / nq;
    v[5] += eps[q][0][1] / nq;
    v[6] += trace(eps[q]) / nq;
    v[7] += state[k].alpha / nq;
  }
}

std::vector<CellSample> ContactProblem::cell_samples() const {
  const Impl& m = *impl_;
  FEValues<2> fv(m.mapping, m.fe, m.quad, update_gradients);
  // This rank's cells, then summed.
  const std::size_t nc = m.tria.n_active_cells();
  std::vector<double> mine(kCellValues * nc, 0.0), sums(kCellValues * nc, 0.0);
  for (const auto& cell : m.dof.active_cell_iterators())
    if (cell->is_locally_owned())
      m.cell_averages(fv, cell, &mine[kCellValues * cell->active_cell_index()]);
  Utilities::MPI::sum(mine, m.comm, sums);
  std::vector<CellSample> out;
  out.reserve(nc);
  for (const auto& cell : m.dof.active_cell_iterators())
    out.push_back(unpack_cell(&sums[kCellValues * cell->active_cell_index()], cell->center(),
                              cell->material_id()));
  return out;
}

std::vector<CellSample> ContactProblem::samples_at(const std::vector<Point<2>>& points) const {
  const Impl& m = *impl_;
  FEValues<2> fv(m.mapping, m.fe, m.quad, update_gradients);
  std::vector<double> mine(kCellValues * points.size(), 0.0), sums(mine.size(), 0.0);
  std::vector<ActiveIt> cells;
  cells.reserve(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    cells.push_back(m.locate(points[k]).first);
    if (cells.back()->is_locally_owned())
      m.cell_averages(fv, cells.back(), &mine[kCellValues * k]);
  }
  Utilities::MPI::sum(mine, m.comm, sums);
  std::vector<CellSample> out;
  out.reserve(points.size());
  for (std::size_t k = 0; k < points.size(); ++k)
    out.push_back(unpack_cell(&sums[kCellValues * k], cells[k]->center(), cells[k]->material_id()));
  return out;
}

void ContactProblem::write_vtu(const std::string& path) const {
  const Impl& m = *impl_;
  const std::vector<CellSample> cs = cell_samples(); // collective
  DataOut<2> out;
  // Every cell, not only this rank's: the fields are on every rank, so one file has them all.
  out.set_cell_selection(
      [](const Triangulation<2>& t) { return Triangulation<2>::cell_iterator(t.begin_active()); },
      [](const Triangulation<2>&, const Triangulation<2>::cell_iterator& c) {
        Triangulation<2>::active_cell_iterator next(c);
        ++next;
        return Triangulation<2>::cell_iterator(next);
      });
  out.attach_dof_handler(m.dof);
  std::vector<DataComponentInterpretation::DataComponentInterpretation> vec(
      2, DataComponentInterpretation::component_is_part_of_vector);
  out.add_data_vector(m.u, std::vector<std::string>(2, fem_vtu_name("displacement")),
                      DataOut<2>::type_dof_data, vec);
  out.add_data_vector(m.dof_scalar, m.tr_eps_nodal, fem_vtu_name("tr_eps"));
  const unsigned nc = unsigned(cs.size());
  Vector<float> sxx(nc), syy(nc), sxy(nc), exx(nc), eyy(nc), exy(nc), tr(nc), al(nc), mat(nc);
  for (unsigned i = 0; i < nc; ++i) {
    sxx[i] = float(cs[i].stress[0][0]);
    syy[i] = float(cs[i].stress[1][1]);
    sxy[i] = float(cs[i].stress[0][1]);
    exx[i] = float(cs[i].strain[0][0]);
    eyy[i] = float(cs[i].strain[1][1]);
    exy[i] = float(cs[i].strain[0][1]);
    tr[i] = float(cs[i].tr_eps);
    al[i] = float(cs[i].alpha);
    mat[i] = float(cs[i].material);
  }
  out.add_data_vector(sxx, fem_vtu_name("stress_xx_Pa"));
  out.add_data_vector(syy, fem_vtu_name("stress_yy_Pa"));
  out.add_data_vector(sxy, fem_vtu_name("stress_xy_Pa"));
  out.add_data_vector(exx, fem_vtu_name("strain_xx"));
  out.add_data_vector(eyy, fem_vtu_name("strain_yy"));
  out.add_data_vector(exy, fem_vtu_name("strain_xy"));
  out.add_data_vector(tr, fem_vtu_name("tr_eps_cell"));
  out.add_data_vector(al, fem_vtu_name("equivalent_plastic_strain"));
  out.add_data_vector(mat, fem_vtu_name("material"));
  // Collective up to here (DataOut sets up its vectors with the other ranks); the patches are
  // then the same on every rank and the first writes them.
  out.build_patches(m.mapping, m.s.degree);
  if (m.rank != 0)
    return;
  // Under a temporary name, renamed into place only when the stream reports no error after the
  // close (a full disk shows there), so no truncated fem.vtu is ever left under its name.
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  std::ofstream f(tmp);
  out.write_vtu(f);
  f.close();
  if (!f) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path + " (disk full, quota or size limit?)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

} // namespace msdm::fem
