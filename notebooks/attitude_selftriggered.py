# ---
# jupyter:
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Fixed-time bipartite attitude consensus with deferred constraints and self-triggered updates (wu2025)
#
# Four quadrotors F1–F4 follow a leader's attitude, or its mirror image: the factions
# $N_1 = \{F_1, F_3\}$ (with the leader) and $N_2 = \{F_2, F_4\}$ (against it). Every angle and rate must
# be inside moving, asymmetric bounds from $T^* = 3$ s on, even though several start outside. The
# inputs saturate at $\bar\epsilon = 50$. Each channel updates its command only at times it computes
# itself (the self-triggered rule (36)), with no monitoring in between. The controller is IT2-fuzzy
# adaptive backstepping in transformed coordinates: a shifting function (10) and a nonlinear
# transformation (12), the UNTF.
#
# We check every hypothesis of the theorem for §4's numbers and certify only what follows from them.
# Then we run the closed loop under three update rules and against a BLF baseline (FAETC), and
# report two findings: the gap bound (37) of the self-triggered rule fails, and with asymmetric bounds
# the antagonistic faction does not converge to $-y_0$.
# Readings of the garbled text: docs/reconstruction/wu2025.md; the baseline:
# docs/reconstruction/wu2025_faetc.md.

# %%
import tempfile
import time
import tomllib
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Image, display

from lmi_design import verify
from lmi_design.designs import attitude_selftriggered
from lmi_design.registry import example_text
from sims.wu2025_certificate import simulate_problem
from sims.wu2025_metrics import PAPER_TABLE2, attitude_metrics, untf_consensus_offset
from sims.wu2025_plant import leader_signals
from sims.wu2025_plots import plot_states
from stability.deferred_constraints import (
    ShiftingFunction,
    constraint_transform,
    constraint_transform_gradient,
    inverse_constraint_transform,
    iota_limit,
)
from stability.wu2025_example import wu2025_sigma_min
from stability.wu2025_problem import WU2025_PROBLEM

np.set_printoptions(precision=4, suppress=True)
out = Path(tempfile.mkdtemp(prefix="attitude_selftriggered_"))
start = time.perf_counter()
AXES = ("φ", "θ", "ψ")
problem = WU2025_PROBLEM
gains = problem.gains


def show(figure, name):
    """Save a pyplot figure as a PNG in the temporary folder and display it."""
    path = out / name
    figure.savefig(path, dpi=110)
    plt.close(figure)
    display(Image(filename=str(path)))


# %% [markdown]
# ## 1. The problem: §4's quadrotors, our graph, the moving bounds
#
# Figure 1 (the graph) is not in the text. We chose a graph with every property §2.1 and §4 require
# (`stability.wu2025_example`): the leader reaches F1 cooperatively and F2 antagonistically; links
# inside a faction are cooperative (+1) and links across are antagonistic (−1). The graph is
# structurally balanced with the gauge $\tau = (1, -1, 1, -1)$, and $L + B$ is nonsingular.
#
# The bounds are $\ell(t) = -\underline C(t) < L < \bar C(t) = u(t)$ with the lost minus signs restored,
# e.g. $\varphi \in (-(1.7 - 0.3\cos(\pi t/3)),\ 2.3 + 0.5\sin(\pi t))$. At $t = 0$ the printed initial
# angles put six of the twelve angles outside these bounds. The text says some start outside, and the
# deferral is there to allow it.

# %%
print("adjacency a_is (row i hears column s):")
print(np.array(problem.adjacency))
print("pinning ı_i (the leader's links):", problem.pinning)
print("factions τ:", problem.factions, "  σ_min(L + B) =", round(wu2025_sigma_min(problem.network), 6))
lower0, upper0 = problem.bounds.lower(0.0), problem.bounds.upper(0.0)     # (angle/rate, axis)
angles0 = np.array(problem.initial_angles)
outside = (angles0 <= lower0[0]) | (angles0 >= upper0[0])
print(f"\n{'':4}" + "".join(f"{a + ' bounds (t = 0)':>22}" for a in AXES))
print(f"{'':4}" + "".join(f"{f'({lower0[0, k]:.2f}, {upper0[0, k]:.2f})':>22}" for k in range(3)))
for i, row in enumerate(angles0):
    print(f"F{i + 1:<3}" + "".join(f"{x:>15.2f}{'  OUTSIDE' if outside[i, k] else '':>7}" for k, x in enumerate(row)))
