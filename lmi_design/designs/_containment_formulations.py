"""The two conditions a ``containment-delay`` certificate can rest on, behind one interface.

``full`` is the team's LKF condition of docs/derivations/containment_delay.md (C6), an LMI of
10·M·n rows in the coordinates (e, φ̃); ``scaled`` is the agent-sized condition of
docs/derivations/containment_scaled.md (S4) in the coordinates (e_k, φ_k), resting on the graph facts
of :class:`~lmi_design.containment_scaled.GraphFacts`. The design (``containment_delay``) asks a
:class:`Formulation` for its conditions, its Lyapunov matrices and its gain step, and never branches on
the name.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, Protocol

import numpy as np

from lmi_design.conditions import ConditionSet, MatrixCondition, Term
from lmi_design.containment import ContainmentPlant, closed_loop
from lmi_design.containment_scaled import GraphFacts, agent_gain_factors, agent_system
from lmi_design.containment_synthesis import gain_step_conditions, schur_gain_step
from lmi_design.lkf import BlockStructure, LKFChoice, _Layout, build_lkf_conditions, lyapunov_matrix, lyapunov_terms

__all__ = ["AUTO_FULL_STATES", "FORMULATIONS", "Formulation", "FullFormulation", "ScaledFormulation",
           "formulation_for", "graph_weights", "resolve_formulation", "structure_for"]

#: What ``design.formulation`` may say; ``auto`` is resolved when the spec is read.
FORMULATIONS = ("full", "scaled", "auto")

#: ``auto`` picks ``full`` while the team's closed loop has at most this many states (2·M·n): the
#: paper's example (M = 8, n = 2) and smaller, where the full LMI takes seconds; ``scaled`` above.
AUTO_FULL_STATES = 32


def resolve_formulation(formulation: str, followers: int, states: int) -> str:
    """``full`` or ``scaled`` for a config's ``design.formulation`` (``auto`` decided by 2·M·n, the team's size)."""
    if formulation != "auto":
        return formulation
    return "full" if 2 * followers * states <= AUTO_FULL_STATES else "scaled"


def graph_weights(L11: np.ndarray) -> tuple[float, ...]:
    """Weights ``q_k = η_k/ξ_k`` (``ξ = L11⁻¹1``, ``η = L11⁻ᵀ1``), for which ``QL11 + L11ᵀQ ≻ 0``."""
    ones = np.ones(L11.shape[0])
    xi, eta = np.linalg.solve(L11, ones), np.linalg.solve(L11.T, ones)
    q = eta / xi
    return tuple(float(v) for v in q / q.max())


def structure_for(plant: ContainmentPlant, lyapunov: str) -> BlockStructure | None:
    """The :class:`BlockStructure` of a Lyapunov form of the full condition (``None`` for ``"full"``)."""
    M, n = plant.M, plant.n
    if lyapunov == "full":
        return None
    weights = graph_weights(plant.network.L11)
    if lyapunov == "paper":
        return BlockStructure(((M, n, "P1"), (M, n, "P1")), aligned=(("P1", plant.B),), weights=(weights, weights))
    return BlockStructure(((M, n, "e"), (M, n, "obs")), weights=(weights, weights))


class Formulation(Protocol):
    """What the design needs of a condition: its LKF conditions, Lyapunov matrices and gain step."""

    name: str

    @property
    def size(self) -> int:
        """Rows of P (the team's 2·M·n, or one agent's 2n)."""

    @property
    def coordinates(self) -> str:
        """The β the guarantee is about, in words."""

    def lkf_conditions(self, G1: Any, G2: Any) -> ConditionSet:
        """The LKF conditions for fixed gains (step A, and what verify proves)."""

    def extra_conditions(self) -> tuple[MatrixCondition, ...]:
        """Conditions on the problem the LKF conditions rest on (none, or the graph facts)."""

    def lyapunov(self, values: Mapping[str, np.ndarray], name: str) -> np.ndarray:
        """``P``, ``S_i`` or ``R_i`` of a solution, as the matrix of this formulation's β."""

    def lyapunov_terms(self, name: str, *, scale: object = 1) -> list[Term]:
        """The terms of that matrix in a condition (``P − ρI``, ``cI − P − Σ h S``)."""

    def gain_step(self, values: Mapping[str, np.ndarray]) -> ConditionSet:
        """Step B of the alternating synthesis at a step-A solution."""

    def decision_extras(self) -> dict[str, float]:
        """Numbers the conditions use besides the LKF variables and gains (stored under ``decision``)."""


