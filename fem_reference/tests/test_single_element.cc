// A single finite element (Q1 and Q2, Gauss quadrature, the same FEValues kernels and material
// update the contact problem assembles with) driven past yield and back:
//  - plane stress, uniaxial stress: the top edge is pulled by a prescribed displacement, the
//    lateral displacements are unknowns found by Newton on the element's own tangent, so the
//    element must reproduce the 1D bilinear curve sigma(eps) with sigma_xx = 0, unload with
//    slope E and reload onto the hardening line;
//  - plane strain, uniaxial strain: every lateral displacement held at zero, the closed-form
//    response of J2 with linear hardening, elastic unloading with the constrained modulus
//    lambda + 2 mu.
// The stress is read off as the element's nodal reaction on the top edge over its width, as a
// test machine reads it, not from the quadrature points. Newton with the consistent tangent
// converges quadratically: the iteration count per step is checked too.

#include "msdm_fem/constitutive.hpp"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace msdm::fem {
namespace {

using namespace dealii;

const double E = 200e9, nu = 0.3, sy = 400e6, Ep = 5e9;
const double width_m = 2e-6, height_m = 1e-6; // a lattice-sized, non-square element

// One cell of degree p on [0, w] x [0, h] with its quadrature history.
class SingleElement {
public:
  SingleElement(unsigned degree, Plane plane)
      : plane_(plane), fe_(FE_Q<2>(degree), 2), dof_(tria_), quad_(degree + 1) {
    GridGenerator::hyper_rectangle(tria_, Point<2>(0, 0), Point<2>(width_m, height_m));
    dof_.distribute_dofs(fe_);
    u_.reinit(dof_.n_dofs());
    state_.resize(quad_.size());
    const auto cell = dof_.begin_active();
    const std::vector<Point<2>>& ref = fe_.get_unit_support_points();
    ids_.resize(fe_.n_dofs_per_cell());
    cell->get_dof_indices(ids_);
    for (unsigned i = 0; i < ids_.size(); ++i) {
      const unsigned comp = fe_.system_to_component_index(i).first;
      const Point<2> y = cell->vertex(0) + Point<2>(ref[i][0] * width_m, ref[i][1] * height_m);
      const bool bottom = y[1]<1e-3 * height_m, top = y[1]>(1 - 1e-3) * height_m;
      const bool left = y[0] < 1e-3 * width_m;
      Kind k = Kind::free;
      if (comp == 1)
        k = bottom ? Kind::zero : top ? Kind::pulled : Kind::free;
      else if (plane_ == Plane::strain || (left && bottom))
        k = Kind::zero; // uniaxial strain: no lateral motion; uniaxial stress: pin one node
      kind_.push_back(k);
      top_y_.push_back(comp == 1 && top);
    }
  }

  // Moves the top edge to eps_yy * h in increments of at most max_increment (load steps, as
  // the contact problem takes them), committing the history after each; returns the top
  // reaction over the width (the axial stress) and sets the largest Newton count of a step.
  double pull_to(double eps_yy, unsigned& newton_iterations) {
    const double max_increment = 0.5 * sy / E;
    const auto steps =
        static_cast<unsigned>(std::ceil(std::abs(eps_yy - eps_now_) / max_increment - 1e-9));
    const double start = eps_now_;
    double sigma = 0;
    newton_iterations = 0;
    for (unsigned k = 1; k <= std::max(steps, 1u); ++k) {
      unsigned its = 0;
      sigma = step_to(start + (eps_yy - start) * k / std::max(steps, 1u), its);
      newton_iterations = std::max(newton_iterations, its);
    }
    eps_now_ = eps_yy;
    return sigma;
  }

  // Largest |sigma_xx| over the quadrature points (uniaxial stress: must vanish).
  double lateral_stress() const { return lateral_; }
  double alpha() const { return state_[0].alpha; }

private:
  enum class Kind { free, zero, pulled };

  double step_to(double eps_yy, unsigned& newton_iterations) {
    for (unsigned i = 0; i < ids_.size(); ++i)
      if (kind_[i] == Kind::pulled)
        u_(ids_[i]) = eps_yy * height_m;
    std::vector<unsigned> free; // local dof numbers (the cell's dofs are the global ones)
    for (unsigned i = 0; i < ids_.size(); ++i)
      if (kind_[i] == Kind::free)
        free.push_back(i);
    FullMatrix<double> K;
    Vector<double> f;
    newton_iterations = 0;
    for (unsigned it = 0; it < 30; ++it) {
      assemble(K, f, false);
      double norm = 0;
      for (const unsigned i : free)
        norm = std::max(norm, std::abs(f(i)));
      if (norm <= 1e-12 * sy * width_m || free.empty())
        break;
      const auto nf = static_cast<unsigned>(free.size());
      FullMatrix<double> Kff(nf, nf);
      Vector<double> rf(nf), du(nf);
      for (unsigned a = 0; a < free.size(); ++a) {
        rf(a) = -f(free[a]);
        for (unsigned b = 0; b < free.size(); ++b)
          Kff(a, b) = K(free[a], free[b]);
      }
      Kff.gauss_jordan();
      Kff.vmult(du, rf);
      for (unsigned a = 0; a < free.size(); ++a)
        u_(ids_[free[a]]) += du(a);
      ++newton_iterations;
    }
    assemble(K, f, true);
    double top = 0;
    for (unsigned i = 0; i < ids_.size(); ++i)
      if (top_y_[i])
        top += f(i);
    return top / width_m;
  }

