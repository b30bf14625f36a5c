"""The reliability probes of issue 19, run as a user would: exit code, wall time and peak memory per case.

Each case of shared/probes/reliability.md (F1 … F20, N1) is built in a scratch folder and run as a
``design-gains`` subprocess; the table gives the exit code, the wall time, the child's peak RSS and
the first line of its error output. ``--tree DIR`` runs another source tree of the toolbox (e.g. a
``git worktree`` of an older commit, imported first through ``PYTHONPATH``), so that before and
after are measured side by side on one machine::

    git worktree add /tmp/before 37e178c
    python benchmarks/input_probes.py --tree /tmp/before > before.md
    python benchmarks/input_probes.py > after.md

Usage: ``python benchmarks/input_probes.py [--tree DIR] [--only F1,F3] [--timeout 120]``.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

_DESIGNS = ("delay-stability", "consensus-asde", "attitude-selftriggered", "formation-uav-ugv",
            "bipartite-switching", "containment-delay")
_JENSEN = '[system]\nA = [[-2.0, 0.0], [0.0, -0.9]]\nAd = [[-1.0, 0.0], [-1.0, -1.0]]\nh = 1.0\n[lkf]\ninequality = "jensen"\n'


class Runner:
    """Runs ``design-gains`` (or Python snippets) against one tree and records a row per case."""

    def __init__(self, tree: Path | None, work: Path, timeout: float, memory_cap: int | None) -> None:
        self.env = dict(os.environ)
        if tree is not None:
            self.env["PYTHONPATH"] = str(tree) + os.pathsep + self.env.get("PYTHONPATH", "")
        self.work, self.timeout, self.cap = work, timeout, memory_cap
        self.rows: list[tuple[str, str, int | str, float, float, str]] = []

    def _spawn(self, argv: list[str], *, stdin: bytes | None = None, interrupt_after: float | None = None,
               umask: int | None = None) -> tuple[int | str, float, str, str]:
        def limit() -> None:
            if self.cap is not None:
                import resource

                resource.setrlimit(resource.RLIMIT_AS, (self.cap, self.cap))
            if umask is not None:
                os.umask(umask)
            # run from a script or in the background, SIGINT may be ignored and the child would inherit that
            signal.signal(signal.SIGINT, signal.SIG_DFL)

        start = time.perf_counter()
        process = subprocess.Popen(argv, env=self.env, cwd=self.work, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                   stderr=subprocess.PIPE, preexec_fn=limit)
        try:
            if interrupt_after is not None:
                time.sleep(interrupt_after)
                process.send_signal(signal.SIGINT)
            out, err = process.communicate(stdin, timeout=self.timeout)
            code: int | str = process.returncode
        except subprocess.TimeoutExpired:
            process.kill()
            out, err = process.communicate()
            code = "timeout"
        wall = time.perf_counter() - start
        return code, wall, out.decode("utf-8", "replace"), err.decode("utf-8", "replace")

    def gains(self, *args: str, **options) -> tuple[int | str, float, float, str, str]:
        """``design-gains ARGS`` in a fresh interpreter, which reports its own peak RSS on exit (0 if it died)."""
        wrapper = ("import resource, runpy, sys; sys.argv = ['design-gains'] + sys.argv[1:]\n"
                   "from lmi_design.cli import main\n"
                   "try:\n    code = main()\nexcept SystemExit as e:\n    code = e.code\n"
                   "sys.stderr.write('\\n@@rss %d\\n' % resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)\n"
                   "sys.exit(code if isinstance(code, int) else 1)\n")
        code, wall, out, err = self._spawn([sys.executable, "-c", wrapper, *args], **options)
        rss = 0.0
        if "@@rss" in err:
            rss = int(err.rsplit("@@rss", 1)[1].split()[0]) / 1024
            err = err.rsplit("\n@@rss", 1)[0]
        return code, wall, rss, out, err

    def write(self, name: str, content: str | bytes) -> Path:
        """``content`` written to the file ``name`` of the scratch folder (bytes as they are); its path."""
        path = self.work / name
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content)
        return path

    def design_case(self, case: str, what: str, design: str, name: str, config: str | bytes) -> None:
        """``config`` written to ``NAME.toml``, then one row for
        ``design-gains DESIGN --config NAME.toml --out NAME.json --quiet``."""
        path = self.write(f"{name}.toml", config)
        self.record(case, what, self.gains(design, "--config", str(path), "--out", str(self.work / f"{name}.json"),
                                           "--quiet"))

    def verify_case(self, case: str, what: str, path: Path) -> None:
        """One row for ``design-gains verify PATH``."""
        self.record(case, what, self.gains("verify", str(path)))

    def sweep(self, name: str, campaign: str, *options: str) -> tuple[int | str, float, float, str, str]:
        """``campaign`` written to ``NAME.toml``, then ``design-gains sweep NAME.toml --out NAME-out --workers 1
        OPTIONS``."""
        path = self.write(f"{name}.toml", campaign)
        return self.gains("sweep", str(path), "--out", str(self.work / f"{name}-out"), "--workers", "1", *options)

    def python(self, code: str) -> None:
        subprocess.run([sys.executable, "-c", code], env=self.env, cwd=self.work, check=True, capture_output=True)

    def record(self, case: str, what: str, result: tuple) -> None:
        code, wall, rss, out, err = result
        text = (err.strip() or out.strip()).splitlines()
        traceback = any(line.startswith("Traceback") for line in text)
        first = next((line for line in reversed(text) if line.strip()), "") if traceback else (text[0] if text else "")
        shown = ("TRACEBACK " if traceback else "") + first.strip()[:110]
        self.rows.append((case, what, code, wall, rss, shown))
        print(f"| {case} | {what} | {code} | {wall:.2f} | {rss:.0f} | {shown.replace('|', '/')} |", flush=True)


def _replace_line(text: str, start: str, new: str) -> str:
    """``text`` with its first line that starts with ``start`` replaced by ``new`` (as the probe's ``sed 's/^…/'``)."""
    lines = text.splitlines()
    index = next(i for i, line in enumerate(lines) if line.startswith(start))
    return "\n".join(lines[:index] + [new] + lines[index + 1:]) + "\n"


def _campaign(name: str, output: str, grid: str) -> str:
    """A campaign of the bipartite-switching design with one output, over the dwell time (``grid``: the
    grid's ``values`` or ``range`` line)."""
    return (f'[campaign]\nname = "{name}"\ndesign = "bipartite-switching"\nrun = "design"\n'
            f'outputs = ["{output}"]\n\n[[grid]]\nkey = "parameters.dwell_time"\n{grid}\n')


def _forge(runner: Runner, source: Path, name: str, edit: str) -> Path:
    """Load ``source``, apply ``edit`` (Python on ``c``), recompute the digest, write the scratch file ``name``;
    its path."""
    target = runner.work / name
    runner.python(
        "import json\nfrom lmi_design.certificate import compute_digest\n"
        f"c = json.load(open({str(source)!r}))\n{edit}\n"
        f"c['digest'] = compute_digest(c)\njson.dump(c, open({str(target)!r}, 'w'), indent=1)\n")
    return target


def run_all(runner: Runner, only: set[str] | None) -> None:
    w = runner.work
    certs = w / "certs"
    certs.mkdir(exist_ok=True)

    def want(case: str) -> bool:
        return only is None or case in only

    for design in _DESIGNS:
        runner.gains(design, "--quiet", "--out", str(certs / f"{design}.json"))
    (w / "j.toml").write_text(_JENSEN)
    runner.gains("delay-stability", "--config", str(w / "j.toml"), "--quiet", "--out", str(certs / "jensen.json"))
    print("| case | input | exit | wall [s] | peak RSS [MB] | first line |\n|---|---|---|---|---|---|", flush=True)

    if want("F1"):
        edits = {"bounds": "c['bounds']['max_delay_claimed'] = 99.0",
                 "gains": "c['gains']['K_extra'] = [[1.0e6, 0.0], [0.0, 1.0e6]]",
                 "checks": "c['checks'].append({'name': 'robustness.max_delay', 'value': 99.0, 'verdict': 'VERIFIED',"
                           " 'meaning': 'made-up, never checked'})"}
        for design in _DESIGNS:
            for where, edit in edits.items():
                runner.verify_case("F1", f"{design} +{where}",
                                   _forge(runner, certs / f"{design}.json", f"f1-{design}-{where}.json", edit))
    if want("F2"):
        for n in (64, 128):
            target = _forge(runner, certs / "jensen.json", f"spread{n}.json", (
                f"n = {n}; E = 150\nI = [[1.0 if i == j else 0.0 for j in range(n)] for i in range(n)]\n"
                "A = [[-1.0 if i == j else 0.0 for j in range(n)] for i in range(n)]\n"
                "sc = [10.0 ** (-E + 2 * E * i // max(n - 1, 1)) for i in range(n)]\n"
                "P = [[sc[i] * sc[j] * (1.0 + (2.0 ** -50 if i == j else 0.0)) for j in range(n)] for i in range(n)]\n"
                "c['problem']['system'] = {'A': A, 'Ad': [I], 'h': [1.0]}\nc['decision'] = {'P': P, 'R1': I, 'S1': I}"))
            runner.verify_case("F2", f"P spread 1e±300, n = {n}", target)
    if want("F3"):
        for n in (200, 400):
            target = _forge(runner, certs / "bipartite-switching.json", f"bip{n}.json", (
                f"n = {n}; L = 4\n"
                "def topo(name):\n    e = []\n    for i in range(1, n + 1):\n        j = i % n + 1\n"
                "        e += [[i, j, 1.0], [j, i, 1.0], [i, n + 1 + (i % L), 1.0]]\n"
                "    return {'name': name, 'edges': e}\n"
                "c['problem']['topologies'] = {'followers': n, 'leaders': L, 'topology': [topo('s1'), topo('s2')]}"))
            runner.verify_case("F3", f"forged bipartite, {n} followers", target)
    if want("F4"):
        runner.verify_case("F4", "52 MB certificate (4M numbers)", _forge(
            runner, certs / "delay-stability.json", "bignum.json", "c['bounds']['padding'] = [0.123456789] * 4_000_000"))
    if want("F5"):
        n = 300
        matrix = [[(-1.0 if i == j else 0.0) for j in range(n)] for i in range(n)]
        runner.design_case("F5", "300x300 A", "delay-stability", "a300",
                           f"[system]\nA = {matrix}\nAd = {matrix}\nh = 1.0\n"
                           '[lkf]\ninequality = "bessel-legendre"\norder = 3\n')
        example = runner.gains("example", "bipartite-switching")[3]
        runner.design_case("F5", "followers = 1e9", "bipartite-switching", "f1e9", _replace_line(
            example, 'topologies = "kang2025"', (
                '[topologies]\nfollowers = 1000000000\nleaders = 4\n[[topologies.topology]]\nname = "s1"\n'
                'edges = [[1, 2, 1.0], [2, 1000000001, 1.0]]')))
    if want("F6"):
        for n in (10**6, 10**9):
            runner.record("F6", f"grid of {n:.0e} points, --limit 1", runner.sweep(
                f"f6_{n}", _campaign("f6", "bounds.Tf_max", f"range = [6.0, 16.0, {n}]"), "--limit", "1", "--quiet"))
    if want("F7"):
        text = runner.gains("example", "delay-stability")[3]
        runner.design_case("F7", "config with byte 0xe9", "delay-stability", "f7", text.encode() + b"# caf\xe9\n")
        raw = (certs / "delay-stability.json").read_bytes()
        runner.verify_case("F7", "certificate with byte 0xff",
                           runner.write("f7cert.json", raw.replace(b'"constant delays"', b'"constant delays\xff"', 1)))
    if want("F8"):
        text = runner.gains("example", "delay-stability")[3]
        runner.design_case("F8", "h = 1e308", "delay-stability", "f8h", text.replace("h = 4.0", "h = 1e308", 1))
        lines = [("A = [[-1e308, 0.0], [0.0, -0.9]]" if line.startswith("A = ") else line) for line in text.splitlines()]
        runner.design_case("F8", "A with -1e308", "delay-stability", "f8a", "\n".join(lines) + "\n")
    if want("F9"):
        text = runner.gains("example", "delay-stability")[3]
        runner.design_case("F9", "h = 10^400 (integer)", "delay-stability", "f9",
                           text.replace("h = 4.0", "h = 1" + "0" * 400, 1))
        cert = (certs / "delay-stability.json").read_text()
        index = cert.rindex("}")
        runner.verify_case("F9", "5000-digit integer in a certificate",
                           runner.write("f9int.json", cert[:index] + ', "x": ' + "9" * 5000 + "}\n"))
        runner.verify_case("F9", "100000-deep JSON",
                           runner.write("f9deep.json", cert[:index] + ', "x": ' + "[" * 100000 + "]" * 100000 + "}\n"))
        runner.design_case("F9", "3000-deep TOML", "delay-stability", "f9deep",
                           text + "x = " + "[" * 3000 + "]" * 3000 + "\n")
    if want("F10"):
        (w / "f10dir").mkdir(exist_ok=True)
        runner.record("F10", "--out a directory", runner.gains("delay-stability", "--quiet", "--out", str(w / "f10dir")))
        runner.record("F10", "--out /proc/f10.json", runner.gains("delay-stability", "--quiet", "--out", "/proc/f10.json"))
    if want("F11"):
        text = runner.gains("example", "containment-delay")[3]
        runner.design_case("F11", "containment x0[0] of 3 numbers", "containment-delay", "f11",
                           text.replace("x0 = [[6.0, 3.0],", "x0 = [[6.0, 3.0, 1.0],", 1))
    if want("F12"):
        cert = (certs / "delay-stability.json").read_text()
        index = cert.index('"design"')
        repeated = cert[:index] + '"design": "bipartite-switching",\n  ' + cert[index:]
        runner.verify_case("F12", "duplicate \"design\" key", runner.write("f12.json", repeated))
    if want("F13"):
        text = runner.gains("example", "delay-stability")[3]
        for bad in ("false", '"0"'):
            lines = [(f"A = [[-2.0, {bad}], [0.0, -0.9]]" if line.startswith("A = ") else line)
                     for line in text.splitlines()]
            runner.design_case("F13", f"config A[0][1] = {bad}", "delay-stability", "f13", "\n".join(lines) + "\n")
        runner.verify_case("F13", "certificate A[0][1] = \"0\"", _forge(
            runner, certs / "delay-stability.json", "f13d.json", "c['problem']['system']['A'][0][1] = '0'"))
    if want("F14"):
        runner.record("F14", "outputs typo bounds.Tf_maxx", runner.sweep(
            "f14", _campaign("f14", "bounds.Tf_maxx", "values = [6.0]"), "--quiet"))
    if want("F16"):
        runner.record("F16", "nan in a grid", runner.sweep(
            "f16", _campaign("f16", "bounds.Tf_max", "values = [nan]"), "--quiet"))
    if want("F17"):
        example = runner.gains("example", "bipartite-switching")[3]
        runner.design_case("F17", "edge weight 1e308", "bipartite-switching", "f17", _replace_line(
            example, 'topologies = "kang2025"', (
                '[topologies]\nfollowers = 2\nleaders = 1\n[[topologies.topology]]\nname = "s1"\n'
                'edges = [[1, 2, 1e308], [2, 1, 1e308], [1, 3, 1.0], [2, 3, 1.0]]')))
    if want("F18"):
        result = runner.gains("delay-stability", "--quiet", "--out", str(w / "f18.json"), umask=0o022)
        mode = oct((w / "f18.json").stat().st_mode & 0o777) if (w / "f18.json").exists() else "-"
        runner.record("F18", f"umask 022 → mode {mode}", result)
    if want("F19"):
        (w / "f19.toml").write_text(_JENSEN.replace("h = 1.0", "h = 7.0"))
        result = runner.gains("delay-stability", "--config", str(w / "f19.toml"), "--max-delay", "--compare",
                              "--out", str(w / "f19"), "--quiet", interrupt_after=4.0)
        present = sorted(p.name for p in w.iterdir() if p.name.startswith(("f19", ".f19")) and p.suffix != ".toml")
        runner.record("F19", f"--compare interrupted at 4 s → {present}", result)
    if want("F20"):
        runner.record("F20a", "Ctrl-C during containment design", runner.gains(
            "containment-delay", "--quiet", "--out", str(w / "f20.json"), interrupt_after=4.0))
        result = runner.gains("list")
        line = next((x for x in result[3].splitlines() if "selftriggered" in x), "")
        runner.record("F20b", f"list: {line[:60]!r}", result)
        result = runner.sweep("f20inf", _campaign("f20inf", "bounds.Tf_max", "values = [1.0]"))
        status = next((x.strip() for x in (result[3] + result[4]).splitlines() if "status" in x), "")
        runner.record("F20c", f"infeasible point: {status[:50]}", result)


def main(argv: list[str] | None = None) -> int:
    """Parse the options, run the cases, print the table (Markdown) as they finish."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tree", type=Path, default=None, help="source tree to run (default: the installed one)")
    parser.add_argument("--only", default=None, help="comma-separated cases, e.g. F1,F3")
    parser.add_argument("--timeout", type=float, default=150.0, help="seconds per case")
    parser.add_argument("--memory-cap-gb", type=float, default=8.0, help="address-space cap per case")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="probes-") as folder:
        runner = Runner(args.tree, Path(folder), args.timeout, int(args.memory_cap_gb * 2**30))
        run_all(runner, set(args.only.split(",")) if args.only else None)
    json.dump([list(r) for r in runner.rows], sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
