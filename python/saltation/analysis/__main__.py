"""saltation.analysis: summarise, compare and plot the files the `saltation` CLI writes.

    PYTHONPATH=python /usr/bin/python3 -m saltation.analysis summary FILE.h5 [--plot PNG]
    PYTHONPATH=python /usr/bin/python3 -m saltation.analysis plot FILE.h5 -o DIR [--pdf]
    PYTHONPATH=python /usr/bin/python3 -m saltation.analysis compare FILE.h5 [--data NAME] [--force] [-o PNG] [--json]
    PYTHONPATH=python /usr/bin/python3 -m saltation.analysis figures DATA_DIR [--out DIR] [--only fig02 ...] [--pdf]
    PYTHONPATH=python /usr/bin/python3 -m saltation.analysis sweep DIR/index.h5 [--x KEY] [--y Q] [-o PNG] [--csv CSV] [--pdf]

Figures are PNG at 200 dpi; --pdf also writes a PDF next to each.

A file this package cannot read (wrong type, version or structure, damaged) exits with code 2 and a
one-line message; each file is read in a child process, so that one on which libhdf5 itself crashes or hangs
does too (docs/file_format.md, "Reading a damaged file").
"""
import argparse
import json
import os
import sys

from . import comparison, observations
from .reader import Ensemble, SaltationFileError, read_ensemble, read_file


def _cell(value) -> str:
    return f"{value:.6g}" if isinstance(value, float) else str(value)


def _table(header, rows) -> str:
    widths = [max([len(h)] + [len(r[k]) for r in rows]) for k, h in enumerate(header)]
    lines = [header] + rows
    return "\n".join("  ".join(c.ljust(w) if k == 0 else c.rjust(w) for k, (c, w) in enumerate(zip(line, widths)))
                     for line in lines)


def ensemble_summary(ens: Ensemble) -> str:
    """Every quantity of the file (mean, stderr, std, n, underflow, overflow, nonfinite), the joint
    histograms (r, pairs outside the bins, non-finite pairs), the outcomes and the run's warnings."""
    header = ["quantity", "units", "mean", "stderr", "std", "n", "underflow", "overflow", "nonfinite"]
    rows = [[q.name, q.units] + [_cell(v) for v in (q.mean, q.stderr, q.std, q.n, q.underflow, q.overflow,
                                                    q.nonfinite)]
            for q in ens.quantities.values()]
    lines = [f"{ens.path}: saltation-ensemble {ens.version[0]}.{ens.version[1]}, {ens.grains} grains x "
             f"{ens.hops_per_grain} hops (+{ens.burn_in} burn-in), seed {ens.seed}, {ens.program_version}",
             _table(header, rows)]
    if ens.velocity_flux:
        lines.append(f"velocity_flux: {_cell(ens.velocity_flux['value'])} +- {_cell(ens.velocity_flux['stderr'])} "
                     f"{ens.velocity_flux['units']}")
    lines += [f"joint {j.name}: r = {_cell(j.r)}, n = {j.n}, outside = {j.outside}, nonfinite = {j.nonfinite}"
              for j in ens.joint.values()]
    lines += [f"warning: {w}" for w in ens.warnings]
    lines.append("outcomes: " + ", ".join(f"{k}={v}" for k, v in sorted(ens.outcomes.items())))
    return "\n".join(lines)


def trajectory_summary(tr) -> str:
    """One row per hop: its outcome and every /hops column of the file."""
    header = ["hop", "outcome"] + list(tr.hops)
    rows = [[str(k), outcome] + [_cell(float(col[k])) for col in tr.hops.values()]
            for k, outcome in enumerate(tr.outcomes)]
    samples = len(next(iter(tr.points.values())))
    return (f"{tr.path}: saltation-trajectory {tr.version[0]}.{tr.version[1]}, {samples} samples, "
            f"{len(tr.outcomes)} hops, seed {tr.seed}\n" + _table(header, rows))


def summary(args) -> int:
    data = read_file(args.file, args.isolate)
    if not isinstance(data, Ensemble):
        print(trajectory_summary(data))
        return 0
    print(ensemble_summary(data))
    if args.plot:
        from . import plotting
        for path in plotting.plot_histograms(data, args.plot):
            print(f"figure: {path}")
    return 0


def plot(args) -> int:
    from . import plotting
    for path in plotting.plot_file(read_file(args.file, args.isolate), args.output, args.pdf):
        print(path)
    return 0


def compare(args) -> int:
    ens = read_ensemble(args.file, args.isolate)
    try:
        case = comparison.select(ens, observations.load_all(), args.data)
        reason = comparison.mismatch(ens, case)
    except (comparison.MismatchError, observations.ObservationDataError) as e:
        print(f"saltation.analysis: compare: {e}", file=sys.stderr)
        return 2
    if reason and not args.force:
        print(f"saltation.analysis: compare: {reason}; pass --force to compare anyway", file=sys.stderr)
        return 2
    if reason:
        print(f"saltation.analysis: compare: warning: {reason} (compared anyway, --force)", file=sys.stderr)
    rows, corr = comparison.compare(ens, case), comparison.correlations(ens, case)
    png = args.output or os.path.splitext(args.file)[0] + f"_{case.name}.png"
    from . import plotting
    figures = plotting.plot_comparison(ens, png, case, args.pdf)
    if args.json:
        print(json.dumps({"file": args.file, "figure": png, "observations": case.name,
                          "citation": case.citation_text(), "forced": bool(reason), "rows": rows,
                          "correlations": corr}, indent=2))
    else:
        comparison.print_table(ens, case, rows, corr)
        print("\n".join(f"figure: {path}" for path in figures))
    return 0