def _choice(decay: float) -> LKFChoice:
    return LKFChoice("jensen", decay=decay)


@dataclass(frozen=True)
class FullFormulation:
    """The team's condition (C6) with the Lyapunov structure ``lyapunov`` and the multiplier ``multiplier``."""

    plant: ContainmentPlant
    decay: float
    lyapunov_form: str
    multiplier: str
    name: str = "full"

    @property
    def size(self) -> int:
        return 2 * self.plant.M * self.plant.n

    @property
    def coordinates(self) -> str:
        return "β = (e, φ̃)"

    @property
    def _structure(self) -> BlockStructure | None:
        return structure_for(self.plant, self.lyapunov_form)

    def lkf_conditions(self, G1: Any, G2: Any) -> ConditionSet:
        system = closed_loop(self.plant, G1, G2, multiplier=self.multiplier)
        return build_lkf_conditions(system, _choice(self.decay), structure=self._structure)

    def extra_conditions(self) -> tuple[MatrixCondition, ...]:
        return ()

    def lyapunov(self, values: Mapping[str, np.ndarray], name: str) -> np.ndarray:
        return lyapunov_matrix(dict(values), name, self.size, structure=self._structure)

    def lyapunov_terms(self, name: str, *, scale: object = 1) -> list[Term]:
        return lyapunov_terms(name, self.size, structure=self._structure, scale=scale)

    def gain_step(self, values: Mapping[str, np.ndarray]) -> ConditionSet:
        return gain_step_conditions(self.plant, dict(values), choice=_choice(self.decay), structure=self._structure,
                                    multiplier=self.multiplier)

    def decision_extras(self) -> dict[str, float]:
        return {}


@dataclass(frozen=True)
class ScaledFormulation:
    """The agent-sized condition (S4) resting on ``facts`` (docs/derivations/containment_scaled.md)."""

    plant: ContainmentPlant
    decay: float
    facts: GraphFacts
    name: str = "scaled"

    @property
    def size(self) -> int:
        return 2 * self.plant.n

    @property
    def coordinates(self) -> str:
        return "β = (e, φ), β_k = (e_k, φ_k) agent by agent"

    def lkf_conditions(self, G1: Any, G2: Any) -> ConditionSet:
        return build_lkf_conditions(agent_system(self.plant, G1, G2, self.facts), _choice(self.decay))

    def extra_conditions(self) -> tuple[MatrixCondition, ...]:
        return self.facts.conditions(self.plant.network)

    def lyapunov(self, values: Mapping[str, np.ndarray], name: str) -> np.ndarray:
        return lyapunov_matrix(dict(values), name, self.size)

    def lyapunov_terms(self, name: str, *, scale: object = 1) -> list[Term]:
        return lyapunov_terms(name, self.size, scale=scale)

    def gain_step(self, values: Mapping[str, np.ndarray]) -> ConditionSet:
        plant = self.plant
        zero = agent_system(plant, np.zeros((plant.m, plant.n)), np.zeros((plant.n, plant.q)), self.facts)
        factors = agent_gain_factors(plant, self.facts, _Layout(zero, 0))
        return schur_gain_step(zero, factors, dict(values), choice=_choice(self.decay), structure=None,
                               shapes={"G1": (plant.m, plant.n), "G2": (plant.n, plant.q)})

    def decision_extras(self) -> dict[str, float]:
        return self.facts.to_decision()


def formulation_for(plant: ContainmentPlant, options: Any, decision: Mapping[str, Any] | None = None) -> Formulation:
    """The formulation of resolved ``options.formulation``; a scaled one reads its graph facts from
    ``decision`` when given (a certificate's stated facts, to be proved) and derives them otherwise."""
    if options.formulation == "full":
        return FullFormulation(plant, options.decay, options.lyapunov, options.multiplier)
    facts = GraphFacts.from_decision(decision) if decision is not None else GraphFacts.for_network(plant.network)
    return ScaledFormulation(plant, options.decay, facts)

