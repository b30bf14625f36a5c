# ---
# jupyter:
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Fixed-time UAV–UGV formation with collision avoidance (li2025)
#
# Six UAVs (unicycles in the plane, with a pitch angle for altitude) and three UGVs (double
# integrators) follow a virtual leader in formation. The UGVs' inputs saturate, and the UGVs suffer an
# actuator attack and disturbances. Every follower first estimates the leader's position and heading
# with a distributed fixed-time estimator. The UAVs then track their slots with a kinematic law
# (33)–(34). The UGVs keep a triangle with an adaptive sliding-mode law (49)–(51), whose manifold (38)
# holds a repulsive potential (RPF) that is meant to keep them apart.
#
# We check the hypotheses and certify only what follows from them: the estimator's settling times.
# Then we run the closed loop with the paper's UGV controller and with the baseline of ref. [11], and
# report three findings: Table 3's $K_2 = 6$ read as $g_2$ puts the manifold out of reach; the RPF
# has no repulsive direction, so Table 1's printed UGV order ends in a collision; and the UAVs'
# formation speed hangs on $\mu_4$, which Table 2 does not print ($\mu_4 \le 1$ stalls, our $\mu_4 = 2$
# converges).
# Readings of the garbled text (lost minus signs, fraction bars, the missing Figure 3):
# docs/reconstruction/li2025.md.

# %%
import math
import tempfile
import time
import tomllib
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Image, display
from scipy.optimize import brentq

from lmi_design import verify
from lmi_design.designs import formation_uav_ugv
from lmi_design.registry import example_text
from sims.engine import SimulationOptions, simulate
from sims.li2025_loop import simulate_formation
from sims.li2025_metrics import PAPER_TIMES, formation_metrics
from sims.li2025_plots import plot_top_view, plot_uav_errors, plot_ugv_distances, plot_ugv_errors
from sims.li2025_uav import Estimator, formation_law, local_errors, pitch_profile, uav_kinematics
from sims.li2025_ugv import UgvLaw
from stability.li2025_bounds import estimator_settling_times
from stability.li2025_problem import LI2025_PROBLEM, LI2025_TABLE1_ORDER, N_UAV, N_UGV, LiProblem
from stability.sinusoids import SinusoidBank

np.set_printoptions(precision=4, suppress=True)
out = Path(tempfile.mkdtemp(prefix="formation_uav_ugv_"))
start = time.perf_counter()
problem = LI2025_PROBLEM
uav_gains, ugv_gains = problem.uav, problem.ugv
R_in = ugv_gains.R_in


def show(figure, name):
    """Save a pyplot figure as a PNG in the temporary folder and display it."""
    path = out / name
    figure.savefig(path, dpi=110)
    plt.close(figure)
    display(Image(filename=str(path)))


def agent(k):
    """Follower k (0-based) by name: UAVs 1–6, then UGVs 1–3."""
    return f"UAV{k + 1}" if k < N_UAV else f"UGV{k - N_UAV + 1}"


# %% [markdown]
# ## 1. The problem: six UAVs, three UGVs, a virtual leader
#
# **The graph.** Figure 3, the communication graph, is not in the text, so the graph is ours. It has
# a UAV ring, a UGV triangle and one UAV–UGV link (UAV1–UGV1), all undirected with weight 1. UAV1 and
# UGV1 hear the leader. The estimator runs on the whole follower graph with $H = L + B$. The UGVs'
# errors (37) use the UGV block $H_g = L_g + B_g$. Both matrices must be positive definite.
#
# **The leader** is ours too (§5 gives no formula): a unicycle at $(0, 5)$ with speed 0.5 m/s and turn
# rate 0.02 rad/s, i.e. a circle of radius 25 m.
#
# **The formation.** The UGVs' triangle $\Delta = (-4, -4), (4, -4), (0, 4)$ has its signs restored:
# the printed "$[4, 4], [4, 4], [0, 4]$" would put two UGVs on one spot, against Assumption 4. The
# UAVs' offsets are ours, a hexagon of radius 4, each UAV given the vertex nearest its start (§5
# prints none).
#
# **Table 1's start** lost its minus signs as well. Its UAV rows repeat $[1, 3, 0]$ and $[2, 0, 0]$,
# and we restore the signs that keep the six apart. Its three UGV rows, $(0, 1), (0, 9), (4, 1)$, are
# printed under the labels UAV7–UAV9. Two of them are exactly slots: $(0, 9) = x_0 + \Delta_3$ and
# $(4, 1) = x_0 + \Delta_2$. We therefore read the rows in slot order, UGV1–3 at $(0, 1), (4, 1),
# (0, 9)$: UGV1 starts 4 m from its slot, and UGVs 2 and 3 start in theirs. In the printed order
# (`LI2025_TABLE1_ORDER`), UGVs 2 and 3 must swap places head-on. §6 comes back to that.

# %%
a = np.array(problem.adjacency)
edges = [(i, j) for i in range(len(a)) for j in range(i + 1, len(a)) if a[i, j] > 0]
print("edges:", ", ".join(f"{agent(i)}–{agent(j)}" for i, j in edges))
print("pinned (hear the leader):", [agent(k) for k in np.flatnonzero(np.array(problem.pinning) > 0)])
lam, lam_g = np.linalg.eigvalsh(problem.H), np.linalg.eigvalsh(problem.H_ugv)
print(f"eig(H = L + B) from {lam[0]:.4f} to {lam[-1]:.3f};  eig(H_g) = {lam_g}")
leader0 = problem.leader.state(0.0)[:2]
slots = leader0 + np.array(problem.ugv_offsets)
TABLE1_UGV_ROWS = np.array([[0.0, 1.0], [0.0, 9.0], [4.0, 1.0]])        # as printed (labelled UAV7–UAV9)
print(f"leader at {leader0}; UGV slots x0 + Δ_i: {slots.tolist()}")
print(f"{'':6}{'slot':>12}{'start (ours)':>16}{'start (printed order)':>24}")
for i in range(N_UGV):
    print(f"UGV{i + 1:<3}{str(slots[i].tolist()):>12}{str(list(problem.ugv_positions[i])):>16}"
          f"{str(list(LI2025_TABLE1_ORDER.ugv_positions[i])):>24}")
