#!/usr/bin/env bash
# Bit identity over the feature matrix (ctest: identity_matrix): every scene of tests/regression/scenes writes
# the same file at lane widths 1, 2, 4 and 8 (those this CPU runs; the same bits up to the stored scene's
# integrator.lanes line, h5_same.py), at 1 and 2 threads, and under mpirun at 2 and 3 ranks (byte for byte) when
# MPIEXEC is given; IDENTITY_WIDTHS (default "1 2 4 8") and IDENTITY_THREADS (default "1 2") narrow the matrix.   test_identity.sh CLI SCENE_DIR [MPIEXEC]
set -euo pipefail
cli=$1 scenes=$2 mpiexec=${3:-}
export OMPI_MCA_btl_vader_single_copy_mechanism=none
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
here=$(dirname "$0")
small=(--grains 40 --hops 8 -q)  # 40 grains: batches of one grain, so lanes and threads interleave them
fail() { echo "FAIL: $*"; exit 1; }
runs=0
for scene in "$scenes"/*.toml; do
  name=$(basename "$scene" .toml)
  "$cli" run "$scene" "${small[@]}" --threads 1 --set integrator.lanes=1 -o "$dir/ref.h5" >/dev/null
  for width in ${IDENTITY_WIDTHS:-1 2 4 8}; do
    for threads in ${IDENTITY_THREADS:-1 2}; do
      status=0
      "$cli" run "$scene" "${small[@]}" --threads "$threads" --set integrator.lanes=$width -o "$dir/w.h5" \
        >/dev/null 2>"$dir/err" || status=$?
      if [ "$status" -eq 2 ] && grep -q "this CPU runs at most" "$dir/err"; then continue; fi
      [ "$status" -eq 0 ] || fail "$name at width $width, $threads threads: exit $status: $(cat "$dir/err")"
      /usr/bin/python3 "$here/h5_same.py" "$dir/ref.h5" "$dir/w.h5" ||
        fail "$name: width $width, $threads threads differs from width 1"
      runs=$((runs + 1))
    done
  done
  if [ -n "$mpiexec" ]; then
    "$cli" run "$scene" "${small[@]}" --threads 1 -o "$dir/ref.h5" >/dev/null
    for ranks in 2 3; do
      "$mpiexec" --oversubscribe --allow-run-as-root -np "$ranks" "$cli" run "$scene" "${small[@]}" --threads 1 \
        -o "$dir/m.h5" >/dev/null
      cmp -s "$dir/ref.h5" "$dir/m.h5" || fail "$name: $ranks ranks differ from one process"
      runs=$((runs + 1))
    done
  fi
done
echo "identity matrix: $runs runs byte-identical to width 1"
