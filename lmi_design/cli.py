"""``design-gains``: a thin command line over the public API.

Exit codes: 0 success / verified; 1 infeasible / not verified; 2 bad input
(one line on stderr naming the field and the value, and for a size limit the
flag that lifts it); 3 an internal error (one line; ``--debug`` shows the
traceback); 130 interrupted (Ctrl-C).  ``--json`` puts a machine-readable
result on stdout.

Nothing is trusted before it is bounded: every config, topology and campaign
file is read through :func:`stability.limits.read_text` and
:func:`stability.limits.parse_toml`, and every command that reads input takes
the limit flags (``--max-file-size``, ``--max-agents``, ...; see
:data:`stability.limits.FLAGS`) and runs under them.  ``--out`` is checked
before any work starts, and files and folders are only ever written whole
(:func:`stability.files.atomic_write`, :func:`stability.files.atomic_folder`).

Examples
--------
>>> main(["list"])  # doctest: +ELLIPSIS
delay-stability         LKF stability certificate ...
attitude-selftriggered  fixed-time bipartite attitude consensus...
0
>>> main(["delay-stability", "--out", "/proc/never.json"])  # the message is on stderr
2
"""

from __future__ import annotations

import argparse
import importlib
import inspect
import json
import math
import os
import sys
import tempfile
from pathlib import Path
from typing import Any, Callable, Sequence

from lmi_design.certificate import read_certificate, write_certificate
from lmi_design.registry import design_names, example_text, get_design
from lmi_design.solve import SOLVERS
from lmi_design.verify import verify
from stability.errors import (
    CertificateError,
    DigestMismatchError,
    GraphError,
    InfeasibleError,
    MatrixValidationError,
    SolverError,
    SpecError,
    UntrustedCertificateError,
)
from stability.files import atomic_folder
from stability.limits import DEFAULT_LIMITS, FLAGS, Limits, parse_toml, read_text, using

__all__ = ["main", "build_parser"]

EXIT_OK, EXIT_NOT_CERTIFIED, EXIT_BAD_INPUT, EXIT_INTERNAL, EXIT_INTERRUPTED = 0, 1, 2, 3, 130

#: What each limit flag bounds, for ``--help`` (the defaults come from :data:`stability.limits.DEFAULT_LIMITS`).
_LIMIT_HELP = {
    "max_file_bytes": ("BYTES", "largest config, campaign, topology or certificate file read"),
    "max_agents": ("N", "most agents (followers + leaders) of a network"),
    "max_states": ("N", "largest state dimension of a system matrix"),
    "max_rows": ("N", "longest list anywhere in an input (matrix rows, edges, grid values)"),
    "max_topologies": ("N", "most topologies of a switching network"),
    "max_points": ("N", "most points of a campaign (grid x draws)"),
    "max_depth": ("N", "deepest nesting of lists and tables"),
    "max_digits": ("N", "most decimal digits of an integer"),
    "max_magnitude": ("X", "largest absolute value of a number"),
    "max_spread": ("N", "widest binary exponent spread of the numbers an exact verification gets"),
    "max_exact_work": ("UNITS", "work budget of one exact rational proof (a verification shares 4)"),
}

#: The limits that bound how much memory a command can ask for, named when it ran out anyway.
_SIZE_FLAGS = ", ".join(FLAGS[name] for name in ("max_agents", "max_states", "max_rows", "max_topologies",
                                                  "max_points", "max_file_bytes"))


class _BadInput(Exception):
    """Raised inside the CLI for input errors; becomes exit code 2."""


def _limit_value(name: str) -> Callable[[str], int | float]:
    """The argparse ``type`` of the flag of limit ``name``: :class:`Limits` itself judges the value."""
    def parse(text: str) -> int | float:
        try:
            value: int | float = float(text) if name == "max_magnitude" else int(text)
        except ValueError:
            kind = "a finite number >= 1" if name == "max_magnitude" else "an integer >= 1"
            raise argparse.ArgumentTypeError(f"expected {kind}, got {text!r}") from None
        try:
            Limits(**{name: value})
        except SpecError as exc:
            raise argparse.ArgumentTypeError(exc.message) from None
        return value

    return parse