print("UAV start (signs restored):", [list(p[:2]) for p in problem.uav_positions])
assert lam[0] > 0 and np.allclose(lam_g, [2 - math.sqrt(3), 3, 2 + math.sqrt(3)])
assert len(edges) == 10 and (0, N_UAV) in edges
assert np.array_equal(np.array(LI2025_TABLE1_ORDER.ugv_positions), TABLE1_UGV_ROWS)
assert np.array_equal(np.array(problem.ugv_positions)[1:], slots[1:])   # ours: UGVs 2 and 3 start in their slots
move = slots - np.array(LI2025_TABLE1_ORDER.ugv_positions)               # printed order: what each must travel
assert np.array_equal(move[1], -move[2]) and np.linalg.norm(move[1]) > 8   # UGVs 2 and 3: a head-on swap

figure, axes = plt.subplots(1, 2, figsize=(11, 4.8), layout="constrained", sharey=True)
uav_start, uav_slots = np.array(problem.uav_positions)[:, :2], leader0 + np.array(problem.uav_offsets)[:, :2]
for ax, (title, p) in zip(axes, (("UGV rows in slot order (ours)", problem),
                                 ("UGV rows in the printed order", LI2025_TABLE1_ORDER))):
    ax.plot(*leader0, "k*", ms=12, label="leader")
    ax.plot(*uav_slots.T, "^", mfc="none", color="tab:blue", label="UAV slots")
    ax.plot(*uav_start.T, "^", color="tab:blue", label="UAV start")
    ax.plot(*slots.T, "s", mfc="none", ms=10, color="tab:red", label="UGV slots")
    for i, x in enumerate(np.array(p.ugv_positions)):
        ax.plot(*x, "o", color=f"C{i + 2}", ms=8, label=f"UGV{i + 1} start")
        if np.linalg.norm(slots[i] - x) > 0:
            ax.annotate("", slots[i], x, arrowprops={"arrowstyle": "->", "color": f"C{i + 2}", "lw": 1.5})
    ax.set(title=title, xlabel="x [m]", aspect="equal")
axes[0].set_ylabel("y [m]")
axes[1].legend(fontsize=7, loc="center left", bbox_to_anchor=(1.0, 0.5))
show(figure, "start.png")

# %% [markdown]
# ## 2. The estimator and its proved bound
#
# Each follower estimates the leader's $(x, y, \theta)$ from its neighbours' estimates. The
# estimator (14)–(16) is implicit in the neighbours' rates. Solved as one linear system,
# $H\dot{\hat x} = b\dot x_0 - C\,\mathrm{sig}^{1-1/m}(e) - D\,\mathrm{sig}^{1+1/m}(e)$ with
# $e = H\hat x - b x_0$, it makes $\dot e = -C\,\mathrm{sig}^{1-1/m}(e) - D\,\mathrm{sig}^{1+1/m}(e)$
# hold exactly, per follower and coordinate. Lemma 1 then bounds the time to $e = 0$, from any start,
# by $T = \pi m/(2\sqrt{CD})$ per coordinate. We take $m = 2$; Table 2 gives none, and $m \ge 1$ is
# needed for continuous powers. $T_s$ is the largest of the three. Since $H$ is nonsingular,
# $e = 0$ means $\hat x = x_0$.
#
# A check by simulation. In the closed loop of §4 the estimates start at 0 and the leader at
# $(0, 5, 0)$, so only $y$ has an error to remove. Here we run the estimator alone instead, from
# random estimates ($\pm 50$ m, $\pm\pi$), with RK4 at 1 ms. Each follower's $|e|$ must drop below
# $10^{-3}$ before its coordinate's bound. The solution of the scalar equation gives the exact time
# to reach $\varepsilon$ from $e(0)$:
# $m/\sqrt{CD}\,\bigl[\arctan(\sqrt{D/C}\,|e_0|^{1/m}) - \arctan(\sqrt{D/C}\,\varepsilon^{1/m})\bigr]$.
# Its limit for $|e_0| \to \infty$ is $T$.

# %%
bounds = estimator_settling_times(uav_gains)                       # {"x", "y", "theta"} → π m/(2√(C D))
T = np.array(list(bounds.values()))
T_s = T.max()
print("bounds T = π m/(2√(C D)) [s]:", {k: round(v, 4) for k, v in bounds.items()}, f"  T_s = {T_s:.4f} s")

estimator = Estimator.from_problem(problem)
rng = np.random.default_rng(7)
n = N_UAV + N_UGV
x_hat = np.column_stack([rng.uniform(-50.0, 50.0, (n, 2)), rng.uniform(-math.pi, math.pi, n)])
dt_est, eps = 1e-3, 1e-3
steps = int(round((T_s + 0.5) / dt_est))
t_est = dt_est * np.arange(steps + 1)


def estimator_rate(t, x):
    s = problem.leader.state(t)
    return estimator.unchecked_rate(x, s[:3], s[3:6])[0]


