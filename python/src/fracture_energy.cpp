// Fracture energy (SPEC §2, eqs. II.1, II.2, II.4, III.1) and the counter-based random streams,
// vectorised over numpy arrays (broadcasting; the loops are C++).
#include <pybind11/numpy.h>

#include <dembreak/fracture_energy.hpp>
#include <dembreak/material.hpp>
#include <dembreak/random.hpp>

#include <cstdint>

#include "common.hpp"

namespace dembreak::python {

namespace {
fracture_energy::at_size at(const material& m, double d) {
  return fracture_energy::lognormal(m.fracture_energy).at(d);
}
} // namespace

void bind_fracture_energy(py::module_& m) {
  m.def("e50", py::vectorize([](const material* x, double d) { return at(*x, d).e50; }),
        py::arg("material").none(false), py::arg("size"),
        "Median specific fracture energy E50(d) = E∞·[1 + (d0/d)^φ] (J/kg), eq. II.2; size in m.");
  m.def("sigma", py::vectorize([](const material* x, double d) { return at(*x, d).sigma; }),
        py::arg("material").none(false), py::arg("size"),
        "Lognormal spread σ(d) = σ∞·[1 + (d*/d)^θ] (or σ∞), eq. II.4.");
  m.def("e_max", py::vectorize([](const material* x, double d) { return at(*x, d).e_max; }),
        py::arg("material").none(false), py::arg("size"),
        "Upper truncation truncation·E50(d) (J/kg), III.1.");
  m.def("cdf", py::vectorize([](const material* x, double e_spec, double d) {
          return at(*x, d).cdf(e_spec);
        }),
        py::arg("material").none(false), py::arg("e_spec"), py::arg("size"),
        "Untruncated lognormal CDF F(E; d), eq. II.1 (E in J/kg).");
  m.def("truncated_cdf", py::vectorize([](const material* x, double e_spec, double d) {
          const auto a = at(*x, d);
          return e_spec >= a.e_max ? 1.0 : a.cdf(e_spec) / a.f_max;
        }),
        py::arg("material").none(false), py::arg("e_spec"), py::arg("size"),
        "CDF of the truncated distribution the samples follow: F(E)/F(e_max), 1 above e_max.");
  m.def("quantile", py::vectorize([](const material* x, double p, double d) {
          return fracture_energy::lognormal(x->fracture_energy).quantile(p, d);
        }),
        py::arg("material").none(false), py::arg("p"), py::arg("size"),
        "Untruncated quantile F⁻¹(p) = E50·exp(√2σ·erf⁻¹(2p − 1)) (J/kg), 0 < p < 1.");
  m.def("sample_from_uniform", py::vectorize([](const material* x, double d, double u) {
          require(u > 0.0 && u < 1.0, "u", u, "in (0, 1)");
          return at(*x, d).sample(u);
        }),
        py::arg("material").none(false), py::arg("size"), py::arg("u"),
        "Truncated sample F⁻¹(u·F(e_max)) (J/kg) from uniforms u in (0, 1) (SPEC §2).");
  m.def("uniform", py::vectorize([](std::uint64_t seed, std::uint64_t uid, std::uint64_t counter) {
          return random::stream(seed, uid, counter).uniform();
        }),
        py::arg("seed"), py::arg("uid"), py::arg("counter") = 0,
        "The first uniform in (0, 1) of the Philox stream (seed, uid, counter) (random.hpp).");
  m.def(
      "sample",
      py::vectorize([](const material* x, double d, std::uint64_t seed, std::uint64_t uid,
                       std::uint64_t counter) {
        return at(*x, d).sample(random::stream(seed, uid, counter).uniform());
      }),
      py::arg("material").none(false), py::arg("size"), py::arg("seed"), py::arg("uid"),
      py::arg("counter") = 0,
      "Truncated Ef samples (J/kg) from the streams (seed, uid, counter): the same numbers as C++ "
      "(breakage_model gives particle uid its Ef from (seed, uid, 0); dembreak-calc sample gives "
      "sample i from (seed, i, 0)).");
  m.def("derive_uid", py::vectorize([](std::uint64_t parent, std::uint64_t index) {
          return random::derive_uid(parent, index);
        }),
        py::arg("parent"), py::arg("index"),
        "The uid of fragment `index` of a parent (random.hpp).");
}

} // namespace dembreak::python