def _shown(value: int | float) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


def _add_limit_flags(parser: argparse.ArgumentParser) -> None:
    """Give ``parser`` (a subcommand that reads input) the limit flags, after its own arguments."""
    group = parser.add_argument_group(
        "input limits", "bounds checked while an input is read, before any heavy work; past one, exit 2 "
                        "naming the flag that lifts it")
    for name, flag in FLAGS.items():
        metavar, what = _LIMIT_HELP[name]
        group.add_argument(flag, dest=name, type=_limit_value(name), default=None, metavar=metavar,
                           help=f"{what} (default: {_shown(getattr(DEFAULT_LIMITS, name))})")


def _limit_changes(args: argparse.Namespace) -> dict[str, int | float]:
    """The limits the command line changed (the flags given), as keywords of :func:`stability.limits.using`.

    Examples
    --------
    >>> _limit_changes(build_parser().parse_args(["verify", "c.json", "--max-agents", "500"]))
    {'max_agents': 500}
    """
    return {name: getattr(args, name) for name in FLAGS if getattr(args, name, None) is not None}


def build_parser() -> argparse.ArgumentParser:
    """The argument parser (exposed for documentation and tests)."""
    parser = argparse.ArgumentParser(
        prog="design-gains",
        description="Design and certify controllers of networked multi-agent systems.",
    )
    parser.add_argument("--debug", action="store_true",
                        help="let an unexpected error end in its Python traceback (for a bug report)")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    commands.add_parser("list", help="list the registered designs")
    example = commands.add_parser("example", help="print the embedded TOML example of a design")
    example.add_argument("name", choices=design_names(), metavar="NAME")
    check = commands.add_parser("verify", help="re-verify a certificate from its problem and decision data")
    check.add_argument("certificate", metavar="CERT.json")
    check.add_argument("--json", action="store_true", help="machine-readable report on stdout")
    _add_limit_flags(check)
    simulate = commands.add_parser("simulate", help="simulate the closed loop of a certificate")
    simulate.add_argument("certificate", metavar="CERT.json")
    simulate.add_argument("--out", default=None, metavar="DIR", help="output folder (default: <cert>-run/)")
    simulate.add_argument("--t-end", type=float, default=None, metavar="T",
                          help="horizon in seconds (default: the design's; bipartite-switching: 3 dwell intervals)")
    simulate.add_argument("--json", action="store_true")
    _add_limit_flags(simulate)
    sweep = commands.add_parser("sweep", help="run a campaign (grid and/or Monte Carlo draws) on Dask")
    sweep.add_argument("campaign", metavar="CAMPAIGN.toml")
    sweep.add_argument("--out", default=None, metavar="DIR", help="output folder (default: ./<campaign name>-results/)")
    sweep.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help="an existing Dask scheduler, e.g. tcp://host:8786 (default: a local cluster)")
    sweep.add_argument("--workers", type=int, default=None, metavar="N",
                       help="worker processes of the local cluster (default: the machine's cores)")
    sweep.add_argument("--resume", action="store_true", help="continue DIR's table, skipping the points done")
    sweep.add_argument("--limit", type=int, default=None, metavar="N", help="run only the first N points")
    sweep.add_argument("--batch", type=int, default=None, metavar="K",
                       help="points per task (default: the campaign's batch); draws of one task are "
                            "integrated together where the scenario can")
    sweep.add_argument("--format", choices=("csv", "parquet"), default="csv",
                       help="parquet also writes DIR/results.parquet (needs pyarrow)")
    sweep.add_argument("--no-plots", action="store_true", help="skip the plots")
    sweep.add_argument("--quiet", action="store_true", help="no progress bar on stderr")
    sweep.add_argument("--json", action="store_true", help="machine-readable summary on stdout")
    _add_limit_flags(sweep)
    for name in design_names():
        entry = get_design(name)
        sub = commands.add_parser(name, help=entry.summary)
        sub.add_argument("--config", metavar="FILE", help="TOML config (default: the embedded example)")
        sub.add_argument("--out", metavar="CERT.json", help="certificate path (a folder with --compare)")
        sub.add_argument("--json", action="store_true", help="machine-readable result on stdout")
        sub.add_argument("--solver", choices=SOLVERS, help="override the config's solver")
        sub.add_argument("--quiet", action="store_true", help="no progress on stderr")
        if entry.examples:
            sub.add_argument("--example", choices=tuple(entry.examples),
                             help="embedded example to use instead of --config (default: the first)")
        if name == "delay-stability":
            sub.add_argument("--max-delay", action="store_true", help="search the largest certifiable delay")
            sub.add_argument("--compare", action="store_true",
                             help="with --max-delay: each inequality (Jensen, Wirtinger, Bessel-Legendre 2, 3)")
        if name == "containment-delay":
            sub.add_argument("--max-delay", action="store_true",
                             help="largest tau2 (tau1 fixed) the designed gains tolerate, with a delay-sweep table")
        if name == "bipartite-switching":
            sub.add_argument("--topologies", metavar="FILE",
                             help="TOML: followers, leaders, [[topology]] edges (default: the config's)")
            sub.add_argument("--dwell-time", type=float, metavar="T", help="dwell time T_c [s] (default: the config's)")
            sub.add_argument("--plot-dwell", metavar="DIR", help="write DIR/dwell_time.png (T_f vs T_c, several chi)")
        _add_limit_flags(sub)
    # Also after the command, where a user adds it on reading "run with --debug"; SUPPRESS keeps a
    # subcommand's default from overwriting a --debug given before the command.
    for sub in commands.choices.values():
        sub.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS)
    return parser


