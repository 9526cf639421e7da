#!/usr/bin/env bash
# Regenerates every validation figure and table of docs/validation.md from scratch:
#   1. runs:        the validation scenes (experiments/validation/*.toml) at 1e4 grains x 50 hops, with
#                   the per-hop samples the incidence-takeoff correlation and its uncertainty need;
#   2. sensitivity: one `saltation sweep` per model parameter, for sand and gravel (15 mm);
#   3. stage:       tau*/tau*c from 0.5 to 5 for sand and gravel (15 mm);
#   4. figures:     tables (markdown + CSV) and figures into docs/figures/validation/.
#
#   bash experiments/validate.sh [OUT_DIR]      # default out/validation; every run starts afresh
#
# Environment: SALTATION_BUILD_DIR (default build/), THREADS (default 2), NICE (default 10), FIGURES (default
# docs/figures/validation), DOCUMENT (default docs/validation.md: its marked tables are refilled), STEPS (default
# "runs sensitivity stage figures"), RESUME=1 keeps OUT_DIR (a rerun
# on a changed engine must not: sweeps skip points whose scene and version are unchanged), and SCALE (default
# 1; e.g. 0.05 for a quick smoke run: every grain count is multiplied by it).
# Timing on 2 shared cores: docs/validation.md ("Reproducing").
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BIN=${SALTATION_BUILD_DIR:-$ROOT/build}/saltation
OUT=${1:-$ROOT/out/validation}
FIGURES=${FIGURES:-$ROOT/docs/figures/validation}
THREADS=${THREADS:-2}
STEPS=${STEPS:-runs sensitivity stage figures}
SCALE=${SCALE:-1}
RUN=(nice -n "${NICE:-10}" "$BIN")
SCENES=$ROOT/experiments/validation
SAND=$SCENES/nino_garcia_1998_sand.toml
GRAVEL=$SCENES/nino_1994_gravel_15mm.toml

[ -x "$BIN" ] || { echo "validate.sh: no saltation binary at $BIN (build first, or set SALTATION_BUILD_DIR)" >&2; exit 2; }
[ "${RESUME:-0}" = 1 ] || rm -rf "$OUT"
mkdir -p "$OUT/runs" "$OUT/sensitivity" "$OUT/stage" "$FIGURES"
TIMING=$OUT/timing.txt
start_all=$(date +%s)

grains() { /usr/bin/python3 -c "print(max(64, round($1 * $SCALE)))"; }
timed() {  # timed NAME CMD...: runs CMD, appends its wall and CPU (user + system) time to $TIMING
    local name=$1; shift
    /usr/bin/time -a -o "$TIMING" -f "$name|%e|%U|%S" "$@"
}

runs() {  # the validation scenes at their own size (1e4 x 50), every recorded hop kept in /samples
    local scene name n
    for scene in "$SCENES"/*.toml; do
        name=$(basename "$scene" .toml)
        n=$(grains 10000)
        timed "run $name" "${RUN[@]}" run "$scene" --grains "$n" --samples $((n * 50)) --threads "$THREADS" \
            --quiet -o "$OUT/runs/$name.h5" > "$OUT/runs/$name.txt"
    done
    # sand with the Basset history force (Mei-Adrian kernel): |F_B|/|F_D| ~ 0.4 for these sand hops, so the
    # physically complete model; off in the scenes for the cost (~6x) and comparability (docs/validation.md)
    timed "run sand+basset" "${RUN[@]}" run "$SAND" --set forces.basset=on --grains "$n" --samples $((n * 50)) \
        --threads "$THREADS" --quiet -o "$OUT/runs/nino_garcia_1998_sand+basset.h5" > "$OUT/runs/sand+basset.txt"
}

# One sensitivity sweep: sweep MATERIAL NAME GRAINS --vary KEY=VALUES [--set ...]
sweep() {
    local material=$1 name=$2 n; n=$(grains "$3"); shift 3
    local scene=$SAND; [ "$material" = gravel ] && scene=$GRAVEL
    timed "sensitivity $material $name" "${RUN[@]}" sweep "$scene" "$@" --set ensemble.grains="$n" \
        --set ensemble.hops=50 --threads "$THREADS" --quiet -o "$OUT/sensitivity/$material/$name" > /dev/null
}

sensitivity() {  # one sweep per parameter; the scene's own value is one of the points of each
    local m size
    for m in sand gravel; do
        size=2000; [ "$m" = gravel ] && size=1000   # gravel hops cost ~8x the solver steps of sand hops
        sweep $m restitution $size --vary bed.restitution=0.5,0.65,0.75,0.85,0.95
        sweep $m friction $size --vary bed.friction=0.0,0.1,0.2,0.4
        sweep $m restitution_model $size --vary bed.restitution_model=constant,stokes
        sweep $m lift_coefficient $size --vary forces.lift_coefficient=0.0,0.1,0.2,0.3,0.4
        sweep $m added_mass $size --vary forces.added_mass_coefficient=0.0,0.5,1.0
        sweep $m turbulence $size --vary flow.turbulence=none,nezu-nakagawa
        sweep $m splash_law $size --vary bed.collision_angle_pdf=uniform,landing-position
        sweep $m entrainment $size --vary bed.entrainment=fixed,turbulent,moment-balance
        sweep $m bed_geometry $size --vary bed.geometry=regular,random
        sweep $m elevation_sd $size --vary bed.elevation_sd_D=0.0,0.1,0.2,0.3
        sweep $m pivot_angle $size --vary bed.pivot_angle_mean_deg=45,50,60,70
        sweep $m grain_collisions $size --vary grain_collisions.mode=none,mean-force,stochastic \
            --set grain_collisions.concentration=0.01
        # Basset: ~6x slower per hop; "off" is the scene's own value (the other sweeps' reference points)
        sweep $m basset $((size / 4)) --vary forces.basset_kernel=mei-adrian,creeping --set forces.basset=on
    done
}

stage() {  # tau*/tau*c from below the threshold of motion to 5
    local stages=0.5,0.7,1.05,1.25,1.5,2.0,2.5,3.0,4.0,5.0
    # hops up to 5x the scenes' at tau*/tau*c = 5; a point where no grain left its pocket does not stop the others
    local lengths=(--set histograms.length.min=-10 --set histograms.length.max=250 --set histograms.length.bins=520)
    timed "stage sand" "${RUN[@]}" sweep "$SAND" --vary flow.transport_stage=$stages "${lengths[@]}" \
        --set ensemble.grains="$(grains 2000)" --threads "$THREADS" --quiet -o "$OUT/stage/sand" > /dev/null ||
        echo "validate.sh: a sand stage point did not finish (its error: $OUT/stage/sand/index.h5)" >&2
    timed "stage gravel" "${RUN[@]}" sweep "$GRAVEL" --vary flow.transport_stage=$stages "${lengths[@]}" \
        --set ensemble.grains="$(grains 1000)" --threads "$THREADS" --quiet -o "$OUT/stage/gravel" > /dev/null ||
        echo "validate.sh: a gravel stage point did not finish (its error: $OUT/stage/gravel/index.h5)" >&2
}

figures() {
    timed "figures and tables" env PYTHONPATH="$ROOT/python" /usr/bin/python3 -m saltation.analysis.validation \
        "$OUT" --figures "$FIGURES" --timing "$TIMING" --document "${DOCUMENT:-$ROOT/docs/validation.md}"
}

for step in $STEPS; do "$step"; done
echo "total|$(( $(date +%s) - start_all ))|threads $THREADS|scale $SCALE" >> "$TIMING"
cat "$TIMING"
