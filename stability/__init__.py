"""Analysis that needs no SDP solver: the network model, exact delay margins, switching
topologies, errors.

Public API
----------
Network model
    :class:`Network`, :class:`BalanceResult`, :func:`structural_balance`,
    :func:`apply_gauge`, :class:`LinearModel`, :func:`as_matrices`
Test teams (any size, every follower reached by a leader)
    :func:`ring_team`, :func:`line_team`, :func:`star_team`, :func:`grid_team`, :func:`random_team`,
    :func:`team_network`, :func:`team_edges`, :data:`TEAM_SHAPES`
Delay margins (the ground truth for every certified delay)
    :func:`exact_delay_margin`, :class:`DelayMarginResult`, :class:`DelayCrossing`,
    :func:`rightmost_roots`, :class:`RightmostRoots`, :func:`spectral_abscissa`
Switching topologies (kang2025)
    :class:`SwitchingTopologies`, :func:`load_topologies`, :data:`KANG2025_TOPOLOGIES`,
    :class:`XiMatrices`, :func:`xi_matrices`, :class:`XiConstants`, :func:`xi_constants`,
    :class:`BipartiteControlParameters`, :data:`KANG2025_PARAMETERS`,
    :class:`ConditionCheck`, :class:`ComparisonInequality`, :class:`Theorem1Result`,
    :func:`check_theorem1`
Settling-time bounds (every fixed-time lemma, with its comparison system)
    :class:`SettlingTime`, :class:`SwitchedSettlingTime`, :func:`fixed_time_bound`,
    :func:`symmetric_fixed_time_bound`, :func:`practical_fixed_time_bound`,
    :func:`switched_fixed_time_bound`, :func:`switched_fixed_time_curve`,
    :func:`kang2025_coefficients`, :func:`xiong2025_observer_rate`, :func:`xiong2025_observer_time`,
    :func:`xiong2025_disturbance_observer_time`, :func:`xiong2025_tracking_time`
xiong2025 conditions and bounds (Theorems 1-3)
    :data:`XIONG2025_NETWORK`, :func:`leader_gain_matrix`, :class:`Xiong2025Parameters`,
    :data:`XIONG2025_PARAMETERS`, :func:`xiong2025_parameters`, :class:`LeaderBounds`,
    :func:`ftdo_matrices`, :func:`check_xiong2025_conditions`, :func:`theorem1_observer_gains`,
    :class:`Xiong2025Bounds`, :func:`xiong2025_bounds`; the arm of §4 and its leader bounds:
    :mod:`stability.xiong2025_leader`
Deferred state constraints (wu2025 §3.1)
    :class:`ShiftingFunction`, :func:`iota_limit`, :func:`constraint_transform`, :func:`constraint_transform_gradient`,
    :func:`constraint_transform_bound_rate`, :func:`inverse_constraint_transform`; §4's graph (our
    choice for Figure 1): :data:`WU2025_NETWORK`, :data:`WU2025_FACTIONS`, :func:`check_wu2025_graph`,
    :func:`wu2025_sigma_min`; the setting as data (:mod:`stability.wu2025_parameters`,
    :mod:`stability.wu2025_problem`): :class:`SinusoidSum`, :class:`AttitudeModel`,
    :class:`StateBounds`, :class:`Wu2025Gains`, :class:`Wu2025Settling`, :func:`wu2025_settling_bound`, :func:`odd_fraction`,
    :class:`AttitudeProblem`, :data:`WU2025_PROBLEM` and §4's :data:`WU2025_MODEL`,
    :data:`WU2025_BOUNDS`, :data:`WU2025_LEADER`, :data:`WU2025_INITIAL_ANGLES`, :data:`WU2025_GAINS`
li2025's heterogeneous UAV–UGV problem as data (:mod:`stability.li2025_problem`)
    :class:`LiProblem`, :class:`LeaderMotion`, :class:`UavGains`, :class:`UgvGains`,
    :data:`LI2025_PROBLEM`, :data:`LI2025_STRAIGHT_LINE`; sums of sinusoids: :mod:`stability.sinusoids`
Exceptions
    see :mod:`stability.errors`
"""