def _read_toml(path: str, flag: str) -> dict:
    """The TOML file ``path`` given with ``flag``, read and parsed within the limits in force.

    The limits come before the parser sees the text: a file past ``--max-file-size`` is refused after
    reading one byte more than the limit, bytes that are not UTF-8 are named with their offset, and
    deep nesting, long integers and huge floats are refused naming the field (rather than a
    RecursionError or an OverflowError deep in a design).
    """
    return parse_toml(read_text(path, what=flag), what=f"{flag} {path!r}")


def _load_config(name: str, path: str | None, example: str | None = None) -> dict:
    if path is not None and example is not None:
        raise _BadInput("--config and --example: give one of them, not both")
    if path is None:
        return parse_toml(example_text(name, example), what="embedded example")
    return _read_toml(path, "--config")


def _probe_writable(flag: str, path: Path, folder: Path) -> None:
    """Refuse ``path`` unless a file can be created in ``folder``.

    Creating (and removing) a hidden file is the only test that holds everywhere: ``os.access``
    says yes to root on a read-only mount, and ``/proc`` refuses new files whatever the mode bits say.
    """
    try:
        handle, name = tempfile.mkstemp(prefix=".design-gains-check.", dir=folder)
    except OSError as exc:
        raise _BadInput(f"{flag} {path}: cannot create files in {folder} ({exc.strerror or exc})") from None
    try:
        os.close(handle)
    finally:
        os.unlink(name)


def _given_path(flag: str, given: str | None, default: str) -> Path:
    if given is not None and not given.strip():
        # Path("") is "." (the working folder): refused as such it would read "--out .: is a directory".
        raise _BadInput(f"{flag}: expected a path, got {given!r}")
    return Path(given if given is not None else default)


