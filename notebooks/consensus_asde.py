# ---
# jupyter:
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Fixed-time consensus tracking with adaptive selective disturbance elimination (xiong2025)
#
# Five disturbed followers — single-link arms driven by DC motors, third-order strict-feedback
# systems — track a leader they mostly cannot see: only follower 1 hears it. Each follower runs a
# distributed fixed-time observer (DFTO) of the leader's state, a fixed-time disturbance observer
# (FTDO) of its own disturbances, and a command-filtered backstepping controller whose disturbance
# compensation tells helpful disturbances from harmful ones (ASDE). The paper compares ASDE with
# three other compensations (ACDN, CDN, NBCDC).
#
# We check every gain condition of Theorems 1–3 for the paper's parameters, let the design raise the
# DFTO gains that Theorem 1 needs, state only the bounds that are proved, and run the closed loop.
# Readings of the garbled text and the findings: docs/reconstruction/xiong2025.md.

# %%
import math
import tempfile
import time
import tomllib
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import numpy as np
import scipy.optimize
from IPython.display import Image, display

from lmi_design import verify
from lmi_design.designs import consensus_asde
from lmi_design.registry import example_text
from sims.xiong2025_certificate import setting_from_certificate
from sims.xiong2025_loop import ConsensusSetting, simulate_followers, simulate_observer
from sims.xiong2025_metrics import consensus_metrics, paper_comparison
from sims.xiong2025_plots import plot_all

np.set_printoptions(precision=4, suppress=True)
out = Path(tempfile.mkdtemp(prefix="consensus_asde_"))
start = time.perf_counter()


def fmt(value, spec=".4g"):
    """A number for printing (None: not converged / not stated)."""
    return "None" if value is None or (isinstance(value, float) and not math.isfinite(value)) else format(value, spec)


# %% [markdown]
# ## The paper's parameters against its own theorems
#
# The graph of Fig. 1 gives $\lambda_{\min}(L + B) = 0.1338$, as printed. With the paper's gains
# taken as given, Theorem 1's conditions on $c_3$ and $\gamma_2, \gamma_3$ fail for our arm (the
# arm's constants are in the paper's ref. [46], not in the text; ours are documented in
# `stability.xiong2025_leader.ArmParameters`): $c_3 = 10$ must dominate $g_{03}u_0$, which reaches
# about $1.2\cdot10^3$. The printed $\mu \in (0, 1]$ fails too, but the observer needs $\mu \ge 1$
# (its exponent $1 - 1/\mu$), so that one is a misprint and does not gate the certificate.

# %%
config = tomllib.loads(example_text("consensus-asde"))
given = consensus_asde.analyse(consensus_asde.ConsensusAsdeSpec.from_dict({**config, "observer_gains": "as-given"}))
print(f"lambda_min(L + B) = {given.spec.lambda_min:.4f}")
print(f"leader: u0_max = {given.leader.u0_bound:.1f} V, g03*u0_max = {given.leader.g_n_bound * given.leader.u0_bound:.0f}")
print(f"{'condition':<22}{'verdict':<8}{'required':<10}values")
for check in given.conditions:
    if not check.holds:
        values = ", ".join(f"{k} = {fmt(v)}" for k, v in check.values.items())
        print(f"{check.name:<22}{check.verdict:<8}{str(check.required):<10}{values}")
print("certificate for the paper's gains as given:", given.status)

# %% [markdown]
# ## The design: Theorem 1's gains, and only proved bounds
#
# `observer_gains = "theorem1"` (the default) raises $c_3$ and $\gamma_k$ to 1.1 times Theorem 1's
# minimum and keeps every other gain. The certificate's only time bound is $T_o$ (the DFTO; it rests
# on Theorem 1 as the paper cites it, which its assumptions say). Every other number is an
# *estimate*, each with its reason: Theorem 2's $T_{ob}$ (scaling $Q_i \to cQ_i$ leaves the
# theorem's hypotheses unchanged but not its formula, which can be made as small as one likes, so it
# is not a bound as printed), $T_{ic}$ and $T$ that contain it, and Theorem 3's $T_{ic} - T_{ob}$, the
# time to reach a residual set that grows with $B_j = \sup|\dot x_{jd}|$, which is not shown finite.

# %%
spec = consensus_asde.ConsensusAsdeSpec.from_dict(config)
certificate = consensus_asde.design(spec)
print("verify:", verify(certificate).verdict.value)
for name, change in consensus_asde.changed_gains(spec.parameters, setting_from_certificate(certificate).params).items():
    print(f"  {name:<8} {fmt(change['given'])} -> {fmt(change['designed'])}")