e_hist, err_hist = np.empty((steps + 1, n, 3)), np.empty((steps + 1, n, 3))
for k in range(steps + 1):
    x0 = problem.leader.state(t_est[k])[:3]
    e_hist[k], err_hist[k] = estimator.errors(x_hat, x0), x_hat - x0
    if k < steps:
        t, h = t_est[k], dt_est
        k1 = estimator_rate(t, x_hat)
        k2 = estimator_rate(t + h / 2, x_hat + h / 2 * k1)
        k3 = estimator_rate(t + h / 2, x_hat + h / 2 * k2)
        k4 = estimator_rate(t + h, x_hat + h * k3)
        x_hat = x_hat + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
above = np.abs(e_hist) > eps
reached = np.array([[t_est[np.flatnonzero(above[:, i, k])[-1] + 1] for k in range(3)] for i in range(n)])
C, D, m = np.array(uav_gains.C), np.array(uav_gains.D), uav_gains.m
e0 = np.abs(e_hist[0])
predicted = m / np.sqrt(C * D) * (np.arctan(np.sqrt(D / C) * e0 ** (1 / m)) - np.arctan(np.sqrt(D / C) * eps ** (1 / m)))
print(f"|e(0)| up to {e0.max(axis=0)} (x, y, θ)")
print(f"{'':6}" + "".join(f"{c + ': reached / exact':>24}" for c in bounds))
for i in range(n):
    print(f"{agent(i):<6}" + "".join(f"{reached[i, k]:>15.3f} / {predicted[i, k]:.3f}" for k in range(3)))
after = t_est >= T_s
share = reached / T[None, :]
print(f"latest per coordinate {reached.max(axis=0)} s, bounds {T.round(4)} s; reached/T from {share.min():.0%} "
      f"to {share.max():.0%}; max |x̂ − x0| after T_s: {np.abs(err_hist[after]).max():.1e}")
assert np.all(reached < T[None, :])                                   # every follower, every coordinate, before its bound
assert np.abs(reached - predicted).max() <= 3 * dt_est               # and when the scalar solution says
assert np.abs(err_hist[after]).max() < 1e-4                          # e = 0 ⇒ x̂ = x0
assert 0.5 < share.min() and share.max() < 0.95

figure, ax = plt.subplots(figsize=(8, 3.4), layout="constrained")
for k, name in enumerate(bounds):
    line, = ax.semilogy(t_est, np.abs(e_hist[:, :, k]).max(axis=1), lw=1, label=f"max_i |e_i| ({name})")
    ax.axvline(T[k], color=line.get_color(), ls="--", lw=0.8)
ax.axhline(eps, color="grey", ls=":", lw=0.8)
ax.set(xlabel="t [s]", ylabel="|e|", title="estimator alone, random start: errors and their bounds (dashed)")
ax.legend(fontsize=8)
show(figure, "estimator.png")

# %% [markdown]
# The bound holds with room to spare here. The worst case $|e_0| \to \infty$ takes exactly $T$, and
# starts of this size need 53–90 % of it.
#
# ## 3. The design: what is certified, what is only estimated, and why
#
# Nothing is synthesised, since the problem carries every gain. The design checks each hypothesis
# the paper states, with its values: the graph (Assumption 2, Lemma 2), the UGV block, the offsets
# farther apart than $R_{in}$ (Assumption 4), the RPF's radii and the start, the exponents, the gains
# and the leader's bounds (Assumptions 1, 3). It then writes a certificate, which is verified
# independently.
#
# **Bounds:** the estimator's times $T_x, T_y, T_\theta$ and $T_s = 3.1416$ s (rounded up). They rest
# on li2025's Lemma 1, which the paper cites and the toolbox does not re-derive (an assumption says so).
#
# **Estimates, not guarantees, each with its reason:**
# - `uav_tracking_time` (no value): Theorem 2 is proved with LaSalle's invariance principle: $\dot V_2 \le 0$
#   gives convergence as $t \to \infty$, not a time.
# - `ugv_formation_time`: Theorem 3's number is computed and stated, but it is not a bound. Lemma 3 with the
#   exponents $(p_2+1)/2$, $(q_2+1)/2$ that (58)–(62) actually give yields 14.34 s (with $\varpi = 0.5$,
#   ours). The printed formula uses $p_2$, $q_2$ and gives half of that, 7.17 s. Neither is proved:
#   $\zeta$ holds a state, and the adaptation error is assumed bounded; the record lists five reasons.
# - `min_distance_guarantee` ($R_{in}$, the paper's claim): the RPF keeps the UGVs apart only if $g_i$ stays finite, and that
#   needs the unproved boundedness too.

# %%
spec = formation_uav_ugv.FormationUavUgvSpec.from_dict(tomllib.loads(example_text("formation-uav-ugv")))
outcome = formation_uav_ugv.run(spec)
analysis, certificate = outcome.analysis, outcome.certificate
print("paper problem:", spec.is_paper_problem, "| status:", analysis.status)
print(f"{'condition':<21}{'verdict':<8}values")
for c in analysis.conditions:
    values = ", ".join(f"{k} = {v:.6g}" if isinstance(v, float) else f"{k} = {v}" for k, v in c.values.items()
                       if not isinstance(v, dict))
    print(f"{c.name:<21}{c.verdict:<8}{values[:110]}")
report = verify(certificate)
print("\nverify:", report.verdict.value)
print("bounds:", certificate.bounds)
print("estimates:", {k: e["value"] for k, e in certificate.estimates.items()})
t3 = analysis.theorem3
print(f"Theorem 3 (unproved): α = {t3['alpha']:.4f}, β = {t3['beta']:.4f}, ϖ = {t3['varpi']}: "
      f"{t3['t_max_unproved']:.3f} s; the printed formula {t3['t_printed_formula']:.3f} s; proved = {t3['proved']}")