print("angles outside their bounds at t = 0:", int(outside.sum()), "of 12;",
      [f"F{i + 1} {AXES[k]}" for i, k in zip(*np.nonzero(outside))])
assert outside.sum() == 6 and outside[1, 0] and angles0[1, 0] - upper0[0, 0] > 0.69  # φ_2(0) = 3 > 2.3
assert np.all(np.isin(problem.factions, (1.0, -1.0))) and problem.factions.tolist() == [1.0, -1.0, 1.0, -1.0]

# %% [markdown]
# ## 2. The deferred constraint: the shifting function $\hbar$ and the transformation $S$
#
# The controller does not work on $L$. It works on $s = \hbar(t) L$ with
# $\hbar(t) = 1 - (1 - \imath)\bigl((T^* - t)/T^*\bigr)^{n+2}$ before $T^*$ and $\hbar = 1$ after.
# Here $n = 2$, and $\hbar$ grows from $\imath$ to 1 and is $C^{n+1}$. The UNTF
# $S(s) = \bar C\underline C s / ((\bar C - s)(\underline C + s))$ is finite exactly inside
# $(-\underline C, \bar C)$ and blows up at both ends. A bounded $S$ therefore keeps $s$ inside, and from
# $T^*$ on $s = L$. This only works if $s(0) = \imath L(0)$ starts inside:
# $\imath < \min\{1, \underline C(0)/|L(0)|, \bar C(0)/|L(0)|\}$ (11). We take half of that limit per state
# (`iota_fraction = 0.5`, our choice: §4 gives no ı).

# %%
limit = iota_limit(-lower0[None], upper0[None],
                   np.stack([angles0, np.array(problem.initial_rates)], axis=1))     # (N, 2, 3)
iota = problem.iota()
print(f"iota_fraction = {gains.iota_fraction}; per follower, angles (φ, θ, ψ): limit (11) -> ı")
for i in range(problem.n_followers):
    print(f"  F{i + 1}: {limit[i, 0]} -> {iota[i, 0]}")
print("the rates start at 0: limit 1, ı =", iota[0, 1])
s0 = iota * np.stack([angles0, np.array(problem.initial_rates)], axis=1)
S0 = constraint_transform(s0, -lower0[None], upper0[None])
S0_undeferred = constraint_transform(np.stack([angles0, np.array(problem.initial_rates)], axis=1),
                                     -lower0[None], upper0[None])
print("S(ı L(0)) finite for every state:", bool(np.all(np.isfinite(S0))),
      f"(largest |S| = {np.abs(S0).max():.3f});  without the shift (ı = 1) S(L(0)) is infinite for",
      int(np.sum(~np.isfinite(S0_undeferred))), "states")
assert np.allclose(iota, gains.iota_fraction * limit, rtol=1e-12, atol=0)
assert np.all((s0 > lower0[None]) & (s0 < upper0[None])) and np.all(np.isfinite(S0))
assert np.sum(~np.isfinite(S0_undeferred)) == outside.sum()

shift = ShiftingFunction(T_star=gains.T_star, iota=float(iota[1, 0, 0]), order=2)   # F2's φ, the smallest ı
t_grid = np.linspace(0.0, 4.0, 401)
hbar = shift(t_grid)
C_low, C_up = -lower0[0, 0], upper0[0, 0]                      # φ's bounds at t = 0: (−1.4, 2.3)
s_grid = np.linspace(-C_low, C_up, 2001)[1:-1]
S_grid = constraint_transform(s_grid, C_low, C_up)
near = np.array([C_up - 1e-6, -C_low + 1e-6])
print(f"ħ(0) = {float(shift(0.0)):.4f} (F2's φ), ħ(T*) = {float(shift(gains.T_star)):.4f}, "
      f"ħ'(T*) = {float(shift.derivative(gains.T_star)):.1f}")
print(f"S at 1e-6 inside φ's bounds: S({near[0]:.6f}) = {float(constraint_transform(near[0], C_low, C_up)):.3g}, "
      f"S({near[1]:.6f}) = {float(constraint_transform(near[1], C_low, C_up)):.3g}")