def figures(args) -> int:
    from . import plotting
    unknown = sorted(set(args.only or ()) - set(plotting.FIGURES))
    if unknown:
        print(f"saltation.analysis: figures --only: unknown {unknown}, choose from {sorted(plotting.FIGURES)}",
              file=sys.stderr)
        return 2
    try:
        paths = plotting.draw_figures(args.data, args.out or args.data, args.only, args.pdf)
    except OSError as e:  # a data file experiments/figNN.sh has not written
        print(f"saltation.analysis: figures: {e}", file=sys.stderr)
        return 2
    print("\n".join(paths))
    return 0


def sweep(args) -> int:
    from . import sweep as study
    index = study.read_index(args.index, args.isolate)
    x = args.x or next(iter(index.keys))
    png = args.output or os.path.join(os.path.dirname(args.index), f"{args.y}_vs_{x}.png")
    try:
        paths = study.plot(index, x, args.y, png, args.pdf, args.isolate)
    except ValueError as e:  # a key or quantity the index does not have
        print(f"saltation.analysis: sweep: {e}", file=sys.stderr)
        return 2
    if args.csv:
        with open(args.csv, "w", newline="") as out:
            study.write_csv(index, out)
        print(f"table: {args.csv}")
    print("\n".join(f"figure: {path}" for path in paths))
    return 0


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="saltation.analysis", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("summary", help="table of every quantity in an ensemble file (or every hop of a trajectory)")
    s.add_argument("file", help="an HDF5 file written by `saltation run` or `saltation trajectory`")
    s.add_argument("--plot", metavar="PNG", help="also draw the histogram of every quantity to PNG")
    s.set_defaults(func=summary)
    g = sub.add_parser("plot", help="histograms of every quantity (mean +- stderr), the joint histograms, or a "
                       "trajectory's path, into a directory")
    g.add_argument("file", help="an HDF5 file written by `saltation run` or `saltation trajectory`")
    g.add_argument("-o", "--output", required=True, metavar="DIR", help="directory for the figures "
                   "(FILE_histograms.png, FILE_hist_Q.png, FILE_joint_NAME.png; FILE_path.png for a trajectory)")
    g.add_argument("--pdf", action="store_true", help="also write a PDF next to each PNG")
    g.set_defaults(func=plot)
    c = sub.add_parser("compare", help="compare an ensemble with flume observations (python/saltation/data/)")
    c.add_argument("file", help="an HDF5 file written by `saltation run`")
    c.add_argument("--data", metavar="NAME", help="the observation set (a case of python/saltation/data/*.toml; "
                   "default: the one whose grain size is nearest the run's)")
    c.add_argument("--force", action="store_true", help="compare even when the grain size or regime differs "
                   "(prints a warning); without it such a comparison exits with code 2")
    c.add_argument("-o", "--output", help="PNG of the histograms (default: next to the input, _NAME.png)")
    c.add_argument("--json", action="store_true", help="print the comparison as JSON instead of a table")
    c.add_argument("--pdf", action="store_true", help="also write a PDF next to each PNG")
    c.set_defaults(func=compare)
    f = sub.add_parser("figures", help="draw the paper's figures from the data of experiments/figNN.sh")
    f.add_argument("data", help="directory written by experiments/figNN.sh")
    f.add_argument("--out", help="where the PNGs go (default: the data directory)")
    f.add_argument("--only", nargs="+", metavar="FIG", help="draw only these figures (fig02 ... fig11)")
    f.add_argument("--pdf", action="store_true", help="also write a PDF next to each PNG")
    f.set_defaults(func=figures)
    w = sub.add_parser("sweep", help="plot a statistic of a parameter sweep against one varied key; export CSV")
    w.add_argument("index", help="DIR/index.h5 written by `saltation sweep`")
    w.add_argument("--x", help="the varied key on the x axis (default: the first --vary key)")
    w.add_argument("--y", default="length", help="the quantity whose mean is plotted (default: length)")
    w.add_argument("-o", "--output", help="PNG of the plot (default: Y_vs_X.png next to the index)")
    w.add_argument("--csv", help="also write the index as CSV, one row per point")
    w.add_argument("--pdf", action="store_true", help="also write a PDF next to each PNG")
    w.set_defaults(func=sweep)
    return p


def main(argv=None, isolate: bool = False) -> int:
    """The command line on argv; with `isolate`, every file is read in a child process (isolation.py)."""
    args = parser().parse_args(argv)
    args.isolate = isolate
    try:
        return args.func(args)
    except SaltationFileError as e:
        print(f"saltation.analysis: {e}", file=sys.stderr)
        return 2


def run() -> int:
    """main() for a shell: a reader that stops early (`| head`) ends the output quietly, as for a C program
    killed by SIGPIPE (exit 141), not with a BrokenPipeError traceback."""
    try:
        code = main(isolate=True)
        sys.stdout.flush()
        return code
    except BrokenPipeError:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # Python flushes stdout again at exit
        return 128 + 13


if __name__ == "__main__":
    sys.exit(run())