for reason in t3["reasons"]:
    print("  ", reason[:140] + ("…" if len(reason) > 140 else ""))
print("UAVs:", analysis.uav["reason"][:120] + "…")
print("distance:", analysis.collision["reason"][:120] + "…")
assert analysis.certified and all(c.holds for c in analysis.conditions) and report.verdict.value == "VERIFIED"
assert certificate.bounds["estimator_time"] == 3.1416 and T_s <= certificate.bounds["estimator_time"]
assert set(certificate.estimates) == {"uav_tracking_time", "ugv_formation_time", "min_distance_guarantee"}
assert not set(certificate.estimates) & set(certificate.bounds)
assert certificate.estimates["ugv_formation_time"]["value"] == t3["t_max_unproved"]
assert round(t3["t_max_unproved"], 2) == 14.34 and round(t3["t_printed_formula"], 2) == 7.17 and not t3["proved"]
assert math.isclose(t3["t_max_unproved"], 2 * t3["t_printed_formula"], rel_tol=1e-12) and len(t3["reasons"]) == 5

# %% [markdown]
# The verifier recomputes everything from the certificate's `problem`. Stating Theorem 3's number as
# the UGVs' formation time is refuted:

# %%
claimed = certificate.replace(bounds={**certificate.bounds, "ugv_formation_time": round(t3["t_max_unproved"], 3)})
claimed_report = verify(claimed)
print(f"ugv_formation_time stated as {round(t3['t_max_unproved'], 3)} s: {claimed_report.verdict.value} — "
      f"{claimed_report.message[:120]}")
assert claimed_report.verdict.value == "REFUTED" and "bounds.ugv_formation_time" in claimed_report.message

# %% [markdown]
# ## 4. The closed loop: 60 s, both UGV controllers
#
# One run holds the estimator, the six UAVs and two copies of the three UGVs: one under the paper's
# law (49)–(51), `proposed`, and one under ref. [11]'s, `baseline` (the same manifold and robust term,
# without the attack estimate $\hat\phi$). The step is 5 ms (RK4) and the record every 0.1 s. The
# paper's horizon is 150 s; we run 60 s.
#
# A UGV's formation error is $\varepsilon_i = x_{gi} - x_0 - \Delta_i$. Its convergence time per axis
# is the last time $\max_i|\varepsilon_{i,\text{axis}}|$ is above 0.1 m. The residual is the largest
# $|\varepsilon|$ over the last tenth of the run.

# %%
run = simulate_formation(problem, t_end=60.0, dt=5e-3, record_every=20)
metrics = formation_metrics(run)
ugv = metrics["ugv"]
print(f"simulated {run.t[-1]:g} s at dt = {run.dt:g} s in {run.wall_time:.1f} s; diverged: {run.diverged}")


def shown(value, digits=1):
    return "never above" if value == 0.0 else "—" if value is None else f"{value:.{digits}f}"


print(f"{'controller':<11}{'t_x (0.1 m)':>12}{'t_y (0.1 m)':>13}{'residual x, y [m]':>20}{'min distance':>15}"
      f"{'at':>7}{'saturated':>11}{'max |u|':>9}")
for name, u in ugv.items():
    times, residual = u["formation_convergence_time"]["0.1"], u["residual_error"]
    print(f"{name:<11}{shown(times['x']):>12}{shown(times['y']):>13}{residual['x']:>11.3f}, {residual['y']:.3f}"
          f"{u['min_ugv_distance']:>13.2f} m{u['min_ugv_distance_time']:>6.1f}s{u['saturated_share']:>11.1%}"
          f"{u['largest_command']:>9.2f}")
print(f"R_in = {R_in:g} m, ū = {ugv_gains.saturation:g}; '—': still above 0.1 m at {run.t[-1]:g} s")
print("paper (circle):", PAPER_TIMES["circle"])
est_times = metrics["uav"]["estimator_convergence_time"]
print(f"estimator in the loop: |x̂ − x0| below 1e-3 from {est_times} s (T_s = {T_s:.4f} s)")
proposed, baseline = ugv["proposed"], ugv["baseline"]
assert not run.diverged and all(record.stopped_at is None for record in run.ugv.values())
assert all(u["min_ugv_distance"] > R_in and u["collision_free"] for u in ugv.values())   # the default start: no collision
assert 45.0 < proposed["formation_convergence_time"]["0.1"]["x"] < 60.0
assert proposed["formation_convergence_time"]["0.1"]["y"] == 0.0                        # y never above 0.1 m
assert baseline["formation_convergence_time"]["0.1"] == {"x": None, "y": None}
assert max(baseline["residual_error"].values()) > 10 * max(proposed["residual_error"].values())
assert max(proposed["residual_error"].values()) < 0.1
assert all(u["saturated_share"] == 0.0 and u["largest_command"] < ugv_gains.saturation for u in ugv.values())
assert all(v is not None and v < T_s for v in est_times.values())
offsets_g = np.array(problem.ugv_offsets)
eps_ugv = {name: record.positions - run.leader[:, None, :2] - offsets_g[None] for name, record in run.ugv.items()}
k30 = np.searchsorted(run.t, 30.0)
shape30, common30 = np.ptp(eps_ugv["proposed"][k30], axis=0), eps_ugv["proposed"][k30].mean(axis=0)
swing = np.abs(eps_ugv["baseline"][run.t >= 30.0]).max(axis=(1, 2))
print(f"proposed at 30 s: spread of ε over the UGVs {shape30} m (the triangle's shape), common offset {common30} m")
print(f"baseline from 30 s on: max_i |ε_i| between {swing.min():.2f} and {swing.max():.2f} m")
assert shape30.max() < 0.05 and common30[0] > 2.0                  # shape right, the whole triangle still 3 m off on x
assert swing.min() > 0.5
display(Image(filename=str(plot_top_view(run, out / "top_view.png", controller="proposed"))))
display(Image(filename=str(plot_ugv_errors(run, out / "ugv_errors.png"))))