assert abs(float(shift(0.0)) - iota[1, 0, 0]) < 1e-12 and float(shift(gains.T_star)) == 1.0
assert np.all(np.diff(hbar) >= 0) and np.all(hbar[t_grid >= gains.T_star] == 1.0)
assert constraint_transform(near[0], C_low, C_up) > 1e6 and constraint_transform(near[1], C_low, C_up) < -1e6
assert np.all(np.diff(S_grid) > 0) and np.all(np.isfinite(S_grid))

figure, (left, right) = plt.subplots(1, 2, figsize=(10, 3.6), layout="constrained")
for value in sorted({float(v) for v in iota[:, 0].ravel()}):
    left.plot(t_grid, ShiftingFunction(T_star=gains.T_star, iota=value, order=2)(t_grid), lw=1, label=f"ı = {value:.3f}")
left.axvline(gains.T_star, color="grey", lw=0.6)
left.set(xlabel="t [s]", ylabel=r"$\hbar(t)$", title="shifting function (10), n = 2 (the angles' ı)")
left.legend(fontsize=7)
right.plot(s_grid, S_grid, lw=1.2)
right.plot(s_grid, s_grid, "k:", lw=0.8, label="S = s")
for bound in (-C_low, C_up):
    right.axvline(bound, color="grey", ls="--", lw=0.8)
right.set(xlabel="s", ylabel="S(s)", ylim=(-20, 20), title=f"UNTF (12) for φ's bounds at t = 0: ({-C_low:g}, {C_up:g})")
right.legend(fontsize=7)
show(figure, "shift_and_transform.png")

# %% [markdown]
# ## 3. The design: the theorem's hypotheses, and why `t_max` is an estimate, not a bound
#
# Nothing is synthesised: the problem carries every gain. The design checks each hypothesis of the
# theorem with its values: the graph (Assumption 1), structural balance, the leader inside its
# bounds (Assumption 2, on a 1 ms grid of the 20 s horizon and by the guaranteed extremes), the
# exponents, $T^* \le T$, ı below (11), the self-triggering gains and the saturation. It then writes
# a certificate that is verified independently.
#
# The only bound the certificate states is the self-triggered interval's upper bound
# $(g + \bar g)/\digamma$. This holds for the rule (36) itself: $|\tanh| < 1$, and no Lyapunov step
# enters. Lemma 1's $t_{\max}$ is computed and stated under `estimates` (numbers that are not
# guarantees, each with its reason), never under `bounds`. It is about $2.7\cdot10^4$ s: $Q_1 = \min\{2^c b_1, 2^c j_1, d\Lambda/2, d_{21}\} = 0.02$
# (from $d_{21}$), and $1 - c = 4/1001$ sits in the denominator. It is not a bound for this
# controller, for four reasons: (a) step 1 drops a coupling term, (b) the gap bound (37) is not
# guaranteed (§5 shows it failing), (c) $\Lambda$ is not printed, and (d) the residual set has an
# unknown size.

# %%
spec = attitude_selftriggered.AttitudeSelftriggeredSpec.from_dict(tomllib.loads(example_text("attitude-selftriggered")))
outcome = attitude_selftriggered.run(spec)
analysis, certificate = outcome.analysis, outcome.certificate
print("paper problem:", spec.is_paper_problem, "| status:", analysis.status)
print(f"{'condition':<22}{'verdict':<8}values")
for c in analysis.conditions:
    values = ", ".join(f"{k} = {v:.6g}" if isinstance(v, float) else f"{k} = {v}" for k, v in c.values.items())
    print(f"{c.name:<22}{c.verdict:<8}{values[:110]}")
report = verify(certificate)
print("\nverify:", report.verdict.value)
print("bounds:", certificate.bounds)
print("estimates:", {k: e["value"] for k, e in certificate.estimates.items()})
lemma1 = analysis.lemma1
print(f"Lemma 1 (unproved): Q1 = {lemma1['Q1']:.4g} (terms {dict((k, round(v, 4)) for k, v in lemma1['Q1_terms'].items())}),"
      f" Q2 = {lemma1['Q2']:.4g}, t_max = {lemma1['t_max_lemma1_unproved']:.1f} s, proved = {lemma1['proved']}")
for reason in lemma1["reasons"]:
    print("  ", reason[:150] + ("…" if len(reason) > 150 else ""))