for key, value in certificate.bounds.items():
    print(f"  bound     {key:<16} {fmt(value)}")
for key, entry in certificate.estimates.items():
    print(f"  estimate  {key:<16} {fmt(entry['value'])}")

# %% [markdown]
# ## The DFTO: the paper's $c_3$ against Theorem 1's
#
# The DFTO does not depend on the followers, so the loop is a cascade (`sims.xiong2025_loop`): the
# leader and the DFTO first, at a fine step (the sign terms chatter at a level proportional to the
# step, and Theorem 1's $\gamma_3 \approx 1.6\cdot10^3$ makes RK4 unstable above about
# $7\cdot10^{-5}$ s), then the followers. With the paper's $c_3 = 10$ the estimate never catches the
# moving leader; with Theorem 1's gains it does within the paper's 1.2 s, far inside the bound $T_o$.

# %%
t_end = 2.5
paper_setting = ConsensusSetting(scenario=1, initial="a")
paper_observer = simulate_observer(paper_setting, dt=2.5e-4, t_end=t_end, record_dt=5e-3)
setting = setting_from_certificate(certificate)
observer = simulate_observer(setting, dt=5e-5, t_end=t_end, record_dt=1e-4)
for label, run in (("paper c3 = 10", paper_observer), ("Theorem 1 gains", observer)):
    error = np.abs(run.estimation_error[..., 0]).max(axis=1)
    print(f"{label:<16} max_i |x̂_01 - x_01| at {t_end} s: {error[-1]:.3g}")

# %% [markdown]
# ## The closed loop, four controllers
#
# The same followers, FTDOs and command filters run once per compensation, driven by the DFTO above.
# A short horizon here, so a "convergence time" only means the error was below the threshold for
# the rest of these 2.5 s: over the 10 s of `design-gains simulate` the tracking error comes back
# above 0.02 rad until about 8 s (the tables are in docs/reconstruction/xiong2025.md).

# %%
run = simulate_followers(setting, observer, dt=2e-4, record_dt=0.01)
metrics = consensus_metrics(run)
print(f"{'controller':<10}{'sum ITAE':>10}{'final |e|':>11}{'max |u|':>10}")
for name, m in metrics.controllers.items():
    print(f"{name:<10}{sum(m.itae):>10.4f}{m.final_tracking_error:>11.4f}{m.max_input:>10.1f}")
for row in paper_comparison(metrics, bound_T_o=certificate.bounds["T_o"]):
    ours = row["ours"] if isinstance(row["ours"], (str, bool)) or row["ours"] is None else f"{row['ours']:.3g}"
    print(f"  {row['quantity']:<36} ours {ours!s:<8} paper {row['paper']!s:<6} holds {row['holds']}")
paths = plot_all(run, out, metrics=metrics, bound=certificate.bounds["T_o"])
for path in paths[:3]:
    display(Image(filename=str(path)))

# %% [markdown]
# ## Why the tracking error keeps a residual
#
# The paper's command filter of $x_{2c}$, $\tau\dot x_{2c} = -\kappa_{21}\lceil\xi\rfloor^{0.5}
# - \kappa_{22}\xi - \kappa_{23}\lceil\xi\rfloor^{1.1}$ with $\tau = 0.1$, $\kappa_2 = (5, 0.2, 0.1)$,
# must follow $x_{2d}$, which contains $\dot x_{1d} - \hat d_1$: its rate reaches about
# $10\pi + 2\cdot2.25^2 \approx 41$ rad/s² whatever the arm. A filter lagging a ramp of rate $v$
# settles where its right-hand side equals $\tau v$, and $\xi_2$ enters $\dot e_1$ directly, so the
# tracking error cannot settle below a level set by that lag (Theorem 3 only promises a residual set
# that grows with $B_j = \sup|\dot x_{jd}|$). This does not depend on the arm's constants.

# %%
kappa, tau = setting.params.kappa[0], setting.params.tau[0]
rate = 10 * math.pi + 2 * 2.25**2
lag = scipy.optimize.brentq(lambda s: kappa[0] * s**0.5 + kappa[1] * s + kappa[2] * s**1.1 - tau * rate, 0.0, 100.0)
late = run.t >= 1.5
print(f"steady lag of the x_2c filter for a ramp of {rate:.1f} rad/s^2: {lag:.3f} rad/s")
print(f"simulated max |xi_2| after 1.5 s (ASDE): {np.abs(run.xi[late][:, 0, :, 0]).max():.3f} rad/s, "
      f"max |e_1| {np.abs(run.tracking_error[late][:, 0]).max():.3f} rad")
print(f"notebook ran in {time.perf_counter() - start:.0f} s")