def _out_file(flag: str, given: str | None, default: str) -> Path:
    """The certificate path of ``flag`` (``default`` when not given), checked before any work.

    A directory, a special file (a rename would replace it), a missing or unwritable folder: exit 2
    at once, instead of a traceback after a design that may have run for minutes.
    """
    path = _given_path(flag, given, default)
    try:
        if path.is_dir():
            raise _BadInput(f"{flag} {path}: is a directory (expected the path of a file)")
        if path.exists() and not path.is_file():
            raise _BadInput(f"{flag} {path}: is not a regular file (writing would replace it)")
        folder = path.parent
        if not folder.is_dir():
            shown = "is not a folder" if folder.exists() else "does not exist"
            raise _BadInput(f"{flag} {path}: the folder {folder} {shown}")
    except (OSError, ValueError) as exc:  # a name too long, a NUL byte, a loop of symlinks
        raise _BadInput(f"{flag} {given!r}: not a usable path ({exc})") from None
    _probe_writable(flag, path, folder)
    return path


def _out_folder(flag: str, given: str | None, default: str) -> Path:
    """The output folder of ``flag`` (``default`` when not given), checked before any work.

    An existing folder must accept new files; a new one needs an existing, writable parent.
    """
    path = _given_path(flag, given, default)
    try:
        if path.exists():
            if not path.is_dir():
                raise _BadInput(f"{flag} {path}: is not a folder (expected a folder to write into)")
            where = path
        else:
            where = path.parent
            if not where.is_dir():
                shown = "is not a folder" if where.exists() else "does not exist"
                raise _BadInput(f"{flag} {path}: the folder {where} {shown}")
    except (OSError, ValueError) as exc:
        raise _BadInput(f"{flag} {given!r}: not a usable path ({exc})") from None
    _probe_writable(flag, path, where)
    return path


def _emit(args: argparse.Namespace, payload: dict, text: str) -> None:
    if getattr(args, "json", False):
        print(json.dumps(payload, indent=2, sort_keys=True, allow_nan=False))
    else:
        print(text)


def _progress(args: argparse.Namespace):
    if args.quiet or args.json:
        return None
    return lambda message: print(f"  … {message}", file=sys.stderr, flush=True)


def _report_outcome(args: argparse.Namespace, outcome: Any, out: Path) -> int:
    """Write the certificate of a closed-form design's outcome (if certified) and report it."""
    path = None
    if outcome.certificate is not None:
        path = write_certificate(outcome.certificate, out)
    _emit(args, outcome.payload(path), outcome.text(path))
    if path is None:
        print(f"design-gains: not certified: {outcome.analysis.message()}", file=sys.stderr)
        return EXIT_NOT_CERTIFIED
    return EXIT_OK


def _run_bipartite_switching(args: argparse.Namespace, out: Path) -> int:
    module = importlib.import_module("lmi_design.designs.bipartite_switching")
    if args.solver is not None:
        raise _BadInput("--solver: bipartite-switching solves nothing (exact closed-form conditions)")
    plot_dir = None if args.plot_dwell is None else _out_folder("--plot-dwell", args.plot_dwell, args.plot_dwell)
    config = _load_config(args.command, args.config)
    if args.topologies is not None:
        # Parsed here, within the limits, in place of spec_from_config's own (unbounded) parse of the text.
        config = {**config, "topologies": _read_toml(args.topologies, "--topologies")}
    spec = module.spec_from_config(config, dwell_time=args.dwell_time)
    return _report_outcome(args, module.run(spec, plot_dir=plot_dir), out)


def _run_consensus_asde(args: argparse.Namespace, out: Path) -> int:
    module = importlib.import_module("lmi_design.designs.consensus_asde")
    if args.solver is not None:
        raise _BadInput("--solver: consensus-asde solves nothing (closed-form conditions)")
    spec = module.ConsensusAsdeSpec.from_dict(_load_config(args.command, args.config, args.example))
    return _report_outcome(args, module.run(spec), out)