assert analysis.certified and all(c.holds for c in analysis.conditions) and report.verdict.value == "VERIFIED"
assert set(certificate.bounds) == {"trigger_interval_max"}
assert certificate.estimates["t_max"]["value"] == lemma1["t_max_lemma1_unproved"]
assert certificate.estimates["constraints_from"]["value"] == gains.T_star
assert certificate.bounds["trigger_interval_max"] >= (gains.g + gains.g_bar) / gains.Fv
assert 2.7e4 < lemma1["t_max_lemma1_unproved"] < 2.72e4 and lemma1["proved"] is False and len(lemma1["reasons"]) == 4
assert lemma1["Q1"] == gains.d21

# %% [markdown]
# The verifier recomputes every number from the certificate's `problem` alone. Stating Lemma 1's
# number as a bound, or changing a gain, is refuted:

# %%
claimed = certificate.replace(bounds={**certificate.bounds, "t_max": round(lemma1["t_max_lemma1_unproved"], 1)})
edited = certificate.replace(gains={**certificate.gains, "Fv": 5.0})
for label, tampered in (("t_max stated as a bound", claimed), ("gains.Fv changed to 5", edited)):
    tampered_report = verify(tampered)
    print(f"{label}: {tampered_report.verdict.value} — {tampered_report.message[:120]}")
    assert tampered_report.verdict.value == "REFUTED"
assert "bounds.t_max" in verify(claimed).message and "gains.Fv" in verify(edited).message

# %% [markdown]
# ## 4. The closed loop
#
# The proposed law runs under three update rules, as one batch on the same 1 ms RK4 grid: `stm`, the
# self-triggered rule (36); `etm`, a relative-threshold event trigger ($\delta = 0.1$,
# $m_1 = g + \bar g$: our parameters, since ref. [44]'s are not given); and `ttm`, an update at every
# step. Next to them runs our FAETC variant (BLF backstepping in the original coordinates with its
# own event trigger). The paper's horizon is 20 s; we run 6 s here, which is enough for $T = 3$ s
# and the start of the steady state.

# %%
run = simulate_problem(problem, t_end=6.0)
metrics = attitude_metrics(run)
schemes = metrics["schemes"]
print(f"simulated {run.t[-1]:g} s at dt = {run.dt:g} s in {run.wall_time:.1f} s; diverged: {run.diverged}")
print(f"{'scheme':<7}{'violation at 0':>15}{'after T':>10}{'final |e|':>11}{'|e| < 0.1 from':>16}{'final |β|':>11}")
for name, m in schemes.items():
    print(f"{name:<7}{m['max_constraint_violation_at_start']:>15.3f}{m['max_constraint_violation_after_T']:>10.3f}"
          f"{m['final_bipartite_error']:>11.3f}{str(m['bipartite_convergence_time_0.1'] and round(m['bipartite_convergence_time_0.1'], 2)):>16}"
          f"{m['final_beta1']:>11.3f}")
display(Image(filename=str(plot_states(run, out / "angles.png", order=0, scheme="stm"))))
stm = schemes["stm"]
assert not run.diverged
assert stm["max_constraint_violation_at_start"] > 0.69 and stm["max_constraint_violation_after_T"] <= 0.0
assert all(m["max_constraint_violation_after_T"] <= 0.0 for m in schemes.values())

# %% [markdown]
# The violation is $\max(L - u, \ell - L)$ over every angle and rate, so $\le 0$ means every state is
# inside. At $t = 0$ it is 0.7 ($\varphi_2$), and from $T$ on every state stays about 1 rad inside,
# under every scheme. The baseline meets the constraints too: it does not try to hold the states
# inside bounds, and here it simply never gets near them.
#
# What a user flies is the original-coordinate bipartite error $e_i = L_i - \tau_i y_0$: the same
# measure for every law. ($\beta$ lives in each law's own coordinates.) After about 3.4 s the
# proposed law keeps $\max|e|$ below 0.1 rad; the baseline does not, within 6 s.

# %%
y0 = leader_signals(problem.leader, run.t)[0].T                       # (K, 3)
tau = problem.factions
figure, ax = plt.subplots(figsize=(9, 3.4), layout="constrained")
for name, scheme in run.schemes.items():
    error = scheme.angles - tau[None, :, None] * y0[:, None, :]
    ax.semilogy(run.t, np.abs(error).max(axis=(1, 2)), lw=1, label=name)
ax.axhline(0.1, color="grey", ls=":", lw=0.8)
ax.axvline(gains.T, color="grey", lw=0.6)
ax.set(xlabel="t [s]", ylabel=r"$\max_{i,\alpha}|L_{i\alpha} - \tau_i y_{0\alpha}|$ [rad]",
       title="bipartite error in the original coordinates")
