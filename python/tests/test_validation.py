"""saltation.analysis.validation: the correlation and its uncertainty, the comparison table and the whole
build of tables and figures, on small files the engine writes (experiments/validate.sh's layout)."""
import csv
import math
import os
import subprocess

import numpy as np
import pytest

from saltation.analysis import observations, validation
from saltation.analysis.reader import read_ensemble

from conftest import REPO, assert_readable

SAND = os.path.join(REPO, "experiments", "validation", "nino_garcia_1998_sand.toml")
# 100 grains: not a multiple of the 64 batches, so the batch split is tested
SMALL = ["--set", "ensemble.grains=100", "--set", "ensemble.hops=6", "--threads", "2", "--quiet"]


@pytest.fixture(scope="module")
def out_dir(cli, tmp_path_factory):
    """validate.sh's OUT layout, tiny: one run with every hop sampled, two one-key sweeps and a stage sweep."""
    out = tmp_path_factory.mktemp("validation")
    os.makedirs(out / "runs")
    subprocess.run([cli, "run", SAND, "--samples", "100000", "-o", str(out / "runs" / "nino_garcia_1998_sand.h5")]
                   + SMALL, check=True, capture_output=True)
    sweeps = {"sensitivity/sand/splash_law": ["--vary", "bed.collision_angle_pdf=uniform,landing-position"],
              "sensitivity/sand/basset": ["--vary", "forces.basset_kernel=mei-adrian,creeping",
                                          "--set", "forces.basset=on", "--set", "ensemble.hops=2"],
              "stage/sand": ["--vary", "flow.transport_stage=1.5,3.0"]}
    for where, args in sweeps.items():
        subprocess.run([cli, "sweep", SAND, "-o", str(out / where)] + SMALL + args, check=True, capture_output=True)
    with open(out / "timing.txt", "w") as fh:
        fh.write("run nino_garcia_1998_sand|1.50|2.25|0.05\ntotal|3|threads 2|scale 1\n")
    return str(out)


@pytest.fixture(scope="module")
def sand_run(out_dir):
    return validation.load_run(os.path.join(out_dir, "runs", "nino_garcia_1998_sand.h5"), observations.load_all())


def test_pairs_from_samples_are_the_files_joint_pairs(sand_run):
    """The recomputed pairs give the engine's own r and n of /joint/incidence_takeoff."""
    x, y, grain = validation.incidence_takeoff_pairs(sand_run.ens.samples)
    c = validation.correlation(x, y, grain, sand_run.ens.grains)
    joint = sand_run.ens.joint["incidence_takeoff"]
    assert c["n"] == joint.n > 100
    assert c["r"] == pytest.approx(joint.r, abs=1e-12)
    assert c["fisher_low"] < c["r"] < c["fisher_high"]
    assert 0 < c["stderr_jackknife"] < 0.2


def _pairs(rng, grains, per_grain, rho, grain_effect=0.0):
    """Pairs with correlation rho; grain_effect adds a shared offset per grain (hops of a grain alike)."""
    grain = np.repeat(np.arange(grains), per_grain)
    a, b = rng.standard_normal((2, grains * per_grain))
    shared = grain_effect * rng.standard_normal((2, grains))[:, grain]
    return a + shared[0], rho * a + math.sqrt(1 - rho ** 2) * b + shared[1], grain


def test_jackknife_stderr_matches_theory_for_independent_pairs():
    rng = np.random.default_rng(3)
    x, y, grain = _pairs(rng, 4000, 10, 0.5)
    c = validation.correlation(x, y, grain, 4000)
    theory = (1 - 0.5 ** 2) / math.sqrt(len(x))
    assert c["stderr_jackknife"] == pytest.approx(theory, rel=0.3)
    assert c["stderr_fisher"] == pytest.approx(theory, rel=0.01)
    assert abs(c["r"] - 0.5) < 4 * theory


def test_jackknife_sees_the_correlation_between_hops_of_one_grain():
    """A shared per-grain offset correlates a grain's pairs: the batch jackknife widens, Fisher does not."""
    rng = np.random.default_rng(4)
    x, y, grain = _pairs(rng, 2000, 20, 0.0, grain_effect=1.0)
    c = validation.correlation(x, y, grain, 2000)
    assert c["stderr_jackknife"] > 2.5 * c["stderr_fisher"]


def test_detectable_r():
    assert validation.detectable_r(100) == pytest.approx(math.tanh(1.96 / math.sqrt(97)))
    assert validation.detectable_r(50) > validation.detectable_r(300)


