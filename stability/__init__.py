"""Analysis that needs no SDP solver: the network model, exact delay margins, switching
topologies, errors.

Public API
----------
Network model
    :class:`Network`, :class:`BalanceResult`, :func:`structural_balance`,
    :func:`apply_gauge`, :class:`LinearModel`, :func:`as_matrices`
Delay margins (the ground truth for every certified delay)
    :func:`exact_delay_margin`, :class:`DelayMarginResult`, :class:`DelayCrossing`,
    :func:`rightmost_roots`, :class:`RightmostRoots`, :func:`spectral_abscissa`
Switching topologies (kang2025)
    :class:`SwitchingTopologies`, :func:`load_topologies`, :data:`KANG2025_TOPOLOGIES`,
    :class:`XiMatrices`, :func:`xi_matrices`, :class:`XiConstants`, :func:`xi_constants`,
    :class:`BipartiteControlParameters`, :data:`KANG2025_PARAMETERS`,
    :class:`ConditionCheck`, :class:`ComparisonInequality`, :class:`Theorem1Result`,
    :func:`check_theorem1`
Exceptions
    see :mod:`stability.errors`
"""

from stability.balance import BalanceResult, apply_gauge, structural_balance
from stability.delay_margin import (
    DelayCrossing,
    DelayMarginResult,
    RightmostRoots,
    exact_delay_margin,
    rightmost_roots,
    spectral_abscissa,
)
from stability.errors import (
    CertificateError,
    DigestMismatchError,
    DimensionError,
    GraphError,
    InfeasibleError,
    MatrixValidationError,
    SolverError,
    SpecError,
    ToolboxError,
)
from stability.kang2025_theorem import (
    KANG2025_PARAMETERS,
    BipartiteControlParameters,
    ComparisonInequality,
    ConditionCheck,
    Theorem1Result,
    check_theorem1,
)
from stability.kang2025_xi import XiConstants, XiMatrices, xi_constants, xi_matrices
from stability.models import LinearModel, as_matrices
from stability.network import Network
from stability.switching_topologies import (
    KANG2025_TOPOLOGIES,
    SwitchingTopologies,
    load_topologies,
)

__all__ = [
    "BalanceResult",
    "BipartiteControlParameters",
    "CertificateError",
    "ComparisonInequality",
    "ConditionCheck",
    "DelayCrossing",
    "DelayMarginResult",
    "DigestMismatchError",
    "DimensionError",
    "GraphError",
    "InfeasibleError",
    "KANG2025_PARAMETERS",
    "KANG2025_TOPOLOGIES",
    "LinearModel",
    "MatrixValidationError",
    "Network",
    "RightmostRoots",
    "SolverError",
    "SpecError",
    "SwitchingTopologies",
    "Theorem1Result",
    "ToolboxError",
    "XiConstants",
    "XiMatrices",
    "apply_gauge",
    "as_matrices",
    "check_theorem1",
    "exact_delay_margin",
    "load_topologies",
    "rightmost_roots",
    "spectral_abscissa",
    "structural_balance",
    "xi_constants",
    "xi_matrices",
]