ax.legend(fontsize=8)
show(figure, "bipartite_error.png")
assert stm["bipartite_convergence_time_0.1"] is not None and stm["final_bipartite_error"] < 0.1
assert schemes["faetc"]["final_bipartite_error"] > 2 * stm["final_bipartite_error"]

# %% [markdown]
# ### Executions: self-triggered against time-triggered, and the paper's Table 2
#
# The data transmission rate is $\mathrm{DTR} = J_{i\alpha}/N_{\mathrm{TTM}}$, with $N_{\mathrm{TTM}}$ the
# time-triggered count ($t_{\mathrm{end}}/dt + 1$). The paper's counts are for 20 s and ours for 6 s,
# so we compare rates, not counts. Our 6 s contain the 3 s transient in a larger share than the
# paper's 20 s, so we also give our rate after $T$.

# %%
n_ttm = stm["time_triggered_count"]
after = int(round((run.t[-1] - gains.T) / run.dt)) + 1
labels = [f"J{i + 1}{a + 1}" for i in range(4) for a in range(3)]
print(f"executions per channel ({run.t[-1]:g} s; time-triggered {n_ttm} each):")
print(f"{'':<8}" + "".join(f"{x:>7}" for x in labels) + f"{'total':>8}")
for name in ("ttm", "etm", "stm", "faetc"):
    counts = np.ravel(schemes[name]["executions"])
    print(f"{name:<8}" + "".join(f"{x:>7d}" for x in counts) + f"{counts.sum():>8d}")
share = stm["updates_total"] / schemes["ttm"]["updates_total"]
print(f"stm uses {share:.1%} of ttm's updates")
paper_dtr = {name: np.ravel(PAPER_TABLE2[name]) / 20001 for name in ("etm", "stm")}
ours_dtr = {name: np.ravel(schemes[name]["dtr"]) for name in ("etm", "stm")}
ours_after = {name: np.array([np.sum(e >= gains.T - 1e-9) for row in run.schemes[name].executions for e in row]) / after
              for name in ("etm", "stm")}
print("\nDTR per channel [%]")
print(f"{'':<22}" + "".join(f"{x:>6}" for x in labels))
for name in ("stm", "etm"):
    for label, values in ((f"{name} paper (20 s)", paper_dtr[name]), (f"{name} ours (6 s)", ours_dtr[name]),
                          (f"{name} ours (t ≥ T)", ours_after[name])):
        print(f"{label:<22}" + "".join(f"{100 * x:>6.2f}" for x in values))
print("range [%]: " + ", ".join(f"{k} {100 * v.min():.2f}–{100 * v.max():.2f}" for k, v in
                                (("stm paper", paper_dtr["stm"]), ("stm ours", ours_dtr["stm"]),
                                 ("stm ours t ≥ T", ours_after["stm"]))))
assert share < 0.10 and ours_dtr["stm"].max() < 0.10 and ours_after["stm"].max() < 0.05
assert ours_after["stm"].mean() < ours_dtr["stm"].mean()
assert schemes["etm"]["updates_total"] < stm["updates_total"]   # our etm: fewer updates, but monitored at every step

# %% [markdown]
# Our self-triggered rates are of the paper's size: 4.7–9.2 % over 6 s, and 2.0–4.2 % after $T$,
# against the paper's 2.8–5.7 % over 20 s. Unlike the paper's Table 2, our event trigger needs fewer
# updates than the self-triggered rule. Its thresholds are ours, and it pays for that with continuous
# monitoring of $|\epsilon^* - \epsilon|$, which the self-triggered rule avoids.
#
# ## 5. Finding: the self-triggered gap bound (37) fails
#
# The proof (38)–(41) rests on (37): between executions the held command stays within $g + \bar g$ of
# $\epsilon^*$, $|\epsilon^*(t) - \epsilon(t)| \le g + \bar g = 0.6$. The rule (36) sets the next interval
# from the rate $|\dot\epsilon^*(t_m)|$ at the execution. The bound therefore needs $|\dot\epsilon^*|$ not to
# grow inside the interval, and nothing guarantees that. The run logs the gap just before every
# execution. Before $T$ many computed intervals are below the 1 ms grid and are realised as 1 ms,
# which also breaks the bound. After $T$ none of the failures comes from that rounding. In almost all
# of them (counted below), the command's mean rate over the interval alone is above the largest
# rate, $(g + \bar g)/\text{interval}$, from which the rule could have computed that interval.

