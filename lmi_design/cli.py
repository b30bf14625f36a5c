"""``design-gains``: a thin command line over the public API.

Exit codes: 0 success / verified; 1 infeasible / not verified; 2 bad input
(the message on stderr names the field and the value).  ``--json`` puts a
machine-readable result on stdout.  Files are only ever written whole
(:func:`lmi_design.certificate.write_certificate` is atomic).
"""

from __future__ import annotations

import argparse
import importlib
import inspect
import json
import math
import os
import sys
import tomllib
from pathlib import Path
from typing import Any, Sequence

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
)

__all__ = ["main", "build_parser"]

EXIT_OK, EXIT_NOT_CERTIFIED, EXIT_BAD_INPUT = 0, 1, 2


class _BadInput(Exception):
    """Raised inside the CLI for input errors; becomes exit code 2."""


def build_parser() -> argparse.ArgumentParser:
    """The argument parser (exposed for documentation and tests)."""
    parser = argparse.ArgumentParser(
        prog="design-gains",
        description="Design and certify controllers of networked multi-agent systems.",
    )
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    commands.add_parser("list", help="list the registered designs")
    example = commands.add_parser("example", help="print the embedded TOML example of a design")
    example.add_argument("name", choices=design_names(), metavar="NAME")
    check = commands.add_parser("verify", help="re-verify a certificate from its problem and decision data")
    check.add_argument("certificate", metavar="CERT.json")
    check.add_argument("--json", action="store_true", help="machine-readable report on stdout")
    simulate = commands.add_parser("simulate", help="simulate the closed loop of a certificate")
    simulate.add_argument("certificate", metavar="CERT.json")
    simulate.add_argument("--out", default=None, metavar="DIR", help="output folder (default: <cert>-run/)")
    simulate.add_argument("--t-end", type=float, default=None, metavar="T",
                          help="horizon in seconds (default: the design's; bipartite-switching: 3 dwell intervals)")
    simulate.add_argument("--json", action="store_true")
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
    return parser


def _load_config(name: str, path: str | None, example: str | None = None) -> dict:
    if path is not None and example is not None:
        raise _BadInput("--config and --example: give one of them, not both")
    try:
        text = example_text(name, example) if path is None else Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise _BadInput(f"--config: cannot read {path!r} ({exc.strerror})") from exc
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise _BadInput(f"--config {path or '(embedded example)'}: invalid TOML ({exc})") from exc


def _emit(args: argparse.Namespace, payload: dict, text: str) -> None:
    if getattr(args, "json", False):
        print(json.dumps(payload, indent=2, sort_keys=True, allow_nan=False))
    else:
        print(text)


def _progress(args: argparse.Namespace):
    if args.quiet or args.json:
        return None
    return lambda message: print(f"  … {message}", file=sys.stderr, flush=True)


def _report_outcome(args: argparse.Namespace, outcome: Any) -> int:
    """Write the certificate of a closed-form design's outcome (if certified) and report it."""
    path = None
    if outcome.certificate is not None:
        path = write_certificate(outcome.certificate, Path(args.out or f"{args.command}.cert.json"))
    _emit(args, outcome.payload(path), outcome.text(path))
    if path is None:
        print(f"design-gains: not certified: {outcome.analysis.message()}", file=sys.stderr)
        return EXIT_NOT_CERTIFIED
    return EXIT_OK


def _run_bipartite_switching(args: argparse.Namespace) -> int:
    module = importlib.import_module("lmi_design.designs.bipartite_switching")
    if args.solver is not None:
        raise _BadInput("--solver: bipartite-switching solves nothing (exact closed-form conditions)")
    text = None
    if args.topologies is not None:
        try:
            text = Path(args.topologies).read_text(encoding="utf-8")
        except OSError as exc:
            raise _BadInput(f"--topologies: cannot read {args.topologies!r} ({exc.strerror})") from exc
    spec = module.spec_from_config(_load_config(args.command, args.config), topologies_text=text,
                                   dwell_time=args.dwell_time)
    return _report_outcome(args, module.run(spec, plot_dir=args.plot_dwell))


def _run_consensus_asde(args: argparse.Namespace) -> int:
    module = importlib.import_module("lmi_design.designs.consensus_asde")
    if args.solver is not None:
        raise _BadInput("--solver: consensus-asde solves nothing (closed-form conditions)")
    spec = module.ConsensusAsdeSpec.from_dict(_load_config(args.command, args.config, args.example))
    return _report_outcome(args, module.run(spec))


def _run_attitude_selftriggered(args: argparse.Namespace) -> int:
    module = importlib.import_module("lmi_design.designs.attitude_selftriggered")
    if args.solver is not None:
        raise _BadInput("--solver: attitude-selftriggered solves nothing (closed-form conditions)")
    spec = module.AttitudeSelftriggeredSpec.from_dict(_load_config(args.command, args.config))
    return _report_outcome(args, module.run(spec))


def _run_formation_uav_ugv(args: argparse.Namespace) -> int:
    module = importlib.import_module("lmi_design.designs.formation_uav_ugv")
    if args.solver is not None:
        raise _BadInput("--solver: formation-uav-ugv solves nothing (closed-form conditions)")
    spec = module.FormationUavUgvSpec.from_dict(_load_config(args.command, args.config, args.example))
    return _report_outcome(args, module.run(spec))


