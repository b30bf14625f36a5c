# ---
# jupyter:
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Observer-based robust containment under delays (zhou2025)
#
# Eight followers and three leaders with identical uncertain agents
# $\dot x_k = (A + \Delta A)x_k + (B + \Delta B)u_k + D\,g(x_k(t-\tau_1))$, $y_k = Cx_k$,
# $[\Delta A\ \Delta B] = E H(t) [F_1\ F_2]$, $\|H(t)\| \le 1$, a state delay $\tau_1$ inside the
# nonlinearity and a transmission delay $\tau_2$ in the observer-based protocol $u_k = G_1\varphi_k$.
#
# We load the paper's example, design the gains $G_1, G_2$, re-verify the certificate independently of
# the solver, certify the paper's printed gains (and show that the paper's own Lyapunov form cannot),
# and simulate the closed loop. Readings of the garbled text: docs/reconstruction/zhou2025.md; the
# corrected condition: docs/derivations/containment_delay.md.

# %%
import math
import tempfile
import time
import tomllib

import matplotlib
matplotlib.use("Agg")
import numpy as np
from IPython.display import Image, display

from lmi_design import verify
from lmi_design.designs.containment_delay import ContainmentDelaySpec, certify_gains, design
from lmi_design.registry import example_text
from stability.errors import InfeasibleError

np.set_printoptions(precision=4, suppress=True)


def fmt(value, spec=".4g"):
    """A metric for printing (None for a diverged or never-settled run)."""
    return "None" if value is None or not math.isfinite(value) else format(value, spec)


start = time.perf_counter()
config = tomllib.loads(example_text("containment-delay", "zhou2025"))
spec = ContainmentDelaySpec.from_dict(config)
plant, network = spec.plant, spec.plant.network
print(f"followers: {network.n_followers}, leaders: {network.n_leaders}, edges: {len(spec.edges)}")
for k in range(network.n_followers):
    senders = [int(j) + 1 for j in np.flatnonzero(network.adjacency[k])]
    print(f"  follower {k + 1} hears {senders}")
print(f"delays: tau1 = {plant.tau1} (state, inside g), tau2 = {plant.tau2} (transmission)")
print(f"nonlinearity: {spec.nonlinearity.gain} sin(x), Lipschitz {plant.lipschitz}")
print("A =", plant.A.tolist(), " eigenvalues", np.linalg.eigvals(plant.A))

# %% [markdown]
# Agents 9–11 are the leaders ($u = 0$). Each follower is driven to the point $\bar x_k = \sum_i W_{ki} x_i$
# of the leaders' convex hull, with $W = -L_{11}^{-1}L_{12}$ (entries $\ge 0$, rows summing to 1):

# %%
print("W =\n", network.containment_weights())

# %% [markdown]
# Note that $A$ (read as the only Hurwitz version of the printed matrix) is stable: every agent, leaders
# included, decays to the origin, so containment happens here even without feedback. The certificate's
# value is the *robust, delay-aware* guarantee, not the containment itself.
#
# ## Designing the gains
#
# The conditions are bilinear in the gains and the Lyapunov–Krasovskii matrices; the design alternates
# between the two (starting from a delay-free Riccati design) and certifies the final gains on the exact
# condition (Jensen LKF, decay rate α, separate Lyapunov blocks for the hull deviation and the observer
# error). This takes about 30 s.

# %%
t0 = time.perf_counter()
certificate = design(spec)
print(f"design: {time.perf_counter() - t0:.1f} s, solver margin {certificate.solver['margin']:.3g}")
print("G1 =", np.array(certificate.gains["G1"]))
print("G2 =", np.array(certificate.gains["G2"]).ravel(), "(column)")
for key, value in certificate.bounds.items():
    print(f"  {key:<26} {value:.6g}")