  void assemble(FullMatrix<double>& K, Vector<double>& f, bool commit) {
    const unsigned n = fe_.n_dofs_per_cell();
    K.reinit(n, n);
    f.reinit(n);
    FEValues<2> fv(fe_, quad_, update_gradients | update_JxW_values);
    const FEValuesExtractors::Vector disp(0);
    const auto cell = dof_.begin_active();
    fv.reinit(cell);
    std::vector<SymmetricTensor<2, 2>> eps(quad_.size());
    fv[disp].get_function_symmetric_gradients(u_, eps);
    const ElasticPlasticMaterial m = ElasticPlasticMaterial::j2(E, nu, sy, Ep);
    lateral_ = 0;
    for (unsigned q = 0; q < quad_.size(); ++q) {
      const PointResponse r = respond(m, plane_, eps[q], state_[q]);
      lateral_ = std::max(lateral_, std::abs(r.stress[0][0]));
      if (commit)
        state_[q] = r.state;
      for (unsigned i = 0; i < n; ++i) {
        const SymmetricTensor<2, 2> Bi = fv[disp].symmetric_gradient(i, q);
        f(i) += (r.stress * Bi) * fv.JxW(q);
        for (unsigned j = 0; j < n; ++j)
          K(i, j) += (Bi * (r.tangent * fv[disp].symmetric_gradient(j, q))) * fv.JxW(q);
      }
    }
  }

  Plane plane_;
  Triangulation<2> tria_;
  FESystem<2> fe_;
  DoFHandler<2> dof_;
  QGauss<2> quad_;
  Vector<double> u_;
  std::vector<PointState> state_;
  std::vector<types::global_dof_index> ids_;
  std::vector<Kind> kind_;
  std::vector<bool> top_y_;
  double lateral_ = 0;
  double eps_now_ = 0;
};

class SingleElementOfDegree : public ::testing::TestWithParam<unsigned> {};

TEST_P(SingleElementOfDegree, UniaxialStressFollowsTheBilinearCurveAndUnloadsElastically) {
  SingleElement el(GetParam(), Plane::stress);
  const double ey = sy / E;
  auto bilinear = [&](double e) { return e <= ey ? E * e : sy + Ep * (e - ey); };
  unsigned its = 0, max_its = 0;
  auto pull = [&](double e) {
    const double s = el.pull_to(e, its);
    max_its = std::max(max_its, its);
    EXPECT_LT(el.lateral_stress(), 1e-9 * sy) << e / ey;
    return s;
  };
  for (double e : {0.5 * ey, ey, 1.5 * ey, 3 * ey, 10 * ey})
    EXPECT_NEAR(pull(e), bilinear(e), 1e-9 * sy) << e / ey;
  const double top = bilinear(10 * ey);
  EXPECT_NEAR(pull(9 * ey), top - E * ey, 1e-9 * sy);       // unloading with slope E
  EXPECT_NEAR(pull(10 * ey), top, 1e-9 * sy);               // elastic reloading to the peak
  EXPECT_NEAR(pull(12 * ey), bilinear(12 * ey), 1e-9 * sy); // back on the hardening line
  EXPECT_NEAR(el.alpha(), 12 * ey - bilinear(12 * ey) / E, 1e-12);
  // Quadratic convergence of Newton on the consistent tangent: every plastic step of eps_y / 2
  // converges in a handful of iterations (the elastic tangent needs dozens).
  EXPECT_LE(max_its, 6u);
  std::printf("largest Newton count of a step: %u\n", max_its);
}

TEST_P(SingleElementOfDegree, UniaxialStrainInPlaneStrainMatchesTheClosedForm) {
  SingleElement el(GetParam(), Plane::strain);
  const double mu = E / (2 * (1 + nu)), lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
  const double kappa = lambda + 2 * mu / 3, H = E * Ep / (E - Ep);
  const double e_y = sy / (2 * mu); // the von Mises stress is 2 mu |eps| under uniaxial strain
  auto loading = [&](double e) {
    return e <= e_y ? (lambda + 2 * mu) * e
                    : kappa * e + 2.0 / 3.0 * (sy + H * (2 * mu * e - sy) / (3 * mu + H));
  };
  unsigned its = 0;
  for (double e : {0.5 * e_y, 2 * e_y, 5 * e_y})
    EXPECT_NEAR(el.pull_to(e, its), loading(e), 1e-9 * sy) << e / e_y;
  // Unloading by less than the elastic range (2 sigma_y over 2 mu after hardening) is elastic
  // with the constrained modulus.
  const double de = 0.5 * e_y;
  EXPECT_NEAR(el.pull_to(5 * e_y - de, its), loading(5 * e_y) - (lambda + 2 * mu) * de, 1e-9 * sy);
}

std::string degree_name(const ::testing::TestParamInfo<unsigned>& p) {
  return p.param == 1 ? "Q1" : "Q2";
}
INSTANTIATE_TEST_SUITE_P(Q1AndQ2, SingleElementOfDegree, ::testing::Values(1u, 2u), degree_name);

} // namespace
} // namespace msdm::fem
