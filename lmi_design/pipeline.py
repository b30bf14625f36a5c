"""One design from a config table to a certificate or a reason: the entry campaigns (and any caller) use.

Every registered design follows the same pattern (:mod:`lmi_design.registry`): a spec built from
the TOML table, ``design(spec, solver=...)`` that returns a verified certificate or raises
:class:`~stability.errors.InfeasibleError`. :func:`design_config` runs that pattern for any design
name and maps the outcome to a :class:`DesignOutcome`, so that a caller does not need to know which
designs solve LMIs and which check closed-form conditions.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from lmi_design.certificate import Certificate
from lmi_design.registry import get_design
from stability.errors import InfeasibleError, SpecError

__all__ = ["DesignOutcome", "spec_from_config", "design_config"]

#: The two outcomes of a design that ran; bad input and solver failures raise instead.
DESIGN_STATUSES = ("certified", "infeasible")


@dataclass(frozen=True)
class DesignOutcome:
    """What :func:`design_config` found.

    Attributes
    ----------
    design : str
        The registered design's name.
    status : str
        ``"certified"`` (``certificate`` holds the verified certificate) or ``"infeasible"``
        (``certificate`` is None and ``message`` says which condition or LMI failed).
    certificate : Certificate or None
    message : str
    """

    design: str
    status: str
    certificate: Certificate | None
    message: str

    def __post_init__(self) -> None:
        if self.status not in DESIGN_STATUSES:
            raise SpecError("status", f"expected one of {DESIGN_STATUSES}, got {self.status!r}")
        if (self.status == "certified") != (self.certificate is not None):
            raise SpecError("certificate", f"expected a certificate exactly when certified, got status "
                                           f"{self.status!r} with certificate {self.certificate is not None}")


def spec_from_config(name: str, config: Mapping[str, Any]) -> Any:
    """The spec of design ``name`` built from a parsed TOML table.

    Raises
    ------
    SpecError, GraphError, MatrixValidationError
        The design's own validation, naming the field and the value.

    Examples
    --------
    >>> import tomllib
    >>> from lmi_design.registry import example_text
    >>> spec = spec_from_config("delay-stability", tomllib.loads(example_text("delay-stability")))
    >>> type(spec).__name__
    'DelayStabilitySpec'
    """
    if not isinstance(config, Mapping):
        raise SpecError("config", f"expected a table (mapping), got {type(config).__name__}")
    return get_design(name).spec_type.from_dict(config)


def design_config(name: str, config: Mapping[str, Any], *, solver: str | None = None) -> DesignOutcome:
    """Run design ``name`` on ``config``: a verified certificate, or the reason there is none.

    Parameters
    ----------
    name : str
        A registered design (``design-gains list``).
    config : mapping
        The parsed TOML table, as ``design-gains NAME --config`` reads it.
    solver : str, optional
        The SDP solver for the LMI designs; must be None for the closed-form ones.

    Raises
    ------
    SpecError, GraphError, MatrixValidationError
        Bad input.
    SolverError
        The solver failed (not the same as infeasible).

    Examples
    --------
    >>> import tomllib
    >>> from lmi_design.registry import example_text
    >>> config = tomllib.loads(example_text("formation-uav-ugv"))
    >>> design_config("formation-uav-ugv", config).status
    'certified'
    >>> config["ugv"]["R_in"] = 7.0        # R_in >= R_out = 6 is bad input, not infeasibility
    >>> design_config("formation-uav-ugv", config)
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: ugv.R_in: expected R_in < R_out = 6, got 7
    """
    entry = get_design(name)
    spec = spec_from_config(name, config)
    try:
        certificate = entry.design(spec, solver=solver)
    except InfeasibleError as exc:
        return DesignOutcome(name, "infeasible", None, str(exc))
    return DesignOutcome(name, "certified", certificate, "certified")