# %% [markdown]
# What the bounds mean (module docstring of `lmi_design.designs.containment_delay`): with
# $\beta = (e, \tilde\varphi)$ the followers' hull deviations and observer errors,
#
# $$\|\beta(t)\| \le c\,e^{-\alpha t}\|\beta(0)\| + \kappa \sup_s\|d(s)\|, \qquad \|d\| \le \sqrt{M}\,\ell\,\mathrm{spread(leaders)},$$
#
# with $c$ = `transient_gain`, $\kappa$ = `ultimate_gain` and $\kappa\sqrt M\ell$ = `radius_per_leader_spread`.
# The term $d$ is the *Jensen gap* of the nonlinearity on the leaders, $g(\bar x_k) - \sum_i W_{ki} g(x_i)$:
# it does not vanish at $e = 0$, which is why the paper's claim of asymptotic containment cannot be proved
# in general. Containment is asymptotic when the leaders' spread tends to zero, and holds within the radius
# $\kappa\sqrt M\ell\Delta$ for a spread bounded by $\Delta$.
#
# ## Verification is independent of the solver

# %%
report = verify(certificate)
print(report.verdict.value, "-", report.message)
for condition in report.conditions:
    if not condition.name.startswith("theta_uncertainty_"):
        print(f"  {condition.name:<16} {condition.verdict.value:<9} size {condition.size:<4} {condition.tier}")
thetas = [c for c in report.conditions if c.name.startswith("theta_uncertainty_")]
print(f"  theta_uncertainty_1..{len(thetas)}: {sorted({c.verdict.value for c in thetas})}")

# %% [markdown]
# Changing a stated gain by 1% (and recomputing the digest) is caught: the stated gain no longer equals
# the gain the conditions are built with.

# %%
gains = {name: [list(row) for row in value] for name, value in certificate.gains.items()}
gains["G1"][0][0] *= 1.01
tampered = certificate.replace(gains=gains)
tampered_report = verify(tampered)
print(tampered_report.verdict.value, "-", tampered_report.message)

# %% [markdown]
# Changing the gain consistently (stated gain *and* the decision's gain) is not an error: the stored
# Lyapunov–Krasovskii matrices also certify the perturbed gain, since the gains have some robustness margin.
# (A larger change, e.g. +10% on one entry of G2, refutes `Phi<0`; that proof goes through the exact
# rebuild of the 160×160 condition and takes about 30 s, so it is not run here.)

# %%
decision = dict(certificate.decision, G1=gains["G1"])
consistent = certificate.replace(gains=gains, decision=decision)
consistent_report = verify(consistent)
print(consistent_report.verdict.value, "-", consistent_report.message)

# %% [markdown]
# ## The paper's printed solution
#
# The paper prints $G_1 = [0.0194,\ 0.0383]$, $G_2 = [-0.0768,\ 0.3482]^\top$. Our corrected condition
# certifies these gains with separate Lyapunov blocks (the default `lyapunov = "blocks"`):

# %%
G1_paper, G2_paper = [[0.0194, 0.0383]], [[-0.0768], [0.3482]]
t0 = time.perf_counter()
printed = certify_gains(spec, G1_paper, G2_paper)
print(f"blocks form: {printed.verification['verdict']} ({time.perf_counter() - t0:.1f} s, "
      f"margin {printed.solver['margin']:.3g})")
for key in ("transient_gain", "ultimate_gain", "radius_per_leader_spread"):
    print(f"  {key:<26} {printed.bounds[key]:.6g}")

# %% [markdown]
# In the paper's own form — one $P_1$ for both error blocks with $P_1 B = B P$ (Theorem 1) — the
# corrected condition has no strictly feasible point for the same gains, so the printed $P_1$ (with
# $S_1, V_1, V_2$) in particular does not certify them:

# %%
paper_config = {**config, "design": {**config["design"], "lyapunov": "paper"}}
paper_spec = ContainmentDelaySpec.from_dict(paper_config)
t0 = time.perf_counter()
try:
    certify_gains(paper_spec, G1_paper, G2_paper)
    print("paper form: certified (unexpected)")
except InfeasibleError as exc:
    print(f"paper form refused ({time.perf_counter() - t0:.1f} s):\n  {exc}")