# %% [markdown]
# **What the run shows.** The proposed controller brings the triangle within 0.1 m on the $x$ axis at
# about 51 s. On the $y$ axis no UGV is ever 0.1 m off: in our reading of Table 1 the start's errors
# are all on $x$ (UGV1, 4 m). The shape comes first: UGVs 2 and 3 move towards UGV1, rather than
# UGV1 towards its slot. By 30 s the shape is right to 2 cm, but the whole triangle is 3 m off on $x$,
# and the last 20 s go to removing that common offset. A common offset $c\mathbf 1$ appears in
# $e_1 = H_g(\cdot)$ only as $b\,c$, at the pinned UGV1 alone. Over the last 6 s the residual is
# 0.02 m, against the paper's "about 0.1".
#
# The baseline, without $\hat\phi$, does not settle within 60 s. Under the attack
# $0.5\sin(x + \dot x)$ its largest error swings between 0.55 and 2.2 m from 30 s on, with a residual
# of 1.5 m on $x$ and 1.0 m on $y$. No pair comes closer than 3.9 m ($R_{in} = 3$) in either copy.
# Neither controller ever saturates from this start: the largest commands are 3.9 and 2.1, against
# $\bar u = 5$ (ours; the paper prints none).
#
# **Against the paper** (§5.1–5.2, circle): the proposed law converges in about 72–75 s, and the
# baseline in 95 s. In the straight-line experiment the times are 70/80 s and 108/120 s. Our ordering
# is the same: the proposed law is faster, and the baseline has not converged by 60 s. Our horizon is
# shorter than the paper's 95–120 s, so we cannot say whether, or when, the baseline would converge.
# The numbers cannot be compared one to one either: the graph, the leader and $\bar u$ are ours.
#
# ## 5. Finding: Table 3's $K_2 = 6$ read as $g_2$ puts $s = 0$ out of reach
#
# The manifold is $s = K_1\tanh(e_2) + g_i\,\mathrm{sig}^{\mu_1}(e_1) + g_2 h(e_1)$, with $g_2$ the
# only gain of (38) without a printed value, and $K_2 = 6$ the only unused one in Table 3. Since
# $|K_1\tanh(e_2)| < K_1$, $s = 0$ can be reached only where
# $|g_i\,\mathrm{sig}^{\mu_1}(e_1) + g_2 h(e_1)| < K_1 = 8$ on each axis. $e_1 = H_g(x - x_0 - \Delta)$
# weights the start's errors by the graph: UGV1's 4 m becomes $|e_1| = 12$ (24 in the printed order).
# The largest $|e_1|$ from which $s = 0$ is reachable solves
# $g_0|e|^{\mu_1} + g_2|e|^{\mu_2} = K_1$.

# %%
def position_part(g2, start):
    """max over UGVs and axes of |g_i sig^μ1(e1) + g2 h(e1)| at t = 0, from the start `start`."""
    p = LiProblem.from_dict({"ugv": {"g2": g2}, "initial": {"ugv_positions": [list(r) for r in start]}})
    _, signals = UgvLaw(p).command(0.0, p.ugv_positions, p.ugv_velocities, np.zeros((N_UGV, 3)))
    return float(np.abs(signals.s - p.ugv.K1 * np.tanh(signals.e2)).max()), float(np.abs(signals.e1).max())


K1, g0, mu1, mu2 = ugv_gains.K1, ugv_gains.g0, ugv_gains.mu1, ugv_gains.mu2
reach = {g2: brentq(lambda e: g0 * e ** mu1 + g2 * e ** mu2 - K1, ugv_gains.delta, 1e3) for g2 in (6.0, 1.0)}
parts = {}
for label, start_rows in (("our start", problem.ugv_positions), ("printed order", LI2025_TABLE1_ORDER.ugv_positions)):
    for g2 in (6.0, ugv_gains.g2):
        parts[label, g2], e1_max = position_part(g2, start_rows)
        print(f"{label:<14} g2 = {g2:g}: max|e1(0)| = {e1_max:4.1f}, |g sig^μ1(e1) + g2 h(e1)| = {parts[label, g2]:6.2f}"
              f"  {'>' if parts[label, g2] > K1 else '<'} K1 = {K1:g};  reachable for |e1| < {reach[g2]:.2f}")
assert parts["our start", 6.0] > 2 * K1 and parts["printed order", 6.0] > 2.5 * K1
assert parts["our start", 1.0] < 0.5 * K1 and parts["printed order", 1.0] < K1
assert reach[6.0] < 2.1 < 12.0 < reach[1.0]

# %% [markdown]
# With $g_2 = 6$ the start is far outside the reachable band ($|e_1| < 2.05$), so (49) cannot
# reach the manifold from here. It drives $e_2$ up instead, through the factor $\cosh^2(e_2)$ in $u$.
# With our $g_2 = 1$ the band reaches $|e_1| \approx 48$, and the start is well inside. A 6 s run with
# $g_2 = 6$ from our start shows the consequence:

