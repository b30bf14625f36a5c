"""Time-series figures of kang2025 runs and the standard set (sims/bipartite_plots.py).

* every figure is a PNG, the standard set has the documented names (space.png only for n = 3);
* switching instants come from the dwell time or, without it, from the recorded topology index;
* bad arguments raise SpecError naming the field, before anything is written;
* a failing write leaves no partial file and keeps an older one intact (atomic_write).

The plane and 3-D figures: tests/sims/test_bipartite_space_plots.py. The toy runs (fixtures
``planar``, ``spatial``, ``many_followers``) are in tests/sims/conftest.py.
"""

import numpy as np
import pytest
from matplotlib.figure import Figure

from sims._figures import symlog_threshold
from sims import bipartite_plots as bp
from sims._bipartite_figures import follower_labels, switch_times
from stability.errors import SpecError

PNG = b"\x89PNG\r\n\x1a\n"


def test_standard_set_in_the_plane(planar, tmp_path):
    s, run = planar
    paths = bp.plot_bipartite_figures(run, tmp_path, faction_signs=s.blocks(0)[2], dwell_time=s.dwell_time)
    assert [p.name for p in paths] == ["plane.png", "positions.png", "velocities.png", "nn_approximation.png",
                                       "control.png", "position_errors.png", "velocity_errors.png"]
    assert all(p.read_bytes()[:8] == PNG and p.stat().st_size > 1000 for p in paths)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(p.name for p in paths)  # no temporaries left


@pytest.mark.slow
def test_standard_set_in_space(spatial, tmp_path):
    s, run = spatial
    assert s.blocks(0)[2].tolist() == [1.0, -1.0]
    paths = bp.plot_bipartite_figures(run, tmp_path, faction_signs=s.blocks(0)[2], dwell_time=None)
    assert [p.name for p in paths][-1] == "space.png" and len(paths) == 8
    assert all(p.read_bytes()[:8] == PNG for p in paths)


def test_comparison_and_lyapunov_figures(planar, spatial, tmp_path):
    (_, fixed), (_, switching) = planar, spatial
    out = bp.plot_error_comparison({"proposed": switching, "conventional": fixed}, tmp_path / "compare.png",
                                   threshold=0.05, dwell_time=0.25)
    assert out.read_bytes()[:8] == PNG
    t = np.linspace(0.0, 2.0, 21)
    values = {"V_1": 4.0 * np.exp(-3.0 * t), "V_2": np.where(t < 1.0, 1.0 - t, 0.0)}  # zeros: gaps on a log axis
    for Tf_max in (1.2, np.inf, None):
        out = bp.plot_lyapunov_residual(t, values, tmp_path / "lyapunov.png", levels={"V_1": 0.1, "bound": 0.5},
                                        Tf_max=Tf_max, dwell_time=0.5)
        assert out.read_bytes()[:8] == PNG


def test_switches_from_dwell_time_or_topology(planar):
    s, run = planar
    np.testing.assert_allclose(switch_times(run, 0.25), [0.25, 0.5])
    np.testing.assert_allclose(switch_times(run, None), [0.25, 0.5])  # recorded on the grid: exact


def test_symlog_only_when_the_control_spans_decades():
    decaying = np.concatenate([[3000.0], np.linspace(2.0, 0.1, 99)])[:, None, None]
    assert symlog_threshold(decaying) == 10.0 ** np.ceil(np.log10(np.median(decaying)))
    assert symlog_threshold(np.linspace(-5.0, 5.0, 100)[:, None, None]) is None
    assert symlog_threshold(np.zeros((10, 1, 1))) is None


def test_many_followers_and_a_large_control(many_followers, tmp_path):
    """Twelve followers (one legend entry per faction) with an initial control peak."""
    many, signs = many_followers
    assert follower_labels(12, signs).count(None) == 10
    for plot in (bp.plot_channels, bp.plot_control):
        assert plot(many, tmp_path / f"{plot.__name__}.png", faction_signs=signs).read_bytes()[:8] == PNG


def _bad_calls(run):
    t = np.linspace(0.0, 1.0, 5)
    defaults = dict(t=t, values={"V": np.exp(-t)}, levels={})
    lyapunov = lambda **kw: bp.plot_lyapunov_residual(**{**defaults, **kw})  # noqa: E731
    return [
        (lambda p: bp.plot_channels("run", p), "run"),
        (lambda p: bp.plot_channels(run, p, quantity="x"), "quantity"),
        (lambda p: bp.plot_errors(run, p, quantity=None), "quantity"),
        (lambda p: bp.plot_control(run, p, faction_signs=[1.0, -1.0]), "faction_signs"),
        (lambda p: bp.plot_nn_approximation(run, p, faction_signs=[0.0]), "faction_signs"),
        (lambda p: bp.plot_errors(run, p, dwell_time=-1.0), "dwell_time"),
        (lambda p: bp.plot_error_comparison({}, p), "runs"),
        (lambda p: bp.plot_error_comparison({"a": run, "b": 3}, p), "runs['b']"),
        (lambda p: bp.plot_error_comparison({"a": run}, p, threshold=0.0), "threshold"),
        (lambda p: bp.plot_error_comparison({"a": run}, p, dwell_time=float("inf")), "dwell_time"),
        (lambda p: lyapunov(path=p, t=[[0.0, 1.0]]), "t"),
        (lambda p: lyapunov(path=p, t=[1.0, 0.0], values={"V": [1.0, 2.0]}), "t"),
        (lambda p: lyapunov(path=p, values={}), "values"),
        (lambda p: lyapunov(path=p, values={"V": [1.0, 2.0]}), "values['V']"),
        (lambda p: lyapunov(path=p, levels=[0.1]), "levels"),
        (lambda p: lyapunov(path=p, levels={"V": -0.1}), "levels['V']"),
        (lambda p: lyapunov(path=p, Tf_max=float("nan")), "Tf_max"),
        (lambda p: lyapunov(path=p, dwell_time="6"), "dwell_time"),
        (lambda p: bp.plot_bipartite_figures(run, p.parent / "set", faction_signs=[2.0], dwell_time=1.0),
         "faction_signs"),
    ]


def test_bad_arguments_name_the_field(planar, tmp_path):
    _, run = planar
    for k, (call, field) in enumerate(_bad_calls(run)):
        with pytest.raises(SpecError) as info:
            call(tmp_path / f"bad{k}.png")
        assert info.value.field == field, k
    assert list(tmp_path.iterdir()) == []  # checked before anything was drawn or written


def test_failed_write_leaves_no_partial_file(planar, tmp_path, monkeypatch):
    _, run = planar
    old = tmp_path / "old.png"
    old.write_bytes(b"previous figure")

    def broken(self, target, **kwargs):
        with open(target, "wb") as stream:  # half a file, then the disk fills up
            stream.write(PNG)
        raise OSError("no space left on device")

    monkeypatch.setattr(Figure, "savefig", broken)
    for target in (tmp_path / "new.png", old):
        with pytest.raises(OSError):
            bp.plot_errors(run, target)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.png"]
    assert old.read_bytes() == b"previous figure"
