#!/usr/bin/env bash
# The bed's two models side by side on the default, sand and gravel scenes: the paper's bed (bed.geometry =
# regular, bed.entrainment = turbulent) against the default (the random bed and moment-balance pockets), as a
# markdown table on stdout (docs/validation.md, "The bed: paper's and default").
#   experiments/before_after.sh [GRAINS]    (default 1000 grains x 50 hops per scene; ~3 s on 2 cores)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=${SALTATION_BUILD_DIR:-$here/../build}/saltation
grains=${1:-1000}
[ -x "$bin" ] || { echo "error: $bin not found: build first" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
paper=(--set bed.geometry=regular --set bed.entrainment=turbulent)
for scene in default validation/nino_garcia_1998_sand validation/nino_1994_gravel_15mm; do
    name=$(basename "$scene")
    "$bin" run "$here/$scene.toml" --grains "$grains" --hops 50 "${paper[@]}" -q -o "$tmp/p.h5" --json \
        > "$tmp/$name.paper.json"
    "$bin" run "$here/$scene.toml" --grains "$grains" --hops 50 -q -o "$tmp/d.h5" --json > "$tmp/$name.default.json"
done
/usr/bin/python3 - "$tmp" <<'PY'
import json, sys, pathlib
tmp = pathlib.Path(sys.argv[1])
cols = ["length D", "height D (crests)", "height D (mean bed)", "takeoff deg", "incidence deg", "velocity u*",
        "r(inc, takeoff)", "deposition %", "re-entrained %", "rest D/u*", "stayed at rest", "rolling % of time",
        "hops/s"]
print("| scene | bed | " + " | ".join(cols) + " |")
print("|---" * (len(cols) + 2) + "|")
def q(j, k):
    v = j["quantities"][k]
    return f"{v['mean']:.3g} ± {v['stderr']:.2g}"
for name in ["default", "nino_garcia_1998_sand", "nino_1994_gravel_15mm"]:
    for bed in ["paper", "default"]:
        j = json.loads((tmp / f"{name}.{bed}.json").read_text())
        o, flown = j["outcomes"], j["hops_flown"]
        rest, rolling = j.get("rest_time") or {}, j.get("rolling") or {}
        row = [q(j, "length"), q(j, "height"), q(j, "height_mean_bed"), q(j, "takeoff_angle"),
               q(j, "incidence_angle"), q(j, "velocity"), f"{j['correlations']['incidence_takeoff']:.3f}",
               f"{100 * o['deposition'] / flown:.1f}",
               f"{100 * o['reentrainment'] / max(o['deposition'], 1):.1f}",
               f"{rest['mean_D_ustar']:.3g}" if rest.get("n") else "-",
               str(rest.get("stayed_at_rest", 0)),
               f"{100 * rolling['share_rolling']:.2f}" if rolling.get("share_rolling") is not None else "-",
               f"{j['hops_per_second']:.0f}"]
        label = "regular + turbulent" if bed == "paper" else "random + moment-balance"
        print(f"| {name} | {label} | " + " | ".join(row) + " |")
PY
