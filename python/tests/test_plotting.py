"""`saltation.analysis plot` and the figure style on files the engine writes during the test:
PNG at >= 200 dpi, PDF with --pdf, mathtext labels with units, the scene in the caption, mean +- stderr marked,
no line across an angle wrap."""
import os

import numpy as np
import pytest

from saltation.analysis import plotting, style
from saltation.analysis.__main__ import main
from saltation.analysis.reader import read_ensemble, read_trajectory
from conftest import assert_png_200dpi

# ---- the angle-wrap helper ----

def test_break_wraps_splits_only_where_the_angle_jumps():
    x = np.arange(6.0)
    y = np.array([170.0, 179.0, -179.0, -170.0, 175.0, 176.0])
    bx, by = style.break_wraps(x, y)
    assert len(bx) == len(by) == 8  # two NaN points inserted, none dropped
    assert np.isnan(by).sum() == 2 and np.isnan(bx).sum() == 2
    assert np.array_equal(by[~np.isnan(by)], y) and np.array_equal(bx[~np.isnan(bx)], x)
    assert np.flatnonzero(np.isnan(by)).tolist() == [2, 5]  # between 179/-179 and between -170/175
    finite = by[~np.isnan(by)]
    segments = np.split(by, np.flatnonzero(np.isnan(by)))
    assert all(np.all(np.abs(np.diff(s[~np.isnan(s)])) <= 180.0) for s in segments)
    assert len(finite) == 6
    # A jump of exactly the threshold stays joined; a smooth curve is returned unchanged.
    assert not np.isnan(style.break_wraps([0, 1], [0.0, 180.0])[1]).any()
    smooth = np.linspace(-170, 170, 50)
    assert np.array_equal(style.break_wraps(smooth, smooth)[1], smooth)
    assert np.isnan(style.break_wraps([0, 1], [0.0, 90.0], jump=45.0)[1]).sum() == 1


# ---- plot FILE.h5 -o DIR ----

def test_plot_ensemble_writes_every_histogram_and_joint_at_200_dpi(run, tmp_path, captured, capsys):
    path, summary = run
    out = tmp_path / "plots"
    assert main(["plot", path, "-o", str(out)]) == 0
    printed = capsys.readouterr().out.split()
    ens = read_ensemble(path)
    stem = os.path.splitext(os.path.basename(path))[0]
    expected = {f"{stem}_histograms"} | {f"{stem}_hist_{q}" for q in ens.quantities} | \
        {f"{stem}_joint_{j}" for j in ens.joint}
    assert ens.joint and set(ens.quantities) == set(summary["quantities"])
    assert sorted(printed) == sorted(str(out / f"{n}.png") for n in expected)
    for name in expected:
        assert_png_200dpi(out / f"{name}.png")
    assert not list(out.glob("*.pdf"))  # only with --pdf
    # Every axis label is mathtext or names its unit; the scene is in the caption.
    for name, fig in captured.items():
        text = fig["suptitle"] + " ".join(t for t, _, _, _ in fig["axes"])
        assert "$D$ = 0.5 mm" in text and r"$\tau_*/\tau_{*c}$ = 2.5" in text and "depth 0.05 m" in text, name
        for _, xlabel, ylabel, _ in fig["axes"][:1]:
            assert "$" in xlabel and ("$" in ylabel or "density" in ylabel or "hops" in ylabel), (name, xlabel)


def test_histogram_marks_mean_and_stderr(run, tmp_path, captured):
    ens = read_ensemble(run[0])
    q = ens.quantities["length"]
    plotting.plot_quantity(ens, q, str(tmp_path / "length.png"))
    _, xlabel, _, ax = captured["length.png"]["axes"][0]
    assert xlabel == "$L/D$"
    mean_lines = [line for line in ax.lines if np.allclose(np.asarray(line.get_xdata(), dtype=float), q.mean)]
    assert mean_lines, "no line at the mean"
    [bar] = [c for c in ax.containers if hasattr(c, "has_xerr") and c.has_xerr]
    segment = bar.lines[2][0].get_segments()[0]
    assert segment[:, 0] == pytest.approx([q.mean - q.stderr, q.mean + q.stderr])
    assert f"{q.mean:.3g}" in ax.get_legend().get_texts()[1].get_text()


