// Chapter IV's plate laws from Python: Li et al. 2013's generic α over NumPy
// arrays of angles.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "grft/core/error.hpp"
#include "grft/lift/li2013.hpp"

namespace grft::py {

namespace pyb = pybind11;
using Array = pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast>;

void BindLift(pyb::module_& m) {
  m.def(
      "_li2013_alpha",
      [](const Array& beta, const Array& gamma) {
        if (beta.size() != gamma.size()) throw Error("beta_rad and gamma_rad must have the same length");
        Array ax(beta.size()), az(beta.size());
        const double* b = beta.data();
        const double* g = gamma.data();
        double* x = ax.mutable_data();
        double* z = az.mutable_data();
        {
          pyb::gil_scoped_release release;
          for (pyb::ssize_t i = 0; i < beta.size(); ++i) {
            const auto a = lift::Li2013Generic(b[i], g[i]);
            x[i] = a.alpha_x;
            z[i] = a.alpha_z;
          }
        }
        return pyb::make_tuple(ax, az);
      },
      pyb::arg("beta_rad"), pyb::arg("gamma_rad"));
}

void BindAll(pyb::module_& m) {
  BindLift(m);
  BindRft(m);
  BindDem(m);
}

}  // namespace grft::py