# %%
run6 = simulate_formation(LiProblem.from_dict({"ugv": {"g2": 6.0}}), t_end=6.0, dt=5e-3, record_every=20)
metrics6 = formation_metrics(run6)
first6 = run.t <= 6.0 + 1e-9
for name in ("proposed", "baseline"):
    m6 = metrics6["ugv"][name]
    ours = np.abs(run.ugv[name].commands[first6])
    print(f"{name:<9} g2 = 6: saturated {m6['saturated_share']:.0%} of the records, max |u| = {m6['largest_command']:.2g}, "
          f"|ε| at 6 s = {m6['final_formation_error']:.2f} m  |  g2 = 1 over the same 6 s: saturated "
          f"{np.mean(np.any(ours >= ugv_gains.saturation, axis=(1, 2))):.0%}, max |u| = {ours.max():.2f}")
    assert m6["saturated_share"] > 0.9 and m6["largest_command"] > 1e3 and ours.max() < ugv_gains.saturation
assert not run6.diverged
printed6 = LiProblem.from_dict({"ugv": {"g2": 6.0},
                                "initial": {"ugv_positions": [list(r) for r in LI2025_TABLE1_ORDER.ugv_positions]}})
run6_t1 = simulate_formation(printed6, t_end=2.0, dt=5e-3, record_every=20)
stops6 = {name: record.stopped_at for name, record in run6_t1.ugv.items()}
print("g2 = 6 from the printed order (2 s): a pair reaches R_in, controllers stopped at", stops6, "s")
assert all(t is not None and t < 2.0 for t in stops6.values())

# %% [markdown]
# With $g_2 = 6$ both controllers saturate at nearly every record, and the unsaturated command
# reaches about $10^6$. After 6 s the formation error is still metres. From the printed order
# (§6), $g_2 = 6$ brings a pair to $R_{in}$ within 1.5 s, under both controllers. $g_2 = 1$ is ours.
# It is the value that puts Table 1's start within reach of $s = 0$, not one the text supports.
#
# ## 6. Finding: the RPF has no repulsive direction, and Table 1's printed order collides
#
# The RPF enters (38) only as a scalar: $g_i = g_0 + \sum_j J_{ij}$ multiplies
# $\mathrm{sig}^{\mu_1}(e_1)$. On $s = 0$, $K_1\tanh(e_2) = -(g_i\,\mathrm{sig}^{\mu_1}(e_1) + g_2 h(e_1))$,
# so axis by axis the velocity error $e_2$ the manifold asks for has the sign of $-e_1$: towards the
# slot (in $H_g$'s weighting), whatever the other UGVs do. A growing $J$ only makes it stronger.
# In the printed order UGV2's slot lies behind UGV3, so near UGV3 the RPF speeds UGV2 up *towards*
# it.
#
# We run both controllers for 11 s from the printed order. When a pair reaches $R_{in}$, $J$ is
# infinite and the command is no longer finite. The loop then stops that controller, freezes its
# UGVs (`stopped_at`), and runs the other on.

# %%
run_t1 = simulate_formation(LI2025_TABLE1_ORDER, t_end=11.0, dt=5e-3, record_every=20)
metrics_t1 = formation_metrics(run_t1)
pairs = ((0, 1), (0, 2), (1, 2))
law = UgvLaw(LI2025_TABLE1_ORDER)
alignment, closest, closing, g_last = {}, {}, {}, {}
for name, record in run_t1.ugv.items():
    live = run_t1.t < (record.stopped_at if record.stopped_at is not None else np.inf)
    x, v = record.positions[live], record.velocities[live]
    distance = {p: np.linalg.norm(x[:, p[0]] - x[:, p[1]], axis=-1) for p in pairs}
    closest[name] = min(pairs, key=lambda p: distance[p].min())
    signals = [law.command(float(t), x[k], v[k], record.adaptive[live][k])[1] for k, t in enumerate(run_t1.t[live])]
    e1_2 = np.array([s.e1[1] for s in signals])                           # UGV2's e1
    towards_3 = (x[:, 2] - x[:, 1]) / distance[(1, 2)][:, None]
    alignment[name] = np.sum(-e1_2 * towards_3, axis=1) / np.linalg.norm(e1_2, axis=1)
    g_last[name] = signals[-1].g
    closing[name] = -np.sum((x[:, 1] - x[:, 2]) * (v[:, 1] - v[:, 2]), axis=1) / distance[(1, 2)]
    print(f"{name}: stopped at {record.stopped_at} s; smallest distance per pair up to then: "
          + ", ".join(f"UGV{i + 1}–UGV{j + 1} {distance[(i, j)].min():.3f} m" for i, j in pairs))
    print(f"   cos(−e1 of UGV2, direction to UGV3) in [{alignment[name].min():.3f}, {alignment[name].max():.3f}] "
          f"(at most {np.degrees(np.arccos(alignment[name].min())):.0f}° apart); closing speed of UGVs 2–3: median "
          f"{np.median(closing[name]):.2f} m/s, {closing[name][-1]:.2f} m/s at {run_t1.t[live][-1]:.1f} s; "
          f"g_i at that record {g_last[name]}")