def test_joint_histogram_holds_the_file_counts(run, tmp_path, captured):
    ens = read_ensemble(run[0])
    j = ens.joint["incidence_takeoff"]
    plotting.plot_joint(ens, j, str(tmp_path / "j.png"))
    title, xlabel, ylabel, ax = captured["j.png"]["axes"][0]
    assert (xlabel, ylabel) == (r"$\theta_{in}$ [deg]", r"$\theta_{out}$ [deg]")
    assert f"$r$ = {j.r:.3f}" in title
    mesh = ax.collections[0]
    assert np.nansum(mesh.get_array()) == j.counts.sum()


def test_plot_trajectory_draws_the_path_in_diameters_over_the_bed(trajectory, tmp_path, captured, capsys):
    path, _ = trajectory
    assert main(["plot", path, "-o", str(tmp_path), "--pdf"]) == 0
    png = tmp_path / "hop_path.png"
    assert capsys.readouterr().out.split() == [str(png), str(tmp_path / "hop_path.pdf")]
    assert_png_200dpi(png)
    assert (tmp_path / "hop_path.pdf").read_bytes()[:5] == b"%PDF-"
    title, xlabel, ylabel, ax = captured["hop_path.png"]["axes"][0]
    assert (xlabel, ylabel) == ("$x/D$", "$y/D$ above the crest")
    assert "$D$ = 0.5 mm" in title
    tr = read_trajectory(path)
    d = tr.resolved["sediment"]["diameter"]
    assert len(ax.lines) >= 3
    drawn = np.concatenate([line.get_xdata() for line in ax.lines[-3:]])
    assert np.allclose(drawn, tr.points["x"] / d)
    assert len(ax.patches) > 10  # the bed spheres
    # Hops start and end at the crest height D/2 of the grain centre.
    assert ax.lines[-3].get_ydata()[0] == pytest.approx(0.5, abs=1e-6)


def test_comparison_plot_goes_through_the_style(run, tmp_path, captured):
    from saltation.analysis import comparison, observations
    ens = read_ensemble(run[0])
    case = comparison.select(ens, observations.load_all())
    paths = plotting.plot_comparison(ens, str(tmp_path / "c.png"), case, pdf=True)
    assert [os.path.basename(p) for p in paths] == ["c.png", "c.pdf"]
    assert_png_200dpi(paths[0])
    fig = captured["c.png"]
    assert "$D$ = 0.5 mm" in fig["suptitle"]
    panels = [(xlabel, ax) for title, xlabel, _, ax in fig["axes"] if title.startswith("observed")]
    assert len(panels) == len(case.observations)
    for xlabel, ax in panels:
        assert "$" in xlabel
        assert [c for c in ax.containers if c.get_label() == "observed range"], "the observed range is a bar"


def test_a_long_path_has_no_legend_per_hop_and_a_bed_band(cli, tmp_path, captured):
    import subprocess
    from conftest import SCENE
    path = str(tmp_path / "long.h5")
    subprocess.run([cli, "trajectory", SCENE, "--hops", "30", "-o", path], check=True, capture_output=True)
    tr = read_trajectory(path)
    paths = plotting.plot_path(tr, str(tmp_path / "long.png"))
    assert_png_200dpi(paths[0])
    _, _, _, ax = captured["long.png"]["axes"][0]
    span = (tr.points["x"].max() - tr.points["x"].min()) / tr.resolved["sediment"]["diameter"]
    assert span > plotting.MAX_EQUAL_ASPECT_D  # else this test does not test the long case
    assert ax.get_legend() is None and len(tr.outcomes) > plotting.MAX_LEGEND_HOPS
    assert not [p for p in ax.patches if type(p).__name__ == "Circle"]
    assert len(ax.lines) >= len(tr.outcomes)


def test_plot_trajectory_on_the_random_bed_draws_a_band_not_the_regular_row(cli, tmp_path, captured):
    """The file does not hold the random bed's spheres: the plot draws a band and says so, not the regular row."""
    import subprocess
    from matplotlib.patches import Circle
    from conftest import SCENE
    path = str(tmp_path / "random.h5")
    subprocess.run([cli, "trajectory", SCENE, "--hops", "3", "--set", "bed.geometry=random", "-o", path],
                   check=True, capture_output=True)
    assert main(["plot", path, "-o", str(tmp_path)]) == 0
    title, _, _, ax = captured["random_path.png"]["axes"][0]
    assert "random bed" in title
    assert not any(isinstance(p, Circle) for p in ax.patches)
