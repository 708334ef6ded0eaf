#include "msdm_fem/contact_problem.hpp"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/precondition.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numeric>
#include <stdexcept>

namespace msdm::fem {

using namespace dealii;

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

namespace {
// Boundary ids.
constexpr types::boundary_id kFixed = 1, kBlockTop = 2, kGrainBottom = 3, kGrainTop = 4;
constexpr types::material_id kBlock = 0, kGrain = 1;

void mesh_rect(Triangulation<2>& tria, const MeshedRect& r) {
  GridGenerator::subdivided_hyper_rectangle(tria, {r.dx, r.dy}, Point<2>(r.x0, r.y0),
                                            Point<2>(r.x1(), r.y1()));
}
} // namespace

// A node pair that may touch: 'slave' is constrained to 'master' (+ offset) while active.
struct ContactPair {
  types::global_dof_index slave, master;
  double x;
  double offset; // punch profile relative to the master node, h(x) - h(x_master)
  bool active = true;
  bool is_master = false; // the punch's own reference node: always in contact
  double lambda = 0.0, gap = 0.0;
};

struct ContactProblem::Impl {
  ProblemSetup s;
  Triangulation<2> tria;
  FESystem<2> fe;
  FE_Q<2> fe_scalar;
  DoFHandler<2> dof, dof_scalar;
  MappingQ<2> mapping{1};
  QGauss<2> quad;
  QGauss<1> face_quad;
  const FEValuesExtractors::Vector disp{0};

  AffineConstraints<double> constraints;
  SparsityPattern pattern;
  SparseMatrix<double> K;
  Vector<double> u, rhs, f_int, f_ext_nodal;
  std::vector<PointState> state, trial;
  std::vector<SymmetricTensor<2, 2>> stress_q;
  std::vector<types::global_dof_index> grain_top_y, fixed_y;
  std::vector<ContactPair> pairs;
  std::vector<ContactNode> contact_out;
  Vector<double> tr_eps_nodal;
  double h_min = 0.0;
  unsigned linear_solves = 0;

  explicit Impl(const ProblemSetup& setup)
      : s(setup), fe(FE_Q<2>(setup.degree), 2), fe_scalar(setup.degree), quad(setup.degree + 1),
        face_quad(setup.degree + 1) {}

  const ElasticPlasticMaterial& material(const DoFHandler<2>::active_cell_iterator& c) const {
    return c->material_id() == kGrain ? s.grain_material : s.block_material;
  }

  void make_grid() {
    const double tol = 1e-9 * std::min(*std::min_element(s.block.dx.begin(), s.block.dx.end()),
                                       *std::min_element(s.block.dy.begin(), s.block.dy.end()));
    Triangulation<2> block;
    mesh_rect(block, s.block);
    for (auto& c : block.active_cell_iterators())
      c->set_material_id(kBlock);
    if (s.loading == Loading::grain) {
      if (s.grain_gap_m <= tol)
        throw std::invalid_argument("the grain mesh must start above the block (grain_gap_m > 0)");
      Triangulation<2> grain;
      mesh_rect(grain, s.grain);
      for (auto& c : grain.active_cell_iterators())
        c->set_material_id(kGrain);
      GridGenerator::merge_triangulations(block, grain, tria);
    } else {
      tria.copy_triangulation(block);
    }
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
    h_min = std::numeric_limits<double>::max();
    for (auto& c : tria.active_cell_iterators())
      h_min = std::min(h_min, c->minimum_vertex_distance());
  }

  // Point location on the structured rectangles: cumulative cell edges per body and the
  // active cell (index) at each (ix, iy), so that a point is found by two binary searches.
  struct Lattice2 {
    std::vector<double> xs, ys;                            // cell edges
    std::vector<DoFHandler<2>::active_cell_iterator> cell; // ix fastest
  };
  std::vector<Lattice2> locators;