def _run_attitude_selftriggered(args: argparse.Namespace, out: Path) -> int:
    module = importlib.import_module("lmi_design.designs.attitude_selftriggered")
    if args.solver is not None:
        raise _BadInput("--solver: attitude-selftriggered solves nothing (closed-form conditions)")
    spec = module.AttitudeSelftriggeredSpec.from_dict(_load_config(args.command, args.config))
    return _report_outcome(args, module.run(spec), out)


def _run_formation_uav_ugv(args: argparse.Namespace, out: Path) -> int:
    module = importlib.import_module("lmi_design.designs.formation_uav_ugv")
    if args.solver is not None:
        raise _BadInput("--solver: formation-uav-ugv solves nothing (closed-form conditions)")
    spec = module.FormationUavUgvSpec.from_dict(_load_config(args.command, args.config, args.example))
    return _report_outcome(args, module.run(spec), out)


_CLOSED_FORM = {
    "bipartite-switching": _run_bipartite_switching,
    "consensus-asde": _run_consensus_asde,
    "attitude-selftriggered": _run_attitude_selftriggered,
    "formation-uav-ugv": _run_formation_uav_ugv,
}


def _run_design(args: argparse.Namespace) -> int:
    entry = get_design(args.command)
    compare = args.command == "delay-stability" and args.compare
    if compare:
        out = _out_folder("--out", args.out, "delay-stability-compare")
    else:
        out = _out_file("--out", args.out, f"{args.command}.cert.json")
    if args.command in _CLOSED_FORM:
        return _CLOSED_FORM[args.command](args, out)
    spec = entry.spec_type.from_dict(_load_config(args.command, args.config, getattr(args, "example", None)))
    if args.command == "delay-stability" and (args.max_delay or args.compare):
        return _run_max_delay(args, spec, out)
    if args.command == "containment-delay":
        if args.max_delay:
            return _run_containment_max_delay(args, spec, out)
        certificate = entry.design(spec, solver=args.solver, progress=_progress(args))
    else:
        certificate = entry.design(spec, solver=args.solver)
    write_certificate(certificate, out)
    gains = "".join(f"\n  {name} = {json.dumps(value)}" for name, value in certificate.gains.items())
    _emit(args, {"design": args.command, "status": "certified", "certificate": str(out),
                 "digest": certificate.digest, "gains": certificate.gains, "bounds": certificate.bounds},
          f"certified: {out}{gains}\n  bounds: {json.dumps(certificate.bounds)}\n  digest: {certificate.digest}")
    return EXIT_OK


def _run_containment_max_delay(args: argparse.Namespace, spec: Any, out: Path) -> int:
    module = importlib.import_module("lmi_design.designs.containment_delay")
    outcome = module.max_delay(spec, solver=args.solver, progress=_progress(args))
    path = None
    if outcome.certificate is not None:
        path = write_certificate(outcome.certificate, out)
    header = f"{'tau2':>10}  {'verdict':<10}{'margin':>12}"
    lines = [f"tau1 = {spec.plant.tau1}; gains designed at tau2 = {spec.plant.tau2}", header, "-" * len(header)]
    for tau2, certified, margin in outcome.table:
        lines.append(f"{tau2:>10.5f}  {'certified' if certified else 'refused':<10}"
                     f"{(f'{margin:.3g}' if margin is not None else '-'):>12}")
    shown = f"{outcome.max_delay:.5f}" if outcome.max_delay is not None else "none"
    lines.append(f"largest verified tau2: {shown} (first refused: {outcome.lowest_refused}); certificate: {path or '-'}")
    payload = {"max_delay": outcome.max_delay, "lowest_refused": outcome.lowest_refused,
               "certificate": str(path) if path else None,
               "table": [{"tau2": t, "certified": c, "margin": m} for t, c, m in outcome.table]}
    _emit(args, payload, "\n".join(lines))
    return EXIT_OK if outcome.max_delay is not None else EXIT_NOT_CERTIFIED


def _slug(label: str) -> str:
    return label.lower().replace(" ", "-").replace("=", "")