stop_b, stop_p = run_t1.ugv["baseline"].stopped_at, run_t1.ugv["proposed"].stopped_at
assert not run_t1.diverged
assert stop_b is not None and 6.0 < stop_b < 9.0 and stop_p is not None and 9.0 < stop_p < 11.0
assert closest == {"baseline": (1, 2), "proposed": (1, 2)}               # UGVs 2 and 3, the head-on pair
assert all(c.min() > 0.95 for c in alignment.values())                   # the manifold steers UGV2 at UGV3
assert all(not metrics_t1["ugv"][name]["collision_free"] for name in run_t1.ugv)
assert np.all(g_last["baseline"][1:] > 100 * g0) and closing["baseline"][-1] > 3 * np.median(closing["baseline"])
display(Image(filename=str(plot_ugv_distances(run_t1, out / "distances_table1_order.png"))))

# %% [markdown]
# Both controllers reach $R_{in}$: the baseline at about 7.5 s and the proposed one at about 10.5 s.
# After each stop the lines are flat, because that controller's UGVs are frozen. Throughout, the
# direction of $-e_1$ for UGV2 is within 17° of the direction to UGV3 (10° for the proposed law). In
# the baseline's last record before the stop, $g_2$ and $g_3$ are about $1400\,g_0$, and the pair closes
# at 3.3 m/s instead of its median 0.76 m/s. The RPF, meant to repel, speeds the collision up. The
# proposed controller gets there later, closing more slowly (median 0.49 m/s). A repulsive term
# needs a direction, such as the gradient $\nabla_{x_i}J_{ij}$ in the control law, and (38) has none.
# So the printed order is not a start this law can handle, which is one more reason to read the UGV
# rows in slot order.
#
# ## 7. Finding: the UAVs' formation speed hangs on $\mu_4$, which Table 2 does not print
#
# Theorem 2 gives only $\dot V_2 \le 0$ and convergence by LaSalle's principle, with no rate. Within
# a few seconds $\mu_1 = 18$ removes the along-track error $x_e$, and the heading error $\theta_e$
# is small. What is left is the cross-track error $y_e$, and the only thing that removes it is the
# heading term of (34). Once $\dot\theta_e \approx 0$, the heading settles where
# $\mu_3\,\mathrm{sig}^{\mu_4}(\theta_e) = -\mu_2 \hat v\, y_e\,\mathrm{sinc}\,\theta_e/(1 + x_e^2 + y_e^2)$, i.e.
# $|\theta_e^*| = \bigl(\mu_2\hat v|y_e|/(\mu_3(1 + x_e^2 + y_e^2))\bigr)^{1/\mu_4}$, and the cross-track
# error moves at $\dot y_e \approx \hat v\sin\theta_e^*$. With Table 2's small $\mu_2\hat v/\mu_3 = 0.067$
# the exponent $1/\mu_4$ decides: for $\mu_4 < 1$ the drift is algebraic in $y_e$ (it stalls), at
# $\mu_4 = 1$ exponential with rate $\mu_2\hat v^2/\mu_3 = 0.033$ 1/s near the slot (and much slower
# far from it), and for $\mu_4 > 1$ the reduced dynamics $\dot y_e = -\hat v\sin\theta_e^*(y_e)$ reach
# 0 in finite time. $\mu_4 > 1$ is also the only range in which the heading loop alone,
# $\dot\theta_e = -\mu_3\,\mathrm{sig}^{\mu_4}(\theta_e)$, reaches $|\theta_e| \le 1$ within a time bounded
# over all starts, $1/(\mu_3(\mu_4 - 1))$, which is what the paper's "fixed time" asks of it. So our
# $\mu_4 = 2$.
#
# The run of §4 shows the start of that. To see it to the end, the six UAVs alone for 150 s (RK4 on
# the shared engine, 50 ms), with the estimator replaced by its output after $T_s$ (the exact leader; the estimator's
# transient does not change the outcome, docs/reconstruction/li2025.md), for three values of $\mu_4$:

# %%
display(Image(filename=str(plot_uav_errors(run, out / "uav_errors.png", bound=T_s))))
offsets_a = np.array(problem.uav_offsets)
uav_at_60 = np.linalg.norm(run.uav_positions[-1, :, :2] - run.leader[-1, :2] - offsets_a[:, :2], axis=-1)
print(f"§4's loop at {run.t[-1]:g} s: UAVs {uav_at_60} m from their slots")

MU4_VALUES, DT_UAV, T_UAV = (0.5, 1.0, uav_gains.mu4), 0.05, 150.0
leader = problem.leader
disturbance = SinusoidBank(list(problem.uav_disturbance))


def uav_rates(t, x):
    """(ṗ, θ̇) of the six UAVs under (33)–(34), one batch row per μ4; x (len(MU4_VALUES), 6, 4)."""
    reference = leader.state(t)[:3]
    pitch = pitch_profile(t, uav_gains.pitch_amplitude, uav_gains.pitch_time)
    rates = np.empty_like(x)
    for k, mu4 in enumerate(MU4_VALUES):
        errors_k = local_errors(x[k, :, :2], x[k, :, 3], reference, offsets_a)
        v, w = formation_law(errors_k, leader.speed, leader.turn_rate, mu1=uav_gains.mu1, mu2=uav_gains.mu2,
                             mu3=uav_gains.mu3, mu4=mu4)
        rates[k, :, :3], rates[k, :, 3] = uav_kinematics(x[k, :, :3], x[k, :, 3], v + disturbance(t), w, pitch)
    return rates


x_uav = np.zeros((len(MU4_VALUES), N_UAV, 4))
x_uav[..., :3], x_uav[..., 3] = problem.uav_positions, problem.uav_headings
shape = x_uav.shape
uav_run = simulate(lambda t, x, lookup: uav_rates(t, x.reshape(shape)).ravel(), x_uav.ravel(),
                   options=SimulationOptions(dt=DT_UAV, t_end=T_UAV, record_every=4))