  void build_locators() {
    locators.clear();
    for (const MeshedRect* r : {&s.block, &s.grain}) {
      if (r == &s.grain && s.loading != Loading::grain)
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
    for (const auto& c : dof.active_cell_iterators()) {
      Lattice2& L = locators[c->material_id() == kGrain ? 1 : 0];
      const Point<2> m = c->center();
      const auto ix = unsigned(std::upper_bound(L.xs.begin(), L.xs.end(), m[0]) - L.xs.begin() - 1);
      const auto iy = unsigned(std::upper_bound(L.ys.begin(), L.ys.end(), m[1]) - L.ys.begin() - 1);
      L.cell[std::size_t(iy) * (L.xs.size() - 1) + ix] = c;
    }
  }

  // The cell holding p (points on shared edges go to either neighbour: the fields sampled are
  // continuous) and p's reference coordinates in it. Throws for points outside the mesh.
  std::pair<DoFHandler<2>::active_cell_iterator, Point<2>> locate(const Point<2>& p) const {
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
      const auto cell = L.cell[std::size_t(iy) * (L.xs.size() - 1) + ix];
      const Point<2> ref(std::clamp((p[0] - L.xs[ix]) / (L.xs[ix + 1] - L.xs[ix]), 0.0, 1.0),
                         std::clamp((p[1] - L.ys[iy]) / (L.ys[iy + 1] - L.ys[iy]), 0.0, 1.0));
      return {cell, ref};
    }
    throw std::invalid_argument(fmt_point("point outside the FEM mesh", p));
  }

  static std::string fmt_point(const char* what, const Point<2>& p) {
    return std::string(what) + " (" + std::to_string(p[0]) + ", " + std::to_string(p[1]) + ")";
  }

  std::vector<std::pair<double, types::global_dof_index>>
  boundary_y_dofs(types::boundary_id id, const std::vector<Point<2>>& support) const {
    const IndexSet set = DoFTools::extract_boundary_dofs(
        dof, fe.component_mask(FEValuesExtractors::Scalar(1)), {id});
    std::vector<std::pair<double, types::global_dof_index>> out;
    for (const auto d : set)
      out.emplace_back(support[d][0], d);
    std::sort(out.begin(), out.end());
    return out;
  }

  void setup_dofs() {
    dof.reinit(tria);
    dof.distribute_dofs(fe);
    dof_scalar.reinit(tria);
    dof_scalar.distribute_dofs(fe_scalar);
    std::vector<Point<2>> support(dof.n_dofs());
    DoFTools::map_dofs_to_support_points(mapping, dof, support);

    const auto top = boundary_y_dofs(kBlockTop, support);
    pairs.clear();
    const double tol = 1e-6 * h_min;
    if (s.loading == Loading::grain) {
      std::map<long long, types::global_dof_index> by_x;
      for (const auto& [x, d] : top)
        by_x[std::llround(x / tol)] = d;
      for (const auto& [x, d] : boundary_y_dofs(kGrainBottom, support)) {
        auto it = by_x.find(std::llround(x / tol));
        if (it == by_x.end())
          throw std::invalid_argument("grain bottom node has no block node at the same x");
        pairs.push_back({d, it->second, x, 0.0});
      }
      for (const auto& [x, d] : boundary_y_dofs(kGrainTop, support))
        grain_top_y.push_back(d);
    } else if (s.loading == Loading::punch) {
      auto profile = [&](double x) {
        const double dx = x - s.centre_x_m;
        return s.radius_m > 0 ? dx * dx / (2 * s.radius_m) : 0.0;
      };
      std::vector<std::pair<double, types::global_dof_index>> cand;
      // Candidates: the flat punch's width, or the search width given for a cylinder (all
      // of the top when none is given).
      for (const auto& [x, d] : top)
        if ((s.radius_m > 0 && s.half_width_m <= 0) ||
            std::abs(x - s.centre_x_m) <= s.half_width_m + tol)
          cand.emplace_back(x, d);
      if (cand.empty())
        throw std::invalid_argument("the punch covers no node of the block's top");
      const auto master = *std::min_element(cand.begin(), cand.end(), [&](auto a, auto b) {
        return std::abs(a.first - s.centre_x_m) < std::abs(b.first - s.centre_x_m);
      });
      for (const auto& [x, d] : cand) {
        ContactPair p{d, master.second, x, profile(x) - profile(master.first)};
        p.is_master = d == master.second;
        pairs.push_back(p);
      }
    }
    const IndexSet fixed = DoFTools::extract_boundary_dofs(
        dof, fe.component_mask(FEValuesExtractors::Scalar(1)), {kFixed});
    fixed_y.assign(fixed.begin(), fixed.end());

    // Every candidate pair starts active; the pattern is made by newton() for each active set.
    for (auto& p : pairs)
      p.active = true;
    u.reinit(dof.n_dofs());
    rhs.reinit(dof.n_dofs());
    f_int.reinit(dof.n_dofs());
    f_ext_nodal.reinit(dof.n_dofs());
    state.assign(tria.n_active_cells() * quad.size(), PointState{});
    trial = state;
    stress_q.assign(state.size(), SymmetricTensor<2, 2>());
  }