from stability.balance import BalanceResult, apply_gauge, structural_balance
from stability.deferred_constraints import (
    ShiftingFunction,
    inverse_constraint_transform,
    iota_limit,
    constraint_transform,
    constraint_transform_bound_rate,
    constraint_transform_gradient,
)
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
from stability.teams import (
    TEAM_SHAPES,
    grid_team,
    line_team,
    random_team,
    ring_team,
    star_team,
    team_edges,
    team_network,
)
from stability.settling import (
    SettlingTime,
    SwitchedSettlingTime,
    fixed_time_bound,
    kang2025_coefficients,
    practical_fixed_time_bound,
    switched_fixed_time_bound,
    switched_fixed_time_curve,
    symmetric_fixed_time_bound,
    xiong2025_disturbance_observer_time,
    xiong2025_observer_rate,
    xiong2025_observer_time,
    xiong2025_tracking_time,
)
from stability.switching_topologies import (
    KANG2025_TOPOLOGIES,
    SwitchingTopologies,
    load_topologies,
)
from stability.wu2025_example import WU2025_FACTIONS, WU2025_NETWORK, check_wu2025_graph, wu2025_sigma_min
from stability.wu2025_parameters import (
    WU2025_BOUNDS,
    WU2025_GAINS,
    WU2025_INITIAL_ANGLES,
    WU2025_LEADER,
    WU2025_MODEL,
    AttitudeModel,
    SinusoidSum,
    StateBounds,
    Wu2025Gains,
    Wu2025Settling,
    odd_fraction,
    wu2025_settling_bound,
)
from stability.wu2025_problem import WU2025_PROBLEM, AttitudeProblem
from stability.li2025_problem import LI2025_PROBLEM, LI2025_STRAIGHT_LINE, LeaderMotion, LiProblem, UavGains, UgvGains
from stability.xiong2025_conditions import (
    Xiong2025Bounds,
    check_xiong2025_conditions,
    ftdo_matrices,
    theorem1_observer_gains,
    xiong2025_bounds,
)
from stability.xiong2025_example import (
    XIONG2025_NETWORK,
    XIONG2025_PARAMETERS,
    LeaderBounds,
    Xiong2025Parameters,
    leader_gain_lambda_min,
    leader_gain_matrix,
    xiong2025_parameters,
)

__all__ = [
    "apply_gauge",
    "WU2025_FACTIONS",
    "WU2025_NETWORK",
    "check_wu2025_graph",
    "wu2025_sigma_min",
    "WU2025_BOUNDS",
    "WU2025_GAINS",
    "WU2025_INITIAL_ANGLES",
    "WU2025_LEADER",
    "WU2025_MODEL",
    "WU2025_PROBLEM",
    "AttitudeModel",
    "AttitudeProblem",
    "SinusoidSum",
    "StateBounds",
    "Wu2025Gains",
    "Wu2025Settling",
    "wu2025_settling_bound",
    "LI2025_PROBLEM",
    "LI2025_STRAIGHT_LINE",
    "LeaderMotion",
    "LiProblem",
    "UavGains",
    "UgvGains",
    "odd_fraction",
    "ShiftingFunction",
    "inverse_constraint_transform",
    "iota_limit",
    "constraint_transform",
    "constraint_transform_bound_rate",
    "constraint_transform_gradient",
    "as_matrices",
    "BalanceResult",
    "BipartiteControlParameters",
    "CertificateError",
    "check_theorem1",
    "ComparisonInequality",
    "ConditionCheck",
    "DelayCrossing",
    "DelayMarginResult",
    "DigestMismatchError",
    "DimensionError",
    "exact_delay_margin",
    "fixed_time_bound",
    "GraphError",
    "InfeasibleError",
    "kang2025_coefficients",
    "KANG2025_PARAMETERS",
    "KANG2025_TOPOLOGIES",
    "LinearModel",
    "load_topologies",
    "MatrixValidationError",
    "Network",
    "TEAM_SHAPES",
    "grid_team",
    "line_team",
    "random_team",
    "ring_team",
    "star_team",
    "team_edges",
    "team_network",
    "practical_fixed_time_bound",
    "rightmost_roots",
    "RightmostRoots",
    "SettlingTime",
    "SolverError",
    "SpecError",
    "spectral_abscissa",
    "structural_balance",
    "switched_fixed_time_bound",
    "switched_fixed_time_curve",
    "SwitchedSettlingTime",
    "SwitchingTopologies",
    "symmetric_fixed_time_bound",
    "Theorem1Result",
    "ToolboxError",
    "xi_constants",
    "xi_matrices",
    "XiConstants",
    "XiMatrices",
    "xiong2025_disturbance_observer_time",
    "xiong2025_observer_rate",
    "xiong2025_observer_time",
    "xiong2025_tracking_time",
    "XIONG2025_NETWORK",
    "XIONG2025_PARAMETERS",
    "LeaderBounds",
    "Xiong2025Bounds",
    "Xiong2025Parameters",
    "check_xiong2025_conditions",
    "ftdo_matrices",
    "theorem1_observer_gains",
    "leader_gain_lambda_min",
    "leader_gain_matrix",
    "xiong2025_bounds",
    "xiong2025_parameters",
]