# %%
bound = stm["gap_bound_37"]
scheme = run.schemes["stm"]
post, grid_made, faster, before_grid, before = 0, 0, 0, 0, 0
worst = (0.0, 0, 0, 0.0)
for i in range(problem.n_followers):
    for a in range(3):
        times, gaps, computed = scheme.executions[i][a], scheme.gaps[i][a], scheme.computed_intervals[i][a]
        fails = (gaps > bound) & (times[1:] >= gains.T)
        post += int(fails.sum())
        early = (gaps > bound) & (times[1:] < gains.T)
        before += int(early.sum())
        before_grid += int(np.sum(early & (computed[:-1] < run.dt - 1e-12)))
        grid_made += int(np.sum(fails & (computed[:-1] < run.dt - 1e-12)))
        # the mean |dϵ*/dt| over the interval against the largest rate its computed length allows, (g + ḡ)/interval
        faster += int(np.sum(fails & (gaps / np.diff(times) > bound / computed[:-1])))
        if fails.any() and gaps[fails].max() > worst[0]:
            k = int(np.argmax(np.where(fails, gaps, 0.0)))
            worst = (float(gaps[k]), i, a, float(times[k + 1]))
print(f"gap bound (37): g + ḡ = {bound:g}")
print(f"largest gap before an execution: {stm['largest_gap_before_execution']:.4g} (whole run), {worst[0]:.3f} after T")
print(f"share of executions beyond the bound: {stm['share_of_executions_beyond_gap_bound_37']:.1%} (whole run), "
      f"{stm['share_of_executions_beyond_gap_bound_37_after_T']:.1%} after T ({post} executions)")
print(f"before T: {before_grid} of the {before} failures follow a computed interval below dt = {run.dt:g} s (realised as dt)")
print(f"after T: {grid_made} of the {post} failures follow an interval below dt; in {faster} the mean |dϵ*/dt| over the "
      f"interval exceeded (g + ḡ)/(computed interval), the largest rate the rule could have assumed")
assert stm["largest_gap_before_execution"] > bound and stm["share_of_executions_beyond_gap_bound_37_after_T"] > 0.05
assert post > 0 and grid_made == 0 and faster > 0.9 * post and before_grid > before / 2

# %% [markdown]
# The worst failure after $T$, seen up close. The record holds $\epsilon^*$ and the held $\epsilon$ every
# 10 ms. The ticks mark the executions, and the dots the exact gap logged just before each one.

# %%
gap_value, i, a, t_fail = worst
times, gaps = scheme.executions[i][a], scheme.gaps[i][a]
window = (run.t >= t_fail - 0.15) & (run.t <= t_fail + 0.1)
in_window = (times[1:] >= t_fail - 0.15) & (times[1:] <= t_fail + 0.1)
figure, (top, bottom) = plt.subplots(2, 1, figsize=(9, 5), sharex=True, layout="constrained")
top.plot(run.t[window], scheme.command[window, i, a], ".-", lw=1, ms=3, label=r"$\epsilon^*$ (every 10 ms)")
top.step(run.t[window], scheme.applied[window, i, a], where="post", lw=1, label=r"held $\epsilon$ (every 10 ms)")
for t_exec in times[(times >= t_fail - 0.15) & (times <= t_fail + 0.1)]:
    top.axvline(t_exec, color="grey", lw=0.4)
top.set(ylabel="command", title=f"F{i + 1}, {AXES[a]} (stm): executions (grey) around t = {t_fail:.3f} s")
top.legend(fontsize=8)
bottom.plot(times[1:][in_window], gaps[in_window], "o", ms=4, label=r"$|\epsilon^* - \epsilon|$ before each execution")
bottom.plot(run.t[window], np.abs(scheme.command - scheme.applied)[window, i, a], lw=0.8, label="at the records")
bottom.axhline(bound, color="red", ls="--", lw=0.8, label=r"$g + \bar g$ (37)")
bottom.set(xlabel="t [s]", ylabel="gap")
bottom.legend(fontsize=8)
show(figure, "gap_failure.png")
print(f"F{i + 1} {AXES[a]}: gap {gap_value:.3f} = {gap_value / bound:.1f} × (g + ḡ) at t = {t_fail:.3f} s")
assert gap_value > 2 * bound