  // Constraints on the Newton increment: zero on fixed boundaries (and the guided grain top in
  // x); for active pairs du_slave = du_master + (u_master + offset - u_slave), which restores
  // the contact condition exactly after the step.
  void make_constraints() {
    constraints.clear();
    VectorTools::interpolate_boundary_values(mapping, dof, kFixed, Functions::ZeroFunction<2>(2),
                                             constraints);
    if (s.loading == Loading::grain && s.grain_guided)
      VectorTools::interpolate_boundary_values(mapping, dof, kGrainTop,
                                               Functions::ZeroFunction<2>(2), constraints,
                                               fe.component_mask(FEValuesExtractors::Scalar(0)));
    for (const ContactPair& p : pairs) {
      if (!p.active || p.is_master || constraints.is_constrained(p.slave))
        continue;
      constraints.add_line(p.slave);
      constraints.add_entry(p.slave, p.master, 1.0);
      const double uu = u.size() ? u[p.master] + p.offset - u[p.slave] : 0.0;
      constraints.set_inhomogeneity(p.slave, uu);
    }
    constraints.close();
  }

  void assemble_external(double load_factor) {
    f_ext_nodal = 0;
    const double F = load_factor * s.force_N / s.thickness_m; // per unit thickness
    if (s.loading == Loading::grain) {
      for (const auto d : grain_top_y)
        f_ext_nodal[d] = -F / double(grain_top_y.size());
    } else if (s.loading == Loading::punch) {
      for (const ContactPair& p : pairs)
        if (p.is_master)
          f_ext_nodal[p.master] = -F;
    }
  }

  double patch_pressure(double x, double load_factor) const {
    const double a = s.half_width_m, F = load_factor * s.force_N / s.thickness_m;
    const double r = x - s.centre_x_m;
    if (std::abs(r) > a)
      return 0.0;
    return s.elliptical ? 2 * F / (M_PI * a) * std::sqrt(std::max(0.0, 1 - r * r / (a * a)))
                        : F / (2 * a);
  }