def _run_design(args: argparse.Namespace) -> int:
    entry = get_design(args.command)
    if args.command == "bipartite-switching":
        return _run_bipartite_switching(args)
    if args.command == "consensus-asde":
        return _run_consensus_asde(args)
    if args.command == "attitude-selftriggered":
        return _run_attitude_selftriggered(args)
    if args.command == "formation-uav-ugv":
        return _run_formation_uav_ugv(args)
    spec = entry.spec_type.from_dict(_load_config(args.command, args.config, getattr(args, "example", None)))
    if args.command == "delay-stability" and (args.max_delay or args.compare):
        return _run_max_delay(args, spec)
    if args.command == "containment-delay":
        if args.max_delay:
            return _run_containment_max_delay(args, spec)
        certificate = entry.design(spec, solver=args.solver, progress=_progress(args))
    else:
        certificate = entry.design(spec, solver=args.solver)
    out = Path(args.out or f"{args.command}.cert.json")
    write_certificate(certificate, out)
    gains = "".join(f"\n  {name} = {json.dumps(value)}" for name, value in certificate.gains.items())
    _emit(args, {"design": args.command, "status": "certified", "certificate": str(out),
                 "digest": certificate.digest, "gains": certificate.gains, "bounds": certificate.bounds},
          f"certified: {out}{gains}\n  bounds: {json.dumps(certificate.bounds)}\n  digest: {certificate.digest}")
    return EXIT_OK


def _run_containment_max_delay(args: argparse.Namespace, spec: Any) -> int:
    module = importlib.import_module("lmi_design.designs.containment_delay")
    outcome = module.max_delay(spec, solver=args.solver, progress=_progress(args))
    path = None
    if outcome.certificate is not None:
        path = Path(args.out or "containment-delay.cert.json")
        write_certificate(outcome.certificate, path)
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


def _run_max_delay(args: argparse.Namespace, spec: Any) -> int:
    module = importlib.import_module("lmi_design.designs.delay_stability")
    if args.compare:
        results = module.compare(spec, solver=args.solver, progress=_progress(args))
        folder = Path(args.out or "delay-stability-compare")
    else:
        results = (module.max_delay(spec, solver=args.solver, progress=_progress(args)),)
        folder = None
    exact = results[0].exact_delay_margin
    rows, paths = [], {}
    for result in results:
        path = None
        if result.certificate is not None:
            path = (folder / f"{_slug(result.lkf.label)}.json") if folder else Path(args.out or "delay-stability.cert.json")
            write_certificate(result.certificate, path)
            paths[result.lkf.label] = str(path)
        rows.append((result.lkf.label, result.max_delay, path))
    header = f"{'inequality':<22}{'certified h':>13}{'exact margin':>14}{'ratio':>8}  certificate"
    exact_shown = f"{exact:.5f}" if exact is not None else "n/a"
    lines = [header, "-" * len(header)]
    for label, value, path in rows:
        shown = f"{value:.4f}" if value is not None else "none"
        ratio = f"{value / exact:.4f}" if value is not None and exact not in (None, float("inf")) else "-"
        lines.append(f"{label:<22}{shown:>13}{exact_shown:>14}{ratio:>8}  {path or '-'}")
    if args.compare:
        payload = {"max_delay": {label: value for label, value, _ in rows}, "exact_delay_margin": exact,
                   "certificates": paths}
    else:
        payload = {"max_delay": rows[0][1], "exact_delay_margin": exact, "inequality": rows[0][0],
                   "certificate": paths.get(rows[0][0])}
    _emit(args, payload, "\n".join(lines))
    return EXIT_OK if all(value is not None for _, value, _ in rows) else EXIT_NOT_CERTIFIED


def _run_verify(args: argparse.Namespace) -> int:
    try:
        certificate = read_certificate(args.certificate)
    except DigestMismatchError as exc:
        _emit(args, {"verdict": "REFUTED", "message": str(exc), "digest_ok": False},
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


def _run_simulate(args: argparse.Namespace) -> int:
    certificate = read_certificate(args.certificate)
    entry = get_design(certificate.design)
    if entry.scenario is None:
        raise _BadInput(f"design {certificate.design!r} has no simulation scenario")
    scenario = importlib.import_module(entry.scenario)
    out = Path(args.out or f"{Path(args.certificate).with_suffix('')}-run")
    report = verify(certificate)
    if not report.verified:
        print(f"design-gains: warning: simulating a certificate that is {report.verdict.value}: {report.message}",
              file=sys.stderr)
    options: dict = {"progress": True} if "progress" in inspect.signature(scenario.simulate_certificate).parameters else {}
    if args.t_end is not None:
        if not (math.isfinite(args.t_end) and args.t_end > 0):
            raise _BadInput(f"--t-end: expected a finite number > 0, got {args.t_end!r}")
        options["t_end"] = args.t_end
    result = scenario.simulate_certificate(certificate, out_dir=out, **options)
    metrics = dict(result.metrics)
    files = [str(p) for p in result.paths]
    # A scenario may give a readable summary; the full metrics are in metrics.json (and in --json).
    body = scenario.summary(metrics) if hasattr(scenario, "summary") else json.dumps(metrics, indent=2, sort_keys=True)
    _emit(args, {"out": str(out), "files": files, "metrics": metrics, "certificate_verdict": report.verdict.value},
          f"simulated {certificate.design} (certificate {report.verdict.value}) → {out}\n" + body)
    return EXIT_OK


def _run_sweep(args: argparse.Namespace) -> int:
    from lmi_design.campaign import ProgressBar, load_campaign, run_campaign
    from lmi_design.campaign.report import plot_campaign, summarise

    spec = load_campaign(args.campaign)
    out = Path(args.out or f"{Path(args.campaign).stem}-results")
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


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``design-gains``; returns the exit code."""
    try:
        return _main(argv)
    except BrokenPipeError:
        # The reader went away (``design-gains verify c.json | head -1``):
        # stop quietly, as Unix tools do, instead of printing a traceback.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_NOT_CERTIFIED


def _main(argv: Sequence[str] | None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        if args.command == "list":
            for name in design_names():
                print(f"{name:<20}{get_design(name).summary}")
            return EXIT_OK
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