def _run_max_delay(args: argparse.Namespace, spec: Any, out: Path) -> int:
    module = importlib.import_module("lmi_design.designs.delay_stability")
    if args.compare:
        results = module.compare(spec, solver=args.solver, progress=_progress(args))
    else:
        results = (module.max_delay(spec, solver=args.solver, progress=_progress(args)),)
    exact = results[0].exact_delay_margin
    certified = [result for result in results if result.certificate is not None]
    paths = {result.lkf.label: (out / f"{_slug(result.lkf.label)}.json") if args.compare else out
             for result in certified}
    if args.compare and certified:
        # One folder of several certificates: built beside --out and renamed at the end, so that an
        # interrupted or failed write never leaves a folder holding only some of them.
        with atomic_folder(out) as building:
            for result in certified:
                write_certificate(result.certificate, building / paths[result.lkf.label].name)
    elif certified:
        write_certificate(certified[0].certificate, out)
    rows = [(result.lkf.label, result.max_delay, paths.get(result.lkf.label)) for result in results]
    header = f"{'inequality':<22}{'certified h':>13}{'exact margin':>14}{'ratio':>8}  certificate"
    exact_shown = f"{exact:.5f}" if exact is not None else "n/a"
    lines = [header, "-" * len(header)]
    for label, value, path in rows:
        shown = f"{value:.4f}" if value is not None else "none"
        ratio = f"{value / exact:.4f}" if value is not None and exact not in (None, float("inf")) else "-"
        lines.append(f"{label:<22}{shown:>13}{exact_shown:>14}{ratio:>8}  {path or '-'}")
    written = {label: str(path) for label, path in paths.items()}
    if args.compare:
        payload = {"max_delay": {label: value for label, value, _ in rows}, "exact_delay_margin": exact,
                   "certificates": written}
    else:
        payload = {"max_delay": rows[0][1], "exact_delay_margin": exact, "inequality": rows[0][0],
                   "certificate": written.get(rows[0][0])}
    _emit(args, payload, "\n".join(lines))
    return EXIT_OK if all(value is not None for _, value, _ in rows) else EXIT_NOT_CERTIFIED


def _run_verify(args: argparse.Namespace) -> int:
    try:
        certificate = read_certificate(args.certificate)
    except UntrustedCertificateError as exc:
        # JSON, but no certificate a design wrote (a repeated key, a key the closed schema does not know,
        # a digest that does not match): an answer about the certificate, not a read error. digest_ok is
        # None when the digest was never reached.
        _emit(args, {"verdict": "REFUTED", "message": str(exc),
                     "digest_ok": False if isinstance(exc, DigestMismatchError) else None},
              f"REFUTED: {exc}")
        return EXIT_NOT_CERTIFIED
    report = verify(certificate)
    lines = [f"{report.verdict.value}: {report.message}"]
    for condition in report.conditions:
        lines.append(f"  {condition.name:<23} {condition.verdict.value:<14}{condition.tier:<25}{condition.message}")
    for claim in report.claims:
        lines.append(f"  {claim['name']:<23} {'holds' if claim['holds'] else 'DOES NOT HOLD'}: "
                     f"stored {claim['stored']}, recomputed {claim['recomputed']}")
    _emit(args, report.to_dict(), "\n".join(lines))
    return EXIT_OK if report.verified else EXIT_NOT_CERTIFIED


def _moved(path: Path, building: Path, out: Path) -> Path:
    """Where ``path``, written inside the folder being built, is once that folder became ``out``."""
    try:
        return out / Path(path).relative_to(building)
    except ValueError:
        return Path(path)