# %% [markdown]
# ## How much transmission delay do the printed gains tolerate?
#
# Certifying the printed gains at a few values of τ2 (τ1 fixed). The bisection `max_delay` puts the
# limit between 0.418 and 0.421 (with `rel_tol=1e-2`); it takes about 50 s, so only two points are
# checked here.

# %%
for tau2 in (0.40, 0.45):
    t0 = time.perf_counter()
    try:
        at = certify_gains(spec.with_tau2(tau2), G1_paper, G2_paper)
        outcome = f"certified, {at.verification['verdict']}, margin {at.solver['margin']:.3g}"
    except InfeasibleError:
        outcome = "refused (no strictly feasible point)"
    print(f"  tau2 = {tau2:.2f}: {outcome}  ({time.perf_counter() - t0:.1f} s)")

# %% [markdown]
# ## Closed-loop simulation of the designed certificate
#
# The protocol as printed (the observer uses the true $A + \Delta A$, $B + \Delta B$), $H(t) =
# \mathrm{diag}(0.1\sin t, 0.1)$, the paper's initial states, 30 s. The run also simulates the open loop
# ($G_1 = G_2 = 0$) and the designed gains at other τ2, and checks the certificate's envelope
# (`bound_check`). Files go to a temporary folder.

# %%
from sims.containment_delay import simulate_certificate

out_dir = tempfile.mkdtemp(prefix="containment_delay_")
t0 = time.perf_counter()
result = simulate_certificate(certificate, out_dir=out_dir)
metrics = result.metrics
print(f"simulation: {time.perf_counter() - t0:.1f} s")
for key in ("max_hull_distance_final", "hull_entry_time", "final_containment_error", "final_observer_error"):
    print(f"  {key:<26} closed loop {fmt(metrics[key])}   open loop {fmt(metrics['open_loop'][key])}")
check = metrics["bound_check"]
print(f"bound check: holds = {check['holds']}, max measured/bound = {check['max_ratio_measured_to_bound']:.3g}, "
      f"max leader spread = {check['max_leader_spread']:.3g}, ||beta(0)|| = {check['beta0_norm']:.3g}")
for tau2, m in metrics["tau2_comparison"].items():
    print(f"  tau2 = {tau2}: hull entry {fmt(m['hull_entry_time'])}, final hull distance {fmt(m['max_hull_distance_final'])}")

# %% [markdown]
# The followers enter the leaders' hull (within 0.01) after about 12.5 s, the open loop after about 13 s:
# with a Hurwitz $A$ the gains speed containment up only slightly. The certificate's envelope holds with a
# large factor to spare — the radius is an honest but loose upper bound. At τ2 = 0.1 and 0.75 the same gains
# are simulated but not certified. The snapshots are autoscaled: the whole group shrinks towards the origin.

# %% [markdown]
# ## The certificate's functional along the simulation
#
# Along the linear part of the closed loop ($H \equiv 0$, $g \equiv 0$, so $d \equiv 0$) the verified
# LMI proves $\dot V \le -2\alpha V$ for the certificate's $V$ (its $P$, $S_i$, $R_i$). Evaluated on the
# simulated trajectory — $\dot\beta$ from the trajectory itself, not from the model — $V(t)$ must fall at
# every step (`lyapunov_check`, figure `lyapunov.png`):

# %%
lyapunov = metrics["lyapunov_check"]
print(f"holds = {lyapunov['holds']}: largest relative rise per step {lyapunov['largest_relative_increase']:.3g}, "
      f"of e^(2 alpha t) V: {lyapunov['largest_relative_increase_weighted']:.3g}; "
      f"V(0) = {lyapunov['V_initial']:.4g}, V(end) = {lyapunov['V_final']:.3g}")

# %%
for name in ("snapshots.png", "hull_distance.png", "lyapunov.png", "open_loop.png", "tau2_comparison.png"):
    display(Image(filename=f"{out_dir}/{name}"))
print(f"total: {time.perf_counter() - start:.0f} s")
