"""dembreak: the UFRJ/Tavares particle-breakage model (das Chagas 2019) for Python.

The functions are the C++ library's, vectorised over numpy arrays with broadcasting (the loops
are C++). Units are SI (m, kg, J, J/kg); t10 and t_n are percent. Every function taking a
``material`` takes a :class:`Material` or a dict of the material-file schema.

Areas: materials (:class:`Material`), fracture energy (:func:`e50`, :func:`sigma`, :func:`cdf`,
:func:`quantile`, :func:`sample`), damage (:func:`damage`), the energy split
(:func:`split_factor`, :func:`effective_energy`), t10 (:func:`t10`, :func:`e50b`), appearance
(:func:`t_n`, :func:`passing`), families (:func:`family_set`, :func:`family_table`), the host
model (:class:`BreakageModel`), the virtual drop-weight and repeated-impact tests
(:mod:`dembreak.virtual_tests`) and calibration from laboratory data (:mod:`dembreak.calibrate`).

Errors: :class:`InvalidParameter` (a ``ValueError``) names the parameter, its value and the valid
range; :class:`ParseError` (a ``ValueError``) names the file or dict key.
"""

from ._core import (  # noqa: F401
    BreakageModel,
    ConvergenceError,
    InvalidParameter,
    Material,
    ParseError,
    __version__,
    cdf,
    damage,
    damaged_fracture_energy,
    derive_uid,
    e50,
    e50b,
    e_max,
    effective_energy,
    family_set,
    family_table,
    passing,
    quantile,
    sample,
    sample_from_uniform,
    sigma,
    split_factor,
    stiffness,
    t10,
    t_n,
    truncated_cdf,
    uniform,
)

#: The sizes n of the t_n that :func:`t_n` returns, in its last axis.
T_N = (2, 4, 25, 50, 75)

__all__ = [
    "BreakageModel", "ConvergenceError", "InvalidParameter", "Material", "ParseError", "T_N",
    "cdf", "damage", "damaged_fracture_energy", "derive_uid", "e50", "e50b", "e_max",
    "effective_energy", "family_set", "family_table", "passing", "quantile", "sample",
    "sample_from_uniform", "sigma", "split_factor", "stiffness", "t10", "t_n", "truncated_cdf",
    "uniform",
]