t_uav = uav_run.t
positions = uav_run.x.reshape(len(t_uav), *shape)[..., :2]                     # (K, len(MU4_VALUES), 6, 2)
dist_uav = np.linalg.norm(positions - leader.state(t_uav)[:2].T[:, None, None, :] - offsets_a[:, :2], axis=-1)
worst = dist_uav.max(axis=2)
reached = {mu4: (float(t_uav[np.flatnonzero(worst[:, k] > 0.5)[-1] + 1]) if worst[-1, k] <= 0.5 else None)
           for k, mu4 in enumerate(MU4_VALUES)}
print(f"{'μ4':>5}{'UAV errors at 60 s [m]':>42}{'at 150 s [m]':>42}{'all within 0.5 m from':>24}")
k60 = np.searchsorted(t_uav, 60.0)
for k, mu4 in enumerate(MU4_VALUES):
    print(f"{mu4:>5g}{np.array2string(dist_uav[k60, k], precision=2):>42}"
          f"{np.array2string(dist_uav[-1, k], precision=3):>42}{shown(reached[mu4]):>22} s")
figure, ax = plt.subplots(figsize=(7.5, 3.6), layout="constrained")
for k, mu4 in enumerate(MU4_VALUES):
    ax.semilogy(t_uav, worst[:, k], label=f"μ4 = {mu4:g}")
ax.axhline(0.5, color="grey", lw=0.6, ls="--")
ax.set(xlabel="t [s]", ylabel="max_i ‖p_i − x0 − σ_i‖ [m]", title="UAVs alone, exact leader, Table 2's μ1–μ3")
ax.legend(fontsize=8)
show(figure, "uav_mu4.png")
assert uav_gains.mu4 == 2.0
assert np.all(dist_uav[-1, 0] > 0.5) and np.all(dist_uav[-1, 1] > 0.5)      # μ4 ≤ 1: still metres off at 150 s
assert np.all(dist_uav[-1, 2] < 0.1) and reached[2.0] is not None and 60.0 < reached[2.0] < 100.0
assert np.all(uav_at_60 < dist_uav[0, 2])                                    # the loop's UAVs are on their way

# %% [markdown]
# With $\mu_4 \le 1$ the UAVs are still metres from their slots after 150 s: the log term of $V_2$
# weakens the heading correction while $y_e$ is large, and $1/\mu_4 \ge 1$ makes it vanish near the
# slot at least linearly. With $\mu_4 = 2$ every UAV is within 0.5 m by about 76 s and within 4 cm at
# 150 s. The residual is a slowly damped cross-track oscillation: near $\theta_e = 0$ the damping
# $\mu_3|\theta_e|^{\mu_4}$ vanishes faster than the coupling $\mu_2\hat v y_e$. None of this is a bound:
# Theorem 2 gives none, and the certificate states none for the UAVs. Which $\mu_4$ the paper used
# we cannot tell; the text says the UAVs "rapidly overcame the initial errors" (its figures are not in
# the text), which no $\mu_4 \le 1$ gives with the printed $\mu_1$–$\mu_3$ from this start.
#
# ## 8. What is guaranteed, and what is only measured
#
# **Guaranteed** (certificate, verified): every hypothesis the paper states holds for §5.1 with our
# readings and choices (graph, leader, UAV offsets, $m = 2$, $\mu_4 = 2$, $g_2 = 1$, $\bar u = 5$,
# $\mu_g$, $\delta$, $\varpi$). Every follower's estimate of the leader's $x, y, \theta$ is exact by
# $T_x, T_y, T_\theta = 2.57, 3.14, 1.93$ s, so by $T_s = 3.1416$ s, from any start. Nothing else is
# stated. The UAVs' tracking is asymptotic (Theorem 2). Theorem 3's time is not a bound: 14.34 s by
# Lemma 3 with the right exponents, 7.17 s by the printed formula, and reasons (a)–(e) against both.
# No distance between UGVs is guaranteed.
#
# **Measured only:**
# - The estimator alone, from random starts: every follower within $10^{-3}$ at 53–90 % of its bound,
#   at the times the scalar solution predicts.
# - 60 s, our start (slot order): the proposed UGV law within 0.1 m on $x$ at about 51 s and never
#   0.1 m off on $y$, with a residual of 0.02 m. The baseline has not converged by 60 s (residual
#   1.5 m). No pair comes within 3.9 m ($R_{in} = 3$), and nothing saturates. The paper reports
#   72–80 s against 95–120 s, over a longer horizon and with its own graph and leader.
# - The UAVs: in the 60 s loop, on their way (under 2 m from their slots at 60 s). Alone with the
#   exact leader for 150 s: within 0.5 m by about 76 s and 4 cm at the end with $\mu_4 = 2$; still
#   metres off with $\mu_4 \le 1$.
#
# **Findings:**
# - Table 3's $K_2 = 6$ as $g_2$ puts $s = 0$ out of reach from the start (16.8 and 23.2 > $K_1 = 8$).
#   The controller then saturates at nearly every record.
# - The RPF is only a gain on $\mathrm{sig}^{\mu_1}(e_1)$. From Table 1's printed UGV order, both
#   controllers drive UGVs 2 and 3 into each other, and the RPF speeds that up.
# - With Table 2's $\mu_1$–$\mu_3$ the UAVs' cross-track error is corrected only through
#   $\theta_e^* \propto |y_e|^{1/\mu_4}$: $\mu_4 \le 1$ stalls, $\mu_4 > 1$ converges. $\mu_4$ is not
#   printed.

# %%
elapsed = time.perf_counter() - start
print(f"notebook ran in {elapsed:.0f} s")