  // Assembles the condensed tangent (when with_matrix) and residual f_ext - f_int, the raw
  // internal force f_int and the trial states. Returns the norm of the free residual.
  double assemble(double load_factor, bool with_matrix) {
    if (with_matrix)
      K = 0;
    rhs = 0;
    f_int = 0;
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
      if (s.loading == Loading::patch)
        for (const unsigned f : cell->face_indices())
          if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == kBlockTop) {
            ffv.reinit(cell, f);
            for (unsigned q = 0; q < face_quad.size(); ++q) {
              const double p = patch_pressure(ffv.quadrature_point(q)[0], load_factor);
              for (unsigned i = 0; i < dpc; ++i)
                cell_r(i) += -p * ffv[disp].value(i, q)[1] * ffv.JxW(q);
            }
          }
      cell->get_dof_indices(ids);
      for (unsigned i = 0; i < dpc; ++i)
        f_int[ids[i]] += cell_f(i);
      if (with_matrix)
        constraints.distribute_local_to_global(cell_K, cell_r, ids, K, rhs, true);
      else
        constraints.distribute_local_to_global(cell_r, ids, rhs);
    }
    Vector<double> ext = f_ext_nodal;
    constraints.condense(ext);
    rhs += ext;
    Vector<double> free = rhs;
    constraints.set_zero(free);
    return free.l2_norm();
  }

  double load_scale(double load_factor) const {
    return std::max(1e-300, load_factor * s.force_N / s.thickness_m);
  }

  // Newton for the current active set. Returns iterations, or -1 on failure.
  bool use_amg() const {
    return s.linear_solver == LinearSolver::amg ||
           (s.linear_solver == LinearSolver::automatic && dof.n_dofs() > 200000);
  }

  // Direct (UMFPACK) for small systems; CG with smoothed-aggregation AMG (Trilinos ML, the
  // rigid-body translations as near-null space) for large ones, where a direct solve grows
  // superlinearly in time and memory. The condensed tangent is symmetric positive definite.
  void solve_linear(Vector<double>& du) {
    if (!use_amg()) {
      SparseDirectUMFPACK direct;
      direct.initialize(K);
      direct.vmult(du, rhs);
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
    SolverCG<Vector<double>> cg(control);
    cg.solve(K, du, rhs, amg);
    linear_iterations += control.last_step();
  }
  unsigned linear_iterations = 0;

  void rebuild_pattern() {
    DynamicSparsityPattern dsp(dof.n_dofs());
    DoFTools::make_sparsity_pattern(dof, dsp, constraints, false);
    pattern.copy_from(dsp);
    K.reinit(pattern);
  }

  int newton(double load_factor, double& rel_residual) {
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
      if (std::getenv("MSDM_FEM_DEBUG"))
        std::fprintf(stderr, "newton %u: rel residual %.3e, tie violation %.3e\n", it, rel_residual,
                     inhom);
      if (rel_residual < s.newton_tolerance && inhom <= 1e-12 * h_min)
        return int(it);
      Vector<double> du(dof.n_dofs());
      solve_linear(du);
      ++linear_solves;
      constraints.distribute(du);
      // Backtracking on the residual (plastic steps); a constraint-restoring step is taken
      // whole, since the residual with violated ties is not comparable.
      const Vector<double> u0 = u;
      double step = 1.0;
      u.add(step, du);
      if (inhom <= 1e-12 * h_min) {
        for (int ls = 0; ls < 6; ++ls) {
          make_constraints();
          const double trial_res = assemble(load_factor, false);
          if (trial_res <= res || ls == 5)
            break;
          step *= 0.5;
          u = u0;
          u.add(step, du);
        }
      }
    }
    return -1;
  }

  // Contact forces and gaps from the raw internal forces; returns whether the set changed.
  bool update_active_set() {
    bool changed = false;
    // lambda is a nodal force per unit thickness (N/m) and E * gap has the same unit: a node's
    // stiffness is of order E (per unit thickness), whatever the mesh size.
    const double c =
        s.block_material.lattice_constants ? s.block_material.C11_Pa : s.block_material.E_Pa;
    for (ContactPair& p : pairs) {
      if (s.loading == Loading::grain) {
        p.lambda = p.active ? f_int[p.slave] : 0.0;
        p.gap = p.active ? 0.0 : u[p.slave] - u[p.master];
      } else {
        p.lambda = (p.active || p.is_master) ? -f_int[p.slave] : 0.0;
        p.gap = (p.active || p.is_master) ? 0.0 : u[p.master] + p.offset - u[p.slave];
      }
      if (p.is_master)
        continue;
      const bool now = p.lambda - c * p.gap > 0.0;
      changed = changed || now != p.active;
      p.active = now;
    }
    if (std::getenv("MSDM_FEM_DEBUG")) {
      std::size_t n = 0;
      for (const ContactPair& p : pairs)
        n += p.active || p.is_master;
      std::fprintf(stderr, "active set: %zu of %zu nodes%s\n", n, pairs.size(),
                   changed ? " (changed)" : "");
    }
    return changed;
  }

  void project_volumetric_strain() {
    SparsityPattern sp;
    DynamicSparsityPattern dsp(dof_scalar.n_dofs());
    DoFTools::make_sparsity_pattern(dof_scalar, dsp);
    sp.copy_from(dsp);
    SparseMatrix<double> M(sp);
    Vector<double> b(dof_scalar.n_dofs());
    FEValues<2> fv(mapping, fe, quad, update_gradients | update_JxW_values);
    FEValues<2> fs(mapping, fe_scalar, quad, update_values | update_JxW_values);
    const unsigned dpc = fe_scalar.n_dofs_per_cell(), nq = quad.size();
    FullMatrix<double> cm(dpc, dpc);
    Vector<double> cb(dpc);
    std::vector<types::global_dof_index> ids(dpc);
    std::vector<SymmetricTensor<2, 2>> eps(nq);
    auto cell_s = dof_scalar.begin_active();
    for (const auto& cell : dof.active_cell_iterators()) {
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
      for (unsigned i = 0; i < dpc; ++i) {
        b(ids[i]) += cb(i);
        for (unsigned j = 0; j < dpc; ++j)
          M.add(ids[i], ids[j], cm(i, j));
      }
      ++cell_s;
    }
    tr_eps_nodal.reinit(dof_scalar.n_dofs());
    SolverControl control(10000, 1e-14 * b.l2_norm() + 1e-300);
    SolverCG<Vector<double>> cg(control);
    PreconditionSSOR<SparseMatrix<double>> ssor;
    ssor.initialize(M, 1.2);
    cg.solve(M, tr_eps_nodal, b, ssor);
  }
};

ContactProblem::ContactProblem(const ProblemSetup& setup) : impl_(std::make_unique<Impl>(setup)) {}
ContactProblem::~ContactProblem() = default;

