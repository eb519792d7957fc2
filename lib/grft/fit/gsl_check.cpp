#include "grft/fit/gsl_check.hpp"

#include <cmath>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"

namespace grft::fit {

namespace {
struct GslData {
  ModelSetup setup;
  const DragTable* table;
};

int Residuals(const gsl_vector* x, void* ctx, gsl_vector* f) {
  const auto* d = static_cast<const GslData*>(ctx);
  std::vector<double> p(x->size);
  for (std::size_t k = 0; k < x->size; ++k) p[k] = gsl_vector_get(x, k);
  const DragTable& t = *d->table;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const auto F = ModelForces(d->setup, p.data(), t.psi_deg[i] * kPi / 180.0);
    const double wp = t.has_std() ? 1.0 / t.F_perp_std_N[i] : 1.0;
    const double wa = t.has_std() ? 1.0 / t.F_par_std_N[i] : 1.0;
    gsl_vector_set(f, 2 * i, (F.perp - t.F_perp_N[i]) * wp);
    gsl_vector_set(f, 2 * i + 1, (F.par - t.F_par_N[i]) * wa);
  }
  return GSL_SUCCESS;
}
}  // namespace

GslFitResult FitWithGsl(const DragTable& table, const Options& options,
                        const std::vector<double>& initial) {
  if (options.loss != Loss::NONE) throw Error("FitWithGsl: only loss = none is supported");
  GslData data{{}, &table};
  const std::string err = ResolveSetup(table, options, &data.setup);
  if (!err.empty()) throw Error(err);
  const std::size_t n = 2 * table.size(), p = initial.size();
  if (p != ModelParameters(options.model).size() || n < p)
    throw Error("FitWithGsl: wrong number of initial values or too few points");

  gsl_multifit_nlinear_fdf fdf;
  fdf.f = Residuals;
  fdf.df = nullptr;  // finite differences
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = p;
  fdf.params = &data;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  params.trs = gsl_multifit_nlinear_trs_lm;
  params.fdtype = GSL_MULTIFIT_NLINEAR_CTRDIFF;
  params.solver = gsl_multifit_nlinear_solver_qr;
  params.scale = gsl_multifit_nlinear_scale_more;

  gsl_error_handler_t* old = gsl_set_error_handler_off();
  gsl_multifit_nlinear_workspace* w =
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, p);
  gsl_vector* x0 = gsl_vector_alloc(p);
  for (std::size_t k = 0; k < p; ++k) gsl_vector_set(x0, k, initial[k]);
  gsl_multifit_nlinear_init(x0, &fdf, w);
  int info = 0;
  const int status = gsl_multifit_nlinear_driver(500, 1e-15, 1e-15, 0.0, nullptr, nullptr, &info, w);

  GslFitResult r;
  r.converged = status == GSL_SUCCESS;
  r.message = gsl_strerror(status);
  r.iterations = static_cast<int>(gsl_multifit_nlinear_niter(w));
  const gsl_vector* x = gsl_multifit_nlinear_position(w);
  for (std::size_t k = 0; k < p; ++k) r.parameters.push_back(gsl_vector_get(x, k));
  const gsl_vector* f = gsl_multifit_nlinear_residual(w);
  gsl_blas_ddot(f, f, &r.chi2);
  const gsl_matrix* J = gsl_multifit_nlinear_jac(w);
  gsl_matrix* C = gsl_matrix_alloc(p, p);
  gsl_multifit_nlinear_covar(J, 0.0, C);
  r.covariance.resize(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(p));
  const bool scale = options.covariance_scaling == CovarianceScaling::RESIDUAL ||
                     (options.covariance_scaling == CovarianceScaling::AUTO && !table.has_std());
  const double s2 = scale ? r.chi2 / static_cast<double>(n - p) : 1.0;
  for (std::size_t i = 0; i < p; ++i)
    for (std::size_t j = 0; j < p; ++j)
      r.covariance(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          gsl_matrix_get(C, i, j) * s2;
  gsl_matrix_free(C);
  gsl_vector_free(x0);
  gsl_multifit_nlinear_free(w);
  gsl_set_error_handler(old);
  return r;
}

}  // namespace grft::fit
