"""Synthesis layer: design specs, LMI conditions, solving, certificates, verification.

Public API
----------
Conditions and the LKF builder
    :class:`Variable`, :class:`Term`, :class:`MatrixCondition`, :class:`ConditionSet`,
    :func:`evaluate_exact`, :func:`evaluate_float`, :class:`DelaySystem`,
    :class:`NormBoundedUncertainty`, :class:`InputBound`, :class:`LKFChoice`,
    :func:`build_lkf_conditions`
Solving (the only place a solver is called)
    :func:`solve_conditions`, :class:`SolveResult`, :class:`SolveStatus`,
    :data:`SOLVERS`, :data:`DEFAULT_SOLVER`
Certificates and verification
    :class:`Certificate`, :func:`write_certificate`, :func:`read_certificate`,
    :func:`compute_digest`, :func:`verify`, :class:`VerificationReport`,
    :func:`prove_negative_definite`, :func:`prove_positive_definite`, :class:`Verdict`
Designs
    :func:`design_names`, :func:`get_design`
"""

import importlib
import sys
import types
from typing import TYPE_CHECKING, Any

# The names load on first use (PEP 562): ``design-gains`` (lmi_design._launch) must be able to
# answer a Ctrl-C during the second it takes to import NumPy, SciPy and CVXPY, which it can only
# do once it runs, so importing the package itself costs nothing.
_SOURCES = {
    "lmi_design.certificate": ("Certificate", "compute_digest", "read_certificate", "write_certificate"),
    "lmi_design.conditions": ("ConditionSet", "MatrixCondition", "Term", "Variable", "evaluate_exact",
                              "evaluate_float"),
    "lmi_design.definiteness": ("DefinitenessProof", "Verdict", "prove_negative_definite", "prove_positive_definite"),
    "lmi_design.lkf": ("DelaySystem", "InputBound", "LKFChoice", "NormBoundedUncertainty", "build_lkf_conditions"),
    "lmi_design.registry": ("design_names", "get_design"),
    "lmi_design.solve": ("DEFAULT_SOLVER", "SOLVERS", "SolveResult", "SolveStatus", "solve_conditions"),
    "lmi_design.verify": ("VerificationReport", "verify"),
}
_MODULE_OF = {name: module for module, names in _SOURCES.items() for name in names}

if TYPE_CHECKING:  # pragma: no cover - for type checkers and readers
    from lmi_design.certificate import Certificate, compute_digest, read_certificate, write_certificate
    from lmi_design.conditions import ConditionSet, MatrixCondition, Term, Variable, evaluate_exact, evaluate_float
    from lmi_design.definiteness import DefinitenessProof, Verdict, prove_negative_definite, prove_positive_definite
    from lmi_design.lkf import DelaySystem, InputBound, LKFChoice, NormBoundedUncertainty, build_lkf_conditions
    from lmi_design.registry import design_names, get_design
    from lmi_design.solve import DEFAULT_SOLVER, SOLVERS, SolveResult, SolveStatus, solve_conditions
    from lmi_design.verify import VerificationReport, verify


def __getattr__(name: str) -> Any:
    module = _MODULE_OF.get(name)
    if module is None:
        raise AttributeError(f"module 'lmi_design' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_MODULE_OF))


class _Package(types.ModuleType):
    """The package's module type: a submodule named like one of its functions does not hide it.

    Loading ``lmi_design.verify`` binds the submodule as the package's attribute ``verify``; the
    eager imports used to rebind the function over it, and this keeps that meaning under lazy loading.
    """

    def __setattr__(self, name: str, value: Any) -> None:
        if name in _MODULE_OF and isinstance(value, types.ModuleType):
            return
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package


__version__ = "0.1.0"

__all__ = [
    "Certificate",
    "ConditionSet",
    "DEFAULT_SOLVER",
    "DefinitenessProof",
    "DelaySystem",
    "InputBound",
    "LKFChoice",
    "MatrixCondition",
    "NormBoundedUncertainty",
    "SOLVERS",
    "SolveResult",
    "SolveStatus",
    "Term",
    "Variable",
    "Verdict",
    "VerificationReport",
    "build_lkf_conditions",
    "compute_digest",
    "design_names",
    "evaluate_exact",
    "evaluate_float",
    "get_design",
    "prove_negative_definite",
    "prove_positive_definite",
    "read_certificate",
    "solve_conditions",
    "verify",
    "write_certificate",
]