SolveReport ContactProblem::run() {
  Impl& m = *impl_;
  const auto t0 = std::chrono::steady_clock::now();
  m.make_grid();
  m.setup_dofs();
  m.build_locators();
  SolveReport rep;
  rep.n_dofs = m.dof.n_dofs();
  rep.n_cells = m.tria.n_active_cells();
  rep.candidate_contacts = m.pairs.size();
  rep.converged = true;
  for (unsigned step = 1; step <= m.s.load_steps && rep.converged; ++step) {
    const double lf = double(step) / m.s.load_steps;
    m.assemble_external(lf);
    bool settled = false;
    for (unsigned as = 0; as < m.s.max_active_set_iterations; ++as) {
      double rel = 0.0;
      const int its = m.newton(lf, rel);
      rep.relative_residual = rel;
      ++rep.active_set_iterations;
      if (its < 0) {
        rep.converged = false;
        break;
      }
      rep.newton_iterations += unsigned(its);
      if (!m.update_active_set()) {
        settled = true;
        break;
      }
    }
    rep.converged = rep.converged && settled;
    m.state = m.trial; // commit the load step
  }
  rep.linear_solves = m.linear_solves;
  rep.linear_iterations = m.linear_iterations;
  rep.linear_solver = m.use_amg() ? "CG + AMG (Trilinos ML)" : "UMFPACK (sparse direct)";
  m.contact_out.clear();
  for (const ContactPair& p : m.pairs) {
    ContactNode n{p.x, p.lambda * m.s.thickness_m, p.gap, p.active || p.is_master};
    rep.active_contacts += n.active ? 1 : 0;
    rep.contact_force_N += n.force_N;
    m.contact_out.push_back(n);
  }
  for (const auto d : m.fixed_y)
    rep.reaction_N += m.f_int[d] * m.s.thickness_m;
  for (const PointState& ps : m.state)
    rep.max_plastic_strain = std::max(rep.max_plastic_strain, ps.alpha);
  m.project_volumetric_strain();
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

std::vector<CellSample> ContactProblem::cell_samples() const {
  const Impl& m = *impl_;
  FEValues<2> fv(m.mapping, m.fe, m.quad, update_gradients);
  const unsigned nq = m.quad.size();
  std::vector<SymmetricTensor<2, 2>> eps(nq);
  std::vector<CellSample> out;
  for (const auto& cell : m.dof.active_cell_iterators()) {
    fv.reinit(cell);
    fv[m.disp].get_function_symmetric_gradients(m.u, eps);
    CellSample c;
    c.centre = cell->center();
    c.material = cell->material_id();
    for (unsigned q = 0; q < nq; ++q) {
      const std::size_t k = cell->active_cell_index() * nq + q;
      c.stress += m.stress_q[k] / double(nq);
      c.tr_eps += trace(eps[q]) / nq;
      c.alpha += m.state[k].alpha / nq;
    }
    out.push_back(c);
  }
  return out;
}

void ContactProblem::write_vtu(const std::string& path) const {
  const Impl& m = *impl_;
  DataOut<2> out;
  out.attach_dof_handler(m.dof);
  std::vector<DataComponentInterpretation::DataComponentInterpretation> vec(
      2, DataComponentInterpretation::component_is_part_of_vector);
  out.add_data_vector(m.u, std::vector<std::string>(2, "displacement"), DataOut<2>::type_dof_data,
                      vec);
  out.add_data_vector(m.dof_scalar, m.tr_eps_nodal, "tr_eps");
  const std::vector<CellSample> cs = cell_samples();
  const unsigned nc = unsigned(cs.size());
  Vector<float> sxx(nc), syy(nc), sxy(nc), tr(nc), al(nc), mat(nc);
  for (unsigned i = 0; i < nc; ++i) {
    sxx[i] = float(cs[i].stress[0][0]);
    syy[i] = float(cs[i].stress[1][1]);
    sxy[i] = float(cs[i].stress[0][1]);
    tr[i] = float(cs[i].tr_eps);
    al[i] = float(cs[i].alpha);
    mat[i] = float(cs[i].material);
  }
  out.add_data_vector(sxx, "stress_xx_Pa");
  out.add_data_vector(syy, "stress_yy_Pa");
  out.add_data_vector(sxy, "stress_xy_Pa");
  out.add_data_vector(tr, "tr_eps_cell");
  out.add_data_vector(al, "equivalent_plastic_strain");
  out.add_data_vector(mat, "material");
  out.build_patches(m.mapping, m.s.degree);
  std::ofstream f(path);
  out.write_vtu(f);
  if (!f)
    throw std::runtime_error("cannot write " + path);
}

} // namespace msdm::fem