# %% [markdown]
# ## 6. Finding: the antagonistic faction settles at $S^{-1}(-S(y_0))$, not at $-y_0$
#
# The law drives $\beta_1 = (L + B)\,S(L_1) - \imath \otimes S(y_0)$ to a small set. After $T^*$,
# $\beta_1 = 0$ means $S(L_i) = \tau_i S(y_0)$. For the antagonistic faction that is
# $L_i = S^{-1}(-S(y_0))$. The UNTF is odd only when $\underline C = \bar C$, so with asymmetric bounds this
# is not $-y_0$. The offset $S^{-1}(-S(y_0)) + y_0$ is a systematic error that no gain removes. At
# $t = 6$ s $\psi$'s bounds happen to be symmetric ($\pm 2$), so its offset is zero; $\varphi$'s and
# $\theta$'s are not.
#
# We compute the offset from `stability.deferred_constraints` alone and compare it with the measured
# final $e$ of F2 and F4. The two differ by the $\beta$ residual's share. In $S$ coordinates the
# residual is $E = (L + B)^{-1}\beta_1$ exactly, so $|E_{i\alpha}| \le \|\beta_{\cdot\alpha}\|_2/\sigma_{\min}(L + B)$.
# By the mean value theorem $|e - \text{offset}| \le |E_{i\alpha}| / \min\bar\gamma$ on the segment between
# the two, where $\bar\gamma = \partial S/\partial s$.

# %%
t_final = float(run.t[-1])
C_low_f, C_up_f = -problem.bounds.lower(t_final)[0], problem.bounds.upper(t_final)[0]
y0_f = leader_signals(problem.leader, t_final)[0]
settled = inverse_constraint_transform(-constraint_transform(y0_f, C_low_f, C_up_f), C_low_f, C_up_f)
offset = settled + y0_f                                    # where β = 0 puts F2, F4, minus the target −y0
error_f = scheme.angles[-1] - tau[:, None] * y0_f          # measured e at t_final (stm)
residual = np.linalg.solve(problem.network.L11, scheme.beta1[-1])   # E = S(L) − τ S(y0), (N, 3)
sigma = wu2025_sigma_min(problem.network)
allowed_S = np.linalg.norm(scheme.beta1[-1], axis=0) / sigma
print(f"t = {t_final:g} s: bounds φ ({-C_low_f[0]:.3f}, {C_up_f[0]:.3f}), θ ({-C_low_f[1]:.3f}, {C_up_f[1]:.3f}), "
      f"ψ ({-C_low_f[2]:.3f}, {C_up_f[2]:.3f}); y0 = {y0_f}")
print("predicted offset S⁻¹(−S(y0)) + y0:", offset)
for k in (1, 3):
    segment = np.linspace(settled, scheme.angles[-1, k], 201)
    slope = constraint_transform_gradient(segment, C_low_f, C_up_f).min(axis=0)
    linear = offset + residual[k] / constraint_transform_gradient(settled, C_low_f, C_up_f)
    tolerance = allowed_S / slope
    print(f"F{k + 1}: measured e {error_f[k]}, offset + E/γ̄ {linear}, |e − offset| {np.abs(error_f[k] - offset)} "
          f"≤ {tolerance}")
    assert np.all(np.abs(error_f[k] - offset) <= tolerance)
    assert np.all(np.abs(error_f[k] - linear) <= 0.1 * np.abs(error_f[k] - offset) + 1e-4)
print(f"cooperative faction (F1, F3): offset 0; measured e {error_f[0]}, {error_f[2]}; final max|β| {stm['final_beta1']:.3f}")
assert np.allclose(untf_consensus_offset(problem, t_final)[[1, 3]], offset, atol=1e-12)
assert np.allclose(untf_consensus_offset(problem, t_final)[[0, 2]], 0.0, atol=1e-12)
assert abs(offset[2]) < 1e-12 and np.all(np.abs(offset[:2]) > 0.02)

