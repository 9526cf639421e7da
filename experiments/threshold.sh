#!/usr/bin/env bash
# The threshold of motion of bed.entrainment = "moment-balance" (docs/model.md, "Pockets and rolling"): the
# fraction of grains at rest in a pocket that leave it within bed.max_rest_time_D_ustar against tau*/tau*c,
# for the sand scene, by build/bench_threshold; the table in OUT/threshold.txt, the figure in OUT/threshold.png.
#   experiments/threshold.sh [OUT_DIR] [GRAINS]   (defaults out/figures, 200; ~5 s)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-out/figures}
grains=${2:-200}
bench=${SALTATION_BUILD_DIR:-$here/../build}/bench_threshold
[ -x "$bench" ] || { echo "error: $bench not found: build the target bench_threshold" >&2; exit 2; }
mkdir -p "$out"
"$bench" "$here/validation/nino_garcia_1998_sand.toml" "$grains" 0.3 0.5 0.7 1 1.5 2 3 > "$out/threshold.tmp"
mv "$out/threshold.tmp" "$out/threshold.txt"
/usr/bin/python3 - "$out/threshold.txt" "$out/threshold.png" <<'PY'
import sys
import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
d = np.loadtxt(sys.argv[1], skiprows=1)
fig, ax = plt.subplots(figsize=(5, 3.5))
ax.errorbar(d[:, 0], d[:, 1], yerr=d[:, 2], marker="o", capsize=3)
ax.axhline(0.05, color="grey", lw=0.8, ls="--")
ax.set_xscale("log")
ax.set_xticks([0.3, 0.5, 0.7, 1, 1.5, 2, 3])
ax.set_xticklabels(["0.3", "0.5", "0.7", "1", "1.5", "2", "3"])
ax.minorticks_off()
ax.set_xlabel(r"$\tau^*/\tau^*_c$")
ax.set_ylabel("fraction leaving within the longest rest")
ax.set_title("moment-balance entrainment, sand D = 0.5 mm", fontsize=9)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=200)
PY
