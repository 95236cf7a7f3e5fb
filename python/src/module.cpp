// The extension module dembreak._core: errors as Python exceptions, then each area's bindings.
#include <pybind11/pybind11.h>

#include <dembreak/errors.hpp>
#include <dembreak/version.hpp>

#include "common.hpp"

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  m.doc() = "dembreak: the UFRJ/Tavares particle-breakage model (C++ core, vectorised)";
  // Registered before the bindings so that every function raises them.
  py::register_exception<dembreak::invalid_parameter>(m, "InvalidParameter", PyExc_ValueError);
  py::register_exception<dembreak::parse_error>(m, "ParseError", PyExc_ValueError);
  py::register_exception<dembreak::convergence_error>(m, "ConvergenceError", PyExc_RuntimeError);
  m.attr("__version__") = dembreak::version_string;
  dembreak::python::bind_materials(m);
  dembreak::python::bind_fracture_energy(m);
  dembreak::python::bind_role_functions(m);
  dembreak::python::bind_families(m);
  dembreak::python::bind_breakage_model(m);
}