def _run_simulate(args: argparse.Namespace) -> int:
    if args.t_end is not None and not (math.isfinite(args.t_end) and args.t_end > 0):
        raise _BadInput(f"--t-end: expected a finite number > 0, got {args.t_end!r}")
    out = _out_folder("--out", args.out, f"{Path(args.certificate).with_suffix('')}-run")
    certificate = read_certificate(args.certificate)
    entry = get_design(certificate.design)
    if entry.scenario is None:
        raise _BadInput(f"design {certificate.design!r} has no simulation scenario")
    scenario = importlib.import_module(entry.scenario)
    report = verify(certificate)
    if not report.verified:
        print(f"design-gains: warning: simulating a certificate that is {report.verdict.value}: {report.message}",
              file=sys.stderr)
    options: dict = {"progress": True} if "progress" in inspect.signature(scenario.simulate_certificate).parameters else {}
    if args.t_end is not None:
        options["t_end"] = args.t_end
    # A run record is several files (trajectories, metrics, figures): built whole, then renamed.
    with atomic_folder(out) as building:
        result = scenario.simulate_certificate(certificate, out_dir=building, **options)
    metrics = dict(result.metrics)
    files = [str(_moved(p, building, out)) for p in result.paths]
    # A scenario may give a readable summary; the full metrics are in metrics.json (and in --json).
    body = scenario.summary(metrics) if hasattr(scenario, "summary") else json.dumps(metrics, indent=2, sort_keys=True)
    _emit(args, {"out": str(out), "files": files, "metrics": metrics, "certificate_verdict": report.verdict.value},
          f"simulated {certificate.design} (certificate {report.verdict.value}) → {out}\n" + body)
    return EXIT_OK


def _run_sweep(args: argparse.Namespace) -> int:
    from lmi_design.campaign import CampaignSpec, ProgressBar, run_campaign
    from lmi_design.campaign.report import plot_campaign, summarise

    source = Path(args.campaign)
    out = _out_folder("--out", args.out, f"{source.stem}-results")
    # Read within the limits here; CampaignSpec.from_dict validates what was read.
    spec = CampaignSpec.from_dict(_read_toml(args.campaign, "CAMPAIGN.toml"), folder=source.parent)
    bar = None if args.quiet or args.json else ProgressBar()
    note = None if bar is None else (lambda text: print(f"  … {text}", file=sys.stderr, flush=True))
    run = run_campaign(spec, out, scheduler=args.scheduler, workers=args.workers, resume=args.resume,
                       limit=args.limit, fmt=args.format, batch=args.batch, progress=bar, note=note)
    from lmi_design.campaign.store import ResultStore

    rows = ResultStore.read_rows(run.folder)
    plots = [] if args.no_plots else plot_campaign(spec, rows, run.folder / "plots")
    text = summarise(spec, rows, wall_s=run.wall_s, ran=run.ran, scheduler=run.scheduler, workers=run.workers)
    text += f"\n  table: {run.table}" + "".join(f"\n  plot: {p}" for p in plots)
    payload = {"campaign": spec.name, "design": spec.design, "table": str(run.table), "total": run.total,
               "skipped": run.skipped, "ran": run.ran, "counts": run.counts, "checks": run.checks,
               "wall_s": run.wall_s, "scheduler": run.scheduler, "workers": run.workers,
               "plots": [str(p) for p in plots]}
    _emit(args, payload, text)
    if run.violations:
        print(f"design-gains: FINDING: a stated bound was violated in {run.violations} rows (see the summary)",
              file=sys.stderr)
        return EXIT_NOT_CERTIFIED
    return EXIT_OK


def _list() -> int:
    """One design a line: the name column as wide as the longest name, two spaces, the summary."""
    names = design_names()
    width = max(map(len, names)) + 2
    for name in names:
        print(f"{name:<{width}}{get_design(name).summary}")
    return EXIT_OK


def _one_line(text: str, limit: int = 400) -> str:
    """``text`` on one line, cut at ``limit`` characters (the whole of it is what ``--debug`` is for)."""
    flat = " ".join(str(text).split())
    return flat if len(flat) <= limit else flat[: limit - 1] + "…"


def _say(message: str) -> None:
    try:
        print(f"design-gains: {message}", file=sys.stderr, flush=True)
    except (OSError, ValueError):  # stderr itself is gone: the exit code is all that is left
        pass


