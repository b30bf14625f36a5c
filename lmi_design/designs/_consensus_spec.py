"""The spec of the ``consensus-asde`` design: scenario, arm, parameters, graph, simulation setup.

:class:`ConsensusAsdeSpec` is what a config (TOML) or a certificate's ``problem`` becomes
(docs/configs.md, ``consensus-asde``).  The optional ``[simulation]`` table
(:class:`ConsensusSimulation`) says how ``design-gains simulate`` runs the closed loop; it is not
part of the guarantee.  :func:`parameters_to_dict` / :func:`parameters_from_dict` are the JSON form of
:class:`~stability.xiong2025_example.Xiong2025Parameters` shared by ``problem.parameters`` and the
certificate's ``gains``.

The arm's constants and its leader's bounds are :mod:`stability.xiong2025_leader`; the closed loop
built from a spec is :func:`sims.xiong2025_certificate.setting_from_spec` (the design layer does not
depend on the simulation layer).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, Mapping

import numpy as np

from lmi_design.designs._common import EIGENVALUE_PAD, check_keys, lambda_min_floor, prefixed
from stability._checks import finite_number, grid_steps, real_array
from stability.errors import DimensionError, GraphError, SpecError
from stability.limits import check_size
from stability.network import Network, agent_label
from stability.xiong2025_conditions import theorem1_observer_gains
from stability.xiong2025_leader import ArmParameters, leader_bounds
from stability.xiong2025_example import (
    XIONG2025_NETWORK,
    LeaderBounds,
    Xiong2025Parameters,
    leader_gain_lambda_min,
    leader_gain_matrix,
    xiong2025_parameters,
)


__all__ = ["ConsensusAsdeSpec", "ConsensusSimulation", "OBSERVER_GAINS", "parameters_to_dict",
           "parameters_from_dict", "gains_from_parameters", "parameters_from_gains", "stated_lambda_min"]

#: ``theorem1``: raise ``c_n``, ``γ_k`` to ``margin`` × Theorem 1's minimum; ``as-given``: keep them.
OBSERVER_GAINS = ("theorem1", "as-given")
_TOP_KEYS = {"scenario", "initial", "observer_gains", "margin", "arm", "parameters", "graph", "simulation"}
_PARAMETER_KEYS = tuple(f.name for f in dataclasses.fields(Xiong2025Parameters))
_ARM_KEYS = ("N", "B", "D", "M", "H", "Km")
_SIMULATION_KEYS = ("t_end", "dt", "dt_observer", "scales", "x_initial", "xhat_initial")
_PAPER_FOLLOWERS = 5
_ORDER = 3  # the arm's state channels: angle, speed, current


def _table(value: Any, name: str, shape: tuple[int | None, ...], what: str) -> np.ndarray:
    # strict (stability._checks.real_array): no bool or string coerced, the entry named
    return real_array(value, name, shape, why=f" {what}")


def _tuples(array: np.ndarray) -> tuple:
    return tuple(_tuples(row) for row in array) if array.ndim > 1 else tuple(float(v) for v in array)


def _lists(value: Any) -> Any:
    return [_lists(v) for v in value] if isinstance(value, tuple) else value


def stated_lambda_min(network: Network) -> float:
    """``λmin(L + B)`` as the certificate states it (``bounds.lambda_min``): a lower bound, the same float
    on every platform — the float64 ``eigvalsh`` value less ``1e-9·λmax(L + B)``, rounded down to six
    significant digits (:func:`~lmi_design.designs._common.lambda_min_floor`).

    The design rule divides by it (``γ_k = margin·need_k/λ``), so the gains are IEEE arithmetic of
    stated numbers, and a last bit that another LAPACK computes differently changes none of them.

    Raises
    ------
    SpecError
        ``graph``: the bound is not positive (``λmin`` below its float64 error, ``1e-9·λmax``).

    Examples
    --------
    >>> stated_lambda_min(XIONG2025_NETWORK)
    0.133801
    """
    eigenvalues = np.linalg.eigvalsh(leader_gain_matrix(network))
    floor = lambda_min_floor(eigenvalues)
    if not floor > 0:
        raise SpecError("graph", f"expected λmin(L + B) resolved by float64, got λmin = {eigenvalues[0]:.3g} within "
                                 f"its error bound {EIGENVALUE_PAD:g}·λmax = {EIGENVALUE_PAD * eigenvalues[-1]:.3g} "
                                 "of 0 (no positive lower bound to divide the observer gains by)")
    return floor


# ---------------------------------------------------------------------------
# Parameters as JSON
# ---------------------------------------------------------------------------

def parameters_to_dict(params: Xiong2025Parameters) -> dict:
    """Every field of ``params`` as plain JSON (tuples as lists).

    Examples
    --------
    >>> d = parameters_to_dict(xiong2025_parameters(1))
    >>> d["K"][0], d["l"], d["c_n"]
    ([1.1, 0.8, 0.1], 4, 10.0)
    """
    return {name: _lists(getattr(params, name)) for name in _PARAMETER_KEYS}


def parameters_from_dict(table: Any, where: str, *, base: Xiong2025Parameters | None = None,
                         order: int | None = None) -> Xiong2025Parameters:
    """:class:`Xiong2025Parameters` from a table (``base`` supplies what is missing); errors name ``where.field``.

    ``order`` requires that many state channels (``len(alpha)``).

    Examples
    --------
    >>> parameters_from_dict({"rho": 0.7}, "parameters", base=xiong2025_parameters(1)).rho
    0.7
    >>> parameters_from_dict({"rho": 1.2}, "parameters", base=xiong2025_parameters(1))
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: parameters.rho: expected a finite number in (0, 1), got 1.2
    """
    check_keys(table, set(_PARAMETER_KEYS), where)
    values = {} if base is None else parameters_to_dict(base)
    values.update(table)
    missing = [k for k in _PARAMETER_KEYS if k not in values]
    if missing:
        raise SpecError(f"{where}.{missing[0]}", "missing")
    alpha = values["alpha"]
    if order is not None and isinstance(alpha, (list, tuple)) and len(alpha) != order:
        raise DimensionError(f"{where}.alpha", f"expected {order} entries (n = {order}, the arm's state channels), "
                                               f"got {len(alpha)}")
    try:
        return Xiong2025Parameters(**values)
    except SpecError as exc:  # DimensionError included: the class is kept
        raise prefixed(exc, where) from None


def gains_from_parameters(params: Xiong2025Parameters) -> dict:
    """The certificate's ``gains``: every field of ``params`` (:func:`parameters_to_dict`) and
    ``"compensation": "asde"``."""
    return {**parameters_to_dict(params), "compensation": "asde"}


def parameters_from_gains(gains: Any) -> Xiong2025Parameters:
    """The :class:`Xiong2025Parameters` a certificate's ``gains`` state (every field required).

    Raises
    ------
    SpecError
        Naming the field (``gains.rho`` …); ``gains.compensation`` other than ``"asde"``.

    Examples
    --------
    >>> p = xiong2025_parameters(2)
    >>> parameters_from_gains(gains_from_parameters(p)) == p
    True
    >>> parameters_from_gains({**gains_from_parameters(p), "compensation": "acdn"})
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: gains.compensation: expected "asde" (Theorem 3 covers ASDE, not ACDN), got 'acdn'
    """
    check_keys(gains, set(_PARAMETER_KEYS) | {"compensation"}, "gains")
    if gains.get("compensation") != "asde":
        raise SpecError("gains.compensation", f"expected \"asde\" (Theorem 3 covers ASDE, not ACDN), "
                                              f"got {gains.get('compensation')!r}")
    return parameters_from_dict({k: v for k, v in gains.items() if k != "compensation"}, "gains")


# ---------------------------------------------------------------------------
# The simulation table (not part of the guarantee)
# ---------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class ConsensusSimulation:
    """How ``design-gains simulate`` runs a ``consensus-asde`` certificate (not part of the guarantee).

    Every field is optional; what is left out takes the scenario's default.  With ``N ≠ 5``
    followers ``scales``, ``x_initial`` and ``xhat_initial`` are required (§4's are for five).

    Parameters
    ----------
    t_end, dt, dt_observer : float, optional
        Horizon, step of the followers' stage and of the DFTO stage [s] (``> 0``; ``dt`` an even
        multiple of ``dt_observer`` when both are given).
    scales : sequence of float, length N, optional
        ``s_i`` of the followers (default 0.1 … 0.5).
    x_initial, xhat_initial : N rows of 3 floats, optional
        Initial follower states and DFTO estimates (default §4's (a)/(b)).

    Examples
    --------
    >>> ConsensusSimulation.from_dict({"t_end": 6.0}, n_followers=5).to_dict()
    {'t_end': 6.0}
    >>> ConsensusSimulation.from_dict({"scales": [0.1]}, n_followers=5)
    Traceback (most recent call last):
    ...
    stability.errors.DimensionError: simulation.scales: expected 5 numbers (one per follower), got 1
    """

    t_end: float | None = None
    dt: float | None = None
    dt_observer: float | None = None
    scales: tuple[float, ...] | None = None
    x_initial: tuple[tuple[float, ...], ...] | None = None
    xhat_initial: tuple[tuple[float, ...], ...] | None = None

    @classmethod
    def from_dict(cls, table: Any, *, n_followers: int) -> "ConsensusSimulation":
        """Validate a ``[simulation]`` table for ``n_followers`` followers (errors name the field)."""
        check_keys(table, set(_SIMULATION_KEYS), "simulation")
        values: dict[str, Any] = {}
        for key in ("t_end", "dt", "dt_observer"):
            if key in table:
                values[key] = finite_number(table[key], f"simulation.{key}", low=0.0)
        for key in ("dt", "dt_observer"):
            if key in values and "t_end" in values:
                if values[key] > values["t_end"]:
                    raise SpecError(f"simulation.{key}", f"expected a step ≤ t_end = {values['t_end']:g}, got "
                                                         f"{values[key]:g}")
                grid_steps(values["t_end"], values[key], "simulation.t_end", f"steps (t_end/{key})")
        if "dt" in values and "dt_observer" in values:
            ratio = values["dt"] / (2.0 * values["dt_observer"])
            if ratio < 0.5 or abs(ratio - round(ratio)) > 1e-6 * ratio:
                raise SpecError("simulation.dt_observer", f"expected dt = {values['dt']:g} to be an even multiple "
                                                          f"of dt_observer, got dt/dt_observer = {2 * ratio:g}")
        if "scales" in table:
            values["scales"] = _tuples(_table(table["scales"], "simulation.scales", (n_followers,),
                                              "(one per follower)"))
        for key in ("x_initial", "xhat_initial"):
            if key in table:
                values[key] = _tuples(_table(table[key], f"simulation.{key}", (n_followers, _ORDER),
                                             "(one row of x_1, x_2, x_3 per follower)"))
        if n_followers != _PAPER_FOLLOWERS:
            for key in ("scales", "x_initial", "xhat_initial"):
                if key not in values:
                    raise SpecError(f"simulation.{key}", f"missing: §4's defaults are for 5 followers, the graph "
                                                         f"has {n_followers}")
        return cls(**values)

    def to_dict(self) -> dict:
        """The ``[simulation]`` table (only the fields that were given)."""
        return {key: _lists(getattr(self, key)) for key in _SIMULATION_KEYS if getattr(self, key) is not None}


# ---------------------------------------------------------------------------
# The graph
# ---------------------------------------------------------------------------

def _graph(table: Any) -> tuple[np.ndarray, np.ndarray, Network]:
    check_keys(table, {"adjacency", "pinning"}, "graph")
    paper = XIONG2025_NETWORK.adjacency
    if "adjacency" in table:
        raw = table["adjacency"]
        if isinstance(raw, (list, tuple)) and not raw:
            raise DimensionError("graph.adjacency", "expected N×N with N ≥ 1 followers, got an empty table")
        if isinstance(raw, (list, tuple)):  # before anything N×N is read or built
            check_size(len(raw) + 1, "max_agents", "graph.adjacency", "agents (followers + the leader)")
        a = _table(raw, "graph.adjacency", (None, None), "(N×N, N the number of followers)")
        if a.shape[0] != a.shape[1]:
            raise DimensionError("graph.adjacency", f"expected N×N (N the number of followers), got {a.shape[0]}×{a.shape[1]}")
    else:
        a = np.array(paper[:_PAPER_FOLLOWERS, :_PAPER_FOLLOWERS])
    n = a.shape[0]
    if "pinning" in table:
        b = _table(table["pinning"], "graph.pinning", (n,), f"(one weight per follower, N = {n})")
    elif n == _PAPER_FOLLOWERS:
        b = np.array(paper[:_PAPER_FOLLOWERS, _PAPER_FOLLOWERS])
    else:
        raise SpecError("graph.pinning", f"missing: the paper's pinning is for 5 followers, the adjacency has {n}")
    for name, array in (("graph.adjacency", a), ("graph.pinning", b)):
        bad = np.argwhere(array < 0)
        if bad.size:
            where = bad[0]
            entry = f"a[{where[0] + 1}][{where[1] + 1}]" if array.ndim == 2 else f"b[{where[0] + 1}]"
            raise SpecError(name, f"expected nonnegative weights (xiong2025's graph is cooperative), got "
                                  f"{entry} = {array[tuple(where)]}")
    loops = np.flatnonzero(np.diag(a))
    if loops.size:
        i = loops[0]
        raise SpecError("graph.adjacency",
                        f"expected a zero diagonal (no self-loops), got a[{i + 1}][{i + 1}] = {a[i, i]}")
    asym = np.argwhere(a != a.T)
    if asym.size:
        i, j = asym[0]
        raise SpecError("graph.adjacency", f"expected a symmetric adjacency (Theorem 1 uses the symmetric L + B), "
                                           f"got a[{i + 1}][{j + 1}] = {a[i, j]} but a[{j + 1}][{i + 1}] = {a[j, i]} "
                                           f"({agent_label(i, n)} and {agent_label(j, n)})")
    full = np.zeros((n + 1, n + 1))
    full[:n, :n], full[:n, n] = a, b
    try:
        network = Network(full, n_followers=n, n_leaders=1)
    except SpecError as exc:  # a weight or degree past WEIGHT_LIMIT, named a[i][j] in the message
        raise prefixed(exc, "graph") from None
    try:
        leader_gain_matrix(network)  # names a follower the leader does not reach
    except GraphError as exc:
        raise GraphError(f"graph: {exc}") from None
    return a, b, network


# ---------------------------------------------------------------------------
# The spec
# ---------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class ConsensusAsdeSpec:
    """Spec of the ``consensus-asde`` design (xiong2025: DFTO, FTDO and ASDE backstepping, §4's arm).

    Config (docs/configs.md): ``scenario`` (1: ``x_01d = 2 sin 2.25t``; 2: a step of 1.3 at 3.5 s
    through ``1/(0.1s + 1)``), ``initial`` (``"a"``/``"b"``), ``observer_gains`` (``"theorem1"``,
    default, or ``"as-given"``), ``margin`` (``≥ 1``, default 1.1) and the optional tables
    ``[arm]`` (:class:`stability.xiong2025_leader.ArmParameters`), ``[parameters]`` (fields of
    :class:`~stability.xiong2025_example.Xiong2025Parameters`, over
    :func:`~stability.xiong2025_example.xiong2025_parameters` of the scenario), ``[graph]``
    (``adjacency`` N×N, ``pinning`` N; default Fig. 1) and ``[simulation]``
    (:class:`ConsensusSimulation`).

    Attributes
    ----------
    parameters : Xiong2025Parameters
        The given parameters (the paper's, with the overrides); the design may raise ``c_n`` and ``γ_k``
        (:meth:`designed_parameters`).
    adjacency, pinning : tuple
        The follower graph and the weights with which each follower hears the leader.
    network : Network
        ``N`` followers and the leader (agent ``N + 1``), built as
        :data:`~stability.xiong2025_example.XIONG2025_NETWORK` is.

    Examples
    --------
    >>> spec = ConsensusAsdeSpec.from_dict({"scenario": 2, "initial": "b"})
    >>> spec.parameters.c_n, spec.observer_gains, spec.margin, round(spec.lambda_min, 6)
    (50.0, 'theorem1', 1.1, 0.133802)
    >>> ConsensusAsdeSpec.from_dict({"parameters": {"varrho": 0.9}})
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: parameters.varrho: expected a finite number > 1, got 0.9
    >>> ConsensusAsdeSpec.from_dict({"graph": {"adjacency": [[0, 1], [1, 0]], "pinning": [1, 0]},
    ...                              "simulation": {"scales": [0.1, 0.2]}})
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: simulation.x_initial: missing: §4's defaults are for 5 followers, the graph has 2
    """

    scenario: int
    initial: str
    observer_gains: str
    margin: float
    arm: ArmParameters
    parameters: Xiong2025Parameters
    adjacency: tuple[tuple[float, ...], ...]
    pinning: tuple[float, ...]
    network: Network = field(repr=False)
    simulation: ConsensusSimulation = field(default_factory=ConsensusSimulation)

    @classmethod
    def from_dict(cls, config: Mapping[str, Any]) -> "ConsensusAsdeSpec":
        """Build from a config mapping (a TOML file's tables); errors name the field.

        Raises
        ------
        SpecError
            Unknown key, value out of range (``parameters.rho``, ``margin`` …), an asymmetric or
            negative ``graph.adjacency``, a missing ``simulation.x_initial`` when ``N ≠ 5``.
        DimensionError
            Wrong lengths or shapes (``parameters.K``, ``graph.adjacency``, ``graph.pinning`` …).
        GraphError
            A follower the leader does not reach (named, 1-based).
        """
        check_keys(config, _TOP_KEYS, "")
        scenario = config.get("scenario", 1)
        if isinstance(scenario, bool) or scenario not in (1, 2):
            raise SpecError("scenario", f"expected 1 or 2, got {scenario!r}")
        initial = config.get("initial", "a")
        if initial not in ("a", "b"):
            raise SpecError("initial", f"expected \"a\" or \"b\", got {initial!r}")
        observer_gains = config.get("observer_gains", "theorem1")
        if observer_gains not in OBSERVER_GAINS:
            raise SpecError("observer_gains", f"expected one of {', '.join(OBSERVER_GAINS)}, got {observer_gains!r}")
        margin = finite_number(config.get("margin", 1.1), "margin")
        if margin < 1.0:
            raise SpecError("margin", f"expected a finite number >= 1 (× Theorem 1's minimum), got {margin!r}")
        arm_table = config.get("arm", {})
        check_keys(arm_table, set(_ARM_KEYS), "arm")
        try:
            arm = ArmParameters(**arm_table)
        except SpecError as exc:
            raise prefixed(exc, "arm") from None
        parameters = parameters_from_dict(config.get("parameters", {}), "parameters",
                                          base=xiong2025_parameters(int(scenario)), order=_ORDER)
        a, b, network = _graph(config.get("graph", {}))
        simulation = ConsensusSimulation.from_dict(config.get("simulation", {}), n_followers=a.shape[0])
        return cls(int(scenario), initial, observer_gains, margin, arm, parameters, _tuples(a), _tuples(b), network,
                   simulation)

    def to_dict(self) -> dict:
        """The certificate's ``problem``: every field in full (the graph and all parameters, never a
        default), the ``simulation`` table when one was given."""
        out = {"scenario": self.scenario, "initial": self.initial, "observer_gains": self.observer_gains,
               "margin": self.margin, "arm": {k: getattr(self.arm, k) for k in _ARM_KEYS},
               "parameters": parameters_to_dict(self.parameters),
               "graph": {"adjacency": _lists(self.adjacency), "pinning": _lists(self.pinning)}}
        simulation = self.simulation.to_dict()
        if simulation:
            out["simulation"] = simulation
        return out

    @property
    def n_followers(self) -> int:
        """``N``."""
        return len(self.pinning)

    @property
    def lambda_min(self) -> float:
        """``λmin(L + B)`` of the graph (float64)."""
        return leader_gain_lambda_min(self.network)

    @property
    def is_paper_graph(self) -> bool:
        """Whether the graph is Fig. 1 (then the paper's claims apply)."""
        return self.network == XIONG2025_NETWORK

    @property
    def g_bar(self) -> tuple[float, float]:
        """``ḡ_1, ḡ_2 = 1, 1/D`` of Theorem 3's σ (the arm's constant ``g``)."""
        return 1.0, 1.0 / self.arm.D

    def leader_bounds(self) -> LeaderBounds:
        """Theorem 1's leader bounds for the arm on the scenario's reference
        (:func:`stability.xiong2025_leader.leader_bounds`)."""
        return leader_bounds(self.arm, self.scenario)

    def designed_parameters(self, leader: LeaderBounds | None = None) -> Xiong2025Parameters:
        """The parameters the certificate states: ``theorem1`` raises ``c_n``, ``γ_k`` to ``margin`` ×
        Theorem 1's minimum where needed (:func:`~stability.xiong2025_conditions.theorem1_observer_gains`);
        ``as-given`` keeps :attr:`parameters`.

        Theorem 1's minimum is taken with the stated ``λmin(L + B)`` (:func:`stated_lambda_min`, rounded
        down), so each raised ``γ_k = margin·need_k/λ`` is rounded *up*, the safe side of
        ``γ_k λmin(L + B) ≥ need_k``, and every platform computes the same float (``need_k`` and
        ``c_n = margin·ḡ_0n ū_0`` are IEEE arithmetic of the arm's constants, no LAPACK or libm)."""
        if self.observer_gains == "as-given":
            return self.parameters
        return theorem1_observer_gains(self.network, self.parameters, leader=leader or self.leader_bounds(),
                                       margin=self.margin, lambda_min=stated_lambda_min(self.network))
