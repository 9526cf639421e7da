#!/usr/bin/env bash
# Regenerates tests/regression/reference.json: the means and outcome counts, as `saltation run --json` reports
# them, of every shipped scene (experiments/*.toml, at a fixed seed and a small size) and of every feature
# scene (tests/regression/scenes/*.toml, as they are). Results must only change on purpose, so a reason is
# required and kept in the file's history:
#   scripts/update_regression_reference.sh "why the results changed"
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -eq 1 ] && [ -n "$1" ] || { echo "usage: $0 \"why the results changed\"" >&2; exit 2; }
bin=${SALTATION_BUILD_DIR:-build}/saltation
ref=tests/regression/reference.json
threads=2
shipped_size=(ensemble.grains=200 ensemble.hops=20 ensemble.seed=12345)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# run SCENE [KEY=VALUE]...: its summary in $tmp/<n>.json, the scene and its overrides in $tmp/<n>.args
n=0
run() {
  local scene=$1 sets=() kv
  shift
  for kv in "$@"; do sets+=(--set "$kv"); done
  n=$((n + 1))
  printf '%s\n' "$scene" "$@" > "$tmp/$n.args"
  "$bin" run "$scene" "${sets[@]}" --threads "$threads" --quiet -o "$tmp/$n.h5" --json > "$tmp/$n.json"
}
for scene in experiments/*.toml; do run "$scene" "${shipped_size[@]}"; done
for scene in tests/regression/scenes/*.toml; do run "$scene"; done

/usr/bin/python3 - "$tmp" "$ref" "$threads" "$1" <<'PY'
import datetime, glob, json, os, sys
tmp, ref, threads, why = sys.argv[1:]
old = json.load(open(ref)) if os.path.exists(ref) else {}

def at(doc, pointer):
    for key in pointer.split("/")[1:]:
        doc = doc[key]
    return doc

def entry(run, overrides):
    means = [f"/quantities/{q}/mean" for q in run["quantities"]] + ["/rest_time/mean_D_ustar", "/velocity_flux/value"]
    counts = [f"/outcomes/{o}" for o in run["outcomes"]] + \
             ["/quantities/length/n", "/rest_time/n", "/rest_time/stayed_at_rest", "/hops_flown"]
    return {"set": overrides, "means": {p: at(run, p) for p in means}, "counts": {p: at(run, p) for p in counts}}

scenes = {}
for args in sorted(glob.glob(os.path.join(tmp, "*.args")), key=lambda a: int(os.path.basename(a)[:-5])):
    scene, *overrides = open(args).read().splitlines()
    run = json.load(open(args[:-5] + ".json"))
    scenes[scene] = entry(run, overrides)
    print(f"{scene}: {run['wall_time_s']:.3f} s")
out = {
    "about": "Means and outcome counts of every experiments/*.toml (with the overrides under 'set') and every "
             "tests/regression/scenes/*.toml at a fixed seed, as `saltation run --json` reports them at the "
             "JSON pointers given (tests/regression/test_regression.cpp). Regenerate on purpose only, with "
             "scripts/update_regression_reference.sh \"why\".",
    "threads": int(threads),
    "tolerance": {"mean_relative": 1e-9, "counts": "exact"},
    "scenes": dict(sorted(scenes.items())),
    "history": old.get("history", []) + [{"date": datetime.date.today().isoformat(), "why": why}],
}
with open(ref, "w") as f:
    json.dump(out, f, indent=2)
    f.write("\n")
PY
echo "wrote $ref"