def test_comparison_rows_match_the_file(sand_run):
    rows = validation.comparison_rows(sand_run)
    by_quantity = {r["quantity"]: r for r in rows}
    ens = sand_run.ens
    for q in ("length", "height_centre", "height", "incidence_angle", "takeoff_angle", "velocity"):
        assert by_quantity[q]["mean"] == ens.quantities[q].mean
        assert by_quantity[q]["stderr"] == ens.quantities[q].stderr
    assert by_quantity["velocity_flux"]["mean"] == ens.velocity_flux["value"]
    length = by_quantity["length"]
    assert length["observed"] == [8.0, 12.0]
    assert length["mean_inside_observed_range"] == (8.0 <= ens.quantities["length"].mean <= 12.0)
    assert by_quantity["height_centre"]["matches_observation"] and not by_quantity["height"]["matches_observation"]


def test_tables_written_as_markdown_and_csv(sand_run, tmp_path):
    table = validation.comparison_table(validation.comparison_rows(sand_run))
    md, path_csv = validation.write_table(table, str(tmp_path / "comparison"))
    lines = open(md, encoding="utf-8").read().splitlines()
    assert len(lines) == len(table) + 1 and lines[1].startswith("|---|")
    with open(path_csv, newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == table[0] and len(rows) == len(table)
    height = [r for r in rows if r[1] == "height_centre"][0]
    assert height[8] == "grain centre" and "**" not in "".join(height)


def test_stage_legend_names_the_laws_without_caveats():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    validation._velocity_lines(ax, {"sand": (9.4, 0.21)}, 5.0)
    labels = [line.get_label() for line in ax.get_lines()]
    plt.close(fig)
    assert len(labels) == 1 + len(validation.RECALLED_VELOCITY_LAWS)
    assert all(name in " ".join(labels) for name in validation.RECALLED_VELOCITY_LAWS)
    assert not any("unverified" in label or "recalled" in label for label in labels)


def test_velocity_fit_recovers_the_law():
    stages = np.array([1.2, 2.0, 3.0, 5.0])
    assert validation.velocity_fit(stages, 11.5 * (1 - 0.7 * stages ** -0.5)) == pytest.approx((11.5, 0.7))


def test_build_writes_every_table_and_figure(out_dir, tmp_path, captured):
    figures = str(tmp_path / "figures")
    written = validation.build(out_dir, figures, os.path.join(out_dir, "timing.txt"))
    for name, fig in captured.items():  # text of 8 pt or more; legends off the data (the joint's is boxed)
        assert_readable(fig["figure"], legends_inside=name.startswith("joint_"))
    names = {os.path.basename(p) for p in written}
    for name in ("comparison.md", "comparison.csv", "correlation.md", "hist_nino_garcia_1998_sand.png",
                 "joint_nino_garcia_1998_sand.png", "sensitivity_splash_law.png", "sensitivity_basset.png",
                 "sensitivity.md", "stage.png", "stage.csv", "timing.md"):
        assert name in names
        assert os.path.getsize(os.path.join(figures, name)) > 0
    with open(os.path.join(figures, "stage.csv"), newline="", encoding="utf-8") as fh:
        stage = list(csv.reader(fh))
    index_mean = read_ensemble(os.path.join(out_dir, "stage", "sand", "point_0001.h5")).quantities["length"].mean
    assert stage[2][:2] == ["sand", "3"] and stage[2][2].startswith(f"{index_mean:.3g} ")
    sensitivity = open(os.path.join(figures, "sensitivity.md"), encoding="utf-8").read()
    assert "| basset | off | sand |" in sensitivity and "| basset | creeping | sand |" in sensitivity
    timing = open(os.path.join(figures, "timing.md"), encoding="utf-8").read()
    assert "| run nino_garcia_1998_sand | 1.50 | 2.3 |" in timing


def test_a_variant_run_is_compared_with_the_nearest_case(out_dir, tmp_path):
    variant = tmp_path / "sand+variant.h5"
    os.symlink(os.path.join(out_dir, "runs", "nino_garcia_1998_sand.h5"), variant)
    run = validation.load_run(str(variant), observations.load_all())
    assert run.name == "sand+variant" and run.case.name == "nino_garcia_1998_sand"


def test_main_reports_a_file_that_is_not_an_ensemble(tmp_path, capsys):
    os.makedirs(tmp_path / "out" / "runs")
    (tmp_path / "out" / "runs" / "broken.h5").write_bytes(b"not hdf5")
    assert validation.main([str(tmp_path / "out"), "--figures", str(tmp_path / "f")]) == 2
    assert "broken.h5" in capsys.readouterr().err


def test_fill_document_replaces_only_the_marked_tables(tmp_path):
    (tmp_path / "comparison.md").write_text("| a |\n|---|\n| 1 |\n", encoding="utf-8")
    doc = tmp_path / "doc.md"
    doc.write_text("intro\n<!-- begin:table:comparison -->\nold\n<!-- end:table:comparison -->\nmiddle\n"
                   "<!-- begin:table:stage -->\nkept\n<!-- end:table:stage -->\n", encoding="utf-8")
    assert validation.fill_document(str(doc), str(tmp_path)) == ["comparison"]
    text = doc.read_text(encoding="utf-8")
    assert "| 1 |" in text and "old" not in text and "kept" in text and text.startswith("intro\n")


def test_batch_of_is_the_engines_split():
    """Batch k holds grains [k G / B, (k+1) G / B): 100 grains in 64 batches, the first holds grain 0 only."""
    batch = validation.batch_of(np.arange(100), 100)
    for k in range(64):
        assert list(np.flatnonzero(batch == k)) == list(range(k * 100 // 64, (k + 1) * 100 // 64))


def test_batch_mean_is_the_files_mean_and_stderr(sand_run):
    """Over every sampled hop, the batch estimator gives the file's own mean and stderr."""
    s, q = sand_run.ens.samples, sand_run.ens.quantities["length"]
    mean, err = validation.batch_mean(s["length"], s["grain"], sand_run.ens.grains)
    assert mean == pytest.approx(q.mean, rel=1e-12) and err == pytest.approx(q.stderr, rel=1e-9)


def test_cut_rows_keep_fewer_and_higher_hops(sand_run):
    rows = validation.cut_rows(sand_run, cuts=(-1.0, 0.5))  # -1: every hop, even below the random bed's crest
    kept = [float(r[2].rstrip(" %")) for r in rows]
    lowest = [float(r[5].split(" ± ")[0]) for r in rows]
    assert kept[0] == 100 and kept[1] < 100 and lowest[1] > lowest[0] and lowest[1] >= 0.5


def test_stage_points_carry_the_bed_phase(out_dir):
    """A moment-balance stage point: the moving grains' velocity and the rolling share from /rolling, the
    deposition share from the outcomes, the grains left at rest from /rest; the table shows them."""
    points = validation.sweep_points(os.path.join(out_dir, "stage", "sand", "index.h5"))
    ens = read_ensemble(os.path.join(out_dir, "stage", "sand", "point_0000.h5"))
    assert ens.rolling is not None and 0.0 <= ens.rolling["share_rolling"] <= 1.0
    assert ens.rolling["share_rest"] + ens.rolling["share_rolling"] + ens.rolling["share_flight"] == pytest.approx(1.0)
    p = points[0]
    assert p.mean["moving_velocity"] == ens.rolling["moving_velocity"]
    flown = sum(v for k, v in ens.outcomes.items() if k != "reentrainment")
    assert p.mean["deposition"] == ens.outcomes["deposition"] / flown
    assert p.mean["stayed_at_rest"] == ens.rest["stayed_at_rest"] / ens.grains
    table = validation.stage_table({"sand": points})
    assert table[0][-3:] == ["deposition %", "stayed at rest %", "rolling % of time"]
    assert table[1][-3] == f"{100 * p.mean['deposition']:.3g}"
    assert validation.fitted_velocity(points) == "moving_velocity"


def test_velocity_fit_leaves_out_stages_below_the_threshold():
    """u_p = a (u* - b u*c) holds above the threshold: points below tau*c (and NaN ones) do not move the fit."""
    stages = np.array([0.5, 0.7, 1.05, 1.5, 2.0, 3.0, 5.0])
    law = 11.5 * (1 - 0.7 * stages ** -0.5)
    law[:2] = [50.0, math.nan]  # far off the law: would spoil the fit if used
    assert validation.velocity_fit(stages, law) == pytest.approx((11.5, 0.7))


def test_lattice_amplitude_finds_a_comb_and_not_a_smooth_density():
    """A length density 1 + a cos(2 pi L) over whole periods gives a/2; a smooth one stays within the noise."""
    rng = np.random.default_rng(3)
    smooth = rng.gamma(4.0, 2.0, 200_000)
    amp, noise, n = validation.lattice_amplitude(smooth)
    assert n > 100_000 and amp < 4 * noise
    x = rng.uniform(1.5, 10.5, 400_000)  # rejection to 1 + 0.4 cos(2 pi L)
    comb = x[rng.uniform(0.0, 1.4, x.size) < 1.0 + 0.4 * np.cos(2 * np.pi * x)]
    amp, noise, _ = validation.lattice_amplitude(comb)
    assert amp == pytest.approx(0.2, abs=4 * noise)


def test_first_bin_ratio_counts_the_excess_of_short_hops():
    lengths = np.concatenate([np.full(300, 0.2), np.full(100, 0.7), np.full(100, 1.2), np.full(50, -0.2)])
    assert validation.first_bin_ratio(lengths) == pytest.approx(3.0)
    assert math.isnan(validation.first_bin_ratio(np.array([0.1, 5.0])))


def test_lattice_table_has_a_row_per_run(sand_run):
    table = validation.lattice_table([sand_run])
    assert table[1][0] == sand_run.name and int(table[1][1]) > 0 and float(table[1][2]) >= 0.0