# %% [markdown]
# At 6 s the $\beta$ residual (max $|\beta| \approx 0.05$) is as large as the offset (≈ 0.03 rad), so the
# final values alone cannot isolate it. They do agree with the decomposition: offset plus the
# residual's share $E/\bar\gamma$ reproduces the measured $e$ of F2 and F4 to about $10^{-3}$. The offset is
# a function of time, and over the paper's 20 s it is largest for $\varphi$ (about 0.12 rad). Over
# $[T, 6]$ the residual still dominates. The antagonistic followers' error moves with the predicted
# offset more than the cooperative ones' does (the correlations are printed), but only weakly. That
# is a hint, not a measurement: a longer run, with a smaller residual, would be needed to separate
# the two.

# %%
late = run.t >= gains.T
C_low_t, C_up_t = -problem.bounds.lower(run.t)[0], problem.bounds.upper(run.t)[0]
offset_t = (inverse_constraint_transform(-constraint_transform(y0.T, C_low_t, C_up_t), C_low_t, C_up_t) + y0.T).T
error_t = scheme.angles - tau[None, :, None] * y0[:, None, :]
grid20 = np.linspace(gains.T, 20.0, 17001)
lo20, up20, y20 = -problem.bounds.lower(grid20)[0], problem.bounds.upper(grid20)[0], leader_signals(problem.leader, grid20)[0]
offset20 = inverse_constraint_transform(-constraint_transform(y20, lo20, up20), lo20, up20) + y20
print("largest |offset| over [T, 20 s] per axis (φ, θ, ψ):", np.abs(offset20).max(axis=1))
figure, axes = plt.subplots(1, 2, figsize=(10, 3.4), layout="constrained", sharey=True)
correlation = {}
for k, ax in enumerate(axes):
    for f, style in ((0, ":"), (2, ":"), (1, "-"), (3, "-")):
        ax.plot(run.t[late], error_t[late, f, k], style, lw=0.9, label=f"e of F{f + 1}")
    ax.plot(run.t[late], offset_t[late, k], "k-", lw=2, label="predicted offset")
    ax.set(xlabel="t [s]", title=f"{AXES[k]}: e = L − τ y0 after T (stm)")
    anti, coop = error_t[late][:, [1, 3], k].mean(axis=1), error_t[late][:, [0, 2], k].mean(axis=1)
    correlation[AXES[k]] = (np.corrcoef(anti, offset_t[late, k])[0, 1], np.corrcoef(coop, offset_t[late, k])[0, 1])
axes[0].set_ylabel("rad")
axes[0].legend(fontsize=7, ncol=2)
show(figure, "offset.png")
for axis, (anti, coop) in correlation.items():
    print(f"{axis}: correlation with the predicted offset over [T, 6 s]: F2/F4 mean {anti:+.2f}, F1/F3 mean {coop:+.2f}")
assert all(anti > 0 > coop for anti, coop in correlation.values())   # observed: a weak co-movement, not a fit
assert np.abs(offset20[0]).max() > 0.1

# %% [markdown]
# ## 7. What is guaranteed, and what is only measured
#
# **Guaranteed** (certificate, verified): every hypothesis of the theorem holds for §4's problem with
# our graph and our three unprinted choices ($\Lambda = I$, $q = 0.5$, ı half its limit). Every
# self-triggered interval is shorter than $(g + \bar g)/\digamma = 0.06$ s. The interval's lower bound
# $(\bar g - g)/\max\{\digamma, \sup|\dot\epsilon^*|\}$ is only a formula, since $\sup|\dot\epsilon^*|$ is
# unknown beforehand. The certificate states no settling time and no constraint time: Lemma 1's
# $t_{\max} \approx 2.7\cdot10^4$ s rests on steps that do not hold as printed (reasons (a)–(d)).
#
# **Measured only** (this 6 s run):
# - every angle and rate inside its bounds after $T$, by about 1 rad, under every scheme;
# - the original-coordinate bipartite error below 0.1 rad after about 3.4 s (FAETC: not within 6 s);
# - the self-triggered rule uses about 6.5 % of the time-triggered updates (2.0–4.2 % per channel after $T$), which
#   is comparable to the paper's 2.8–5.7 %.
#
# **Findings:**
# - the gap bound (37) that the proof needs fails for 16 % of the executions after $T$, and not
#   because of the grid;
# - with asymmetric bounds the antagonistic faction's target in the original coordinates is
#   $S^{-1}(-S(y_0))$, up to about 0.12 rad from $-y_0$ for $\varphi$ over 20 s.

# %%
elapsed = time.perf_counter() - start
print(f"notebook ran in {elapsed:.0f} s")