def _interrupted(error: BaseException) -> bool:
    """Whether ``error`` came out of a Ctrl-C.

    A SIGINT that lands while C code runs can surface as another exception holding the
    KeyboardInterrupt as its context (measured: ``SystemError: <function Fraction.numerator> returned a
    result with an exception set`` in the middle of exact arithmetic), which is still an interruption.
    """
    seen: set[int] = set()
    while error is not None and id(error) not in seen:
        if isinstance(error, KeyboardInterrupt):
            return True
        seen.add(id(error))
        error = error.__cause__ or error.__context__
    return False


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``design-gains``; returns the exit code.

    No Python traceback reaches the user: bad input (and a file the system refuses to read or write,
    and memory or recursion exhausted by an input) is exit 2 with the field, Ctrl-C is one line and
    exit 130, an unexpected error is one line and exit 3 (``--debug`` lets any of these end in its
    traceback).
    """
    args: argparse.Namespace | None = None
    try:
        args = build_parser().parse_args(argv)
        with using(**_limit_changes(args)):
            return _dispatch(args)
    except BrokenPipeError:
        # The reader went away (``design-gains verify c.json | head -1``):
        # stop quietly, as Unix tools do, instead of printing a traceback.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_NOT_CERTIFIED
    except KeyboardInterrupt:
        if args is not None and args.debug:
            raise
        _say("interrupted")
        return EXIT_INTERRUPTED
    except MemoryError as exc:
        if args is not None and args.debug:
            raise
        # Within the default limits this should not happen; past raised ones it can. Either way the
        # input is what is too large, so it is exit 2 with the flags that bound it.
        _say(f"error: out of memory ({_one_line(f'{type(exc).__name__}: {exc}', 200)}); the input is too "
             f"large for this machine: make it smaller, or lower the limits ({_SIZE_FLAGS})")
        return EXIT_BAD_INPUT
    except RecursionError as exc:
        if args is not None and args.debug:
            raise
        _say(f"error: input nested too deeply to process (RecursionError: {_one_line(exc, 200)}); "
             f"{FLAGS['max_depth']} bounds the nesting of inputs")
        return EXIT_BAD_INPUT
    except OSError as exc:
        if args is not None and args.debug:
            raise
        # The system refused a read or a write after the checks passed (a full disk, a folder removed
        # meanwhile): the place is at fault, not the toolbox, so it is exit 2 naming the file.
        where = f"{exc.filename}: " if exc.filename else ""
        _say(f"error: {where}{_one_line(exc.strerror or exc)}")
        return EXIT_BAD_INPUT
    except Exception as exc:
        if args is not None and args.debug:
            raise
        if _interrupted(exc):
            _say("interrupted")
            return EXIT_INTERRUPTED
        _say(f"internal error: {type(exc).__name__}: {_one_line(exc)} (run with --debug for the traceback)")
        return EXIT_INTERNAL


def _dispatch(args: argparse.Namespace) -> int:
    try:
        if args.command == "list":
            return _list()
        if args.command == "example":
            print(example_text(args.name), end="")
            return EXIT_OK
        if args.command == "verify":
            return _run_verify(args)
        if args.command == "simulate":
            return _run_simulate(args)
        if args.command == "sweep":
            return _run_sweep(args)
        return _run_design(args)
    except (SpecError, GraphError, MatrixValidationError, CertificateError, _BadInput) as exc:
        print(f"design-gains: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except InfeasibleError as exc:
        if getattr(args, "json", False):
            print(json.dumps({"status": "infeasible", "message": str(exc)}, indent=2))
        print(f"design-gains: not certified: {exc}", file=sys.stderr)
        return EXIT_NOT_CERTIFIED
    except SolverError as exc:
        print(f"design-gains: solver failure: {exc}", file=sys.stderr)
        return EXIT_NOT_CERTIFIED


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
