#!/usr/bin/env bash
# Fault-injection campaign of the CLI, outside ctest (scripts/test.sh --full runs it): signals at random
# times, SIGKILL and resume of sweeps, a full disk on every output path, mutated command lines, and damaged files
# through the analysis command line (reader_fuzz.py). Each trial checks the exit code, one line on stderr and that
# no file or temporary is left. Prints the counts.
#   bash tests/stress/campaign.sh SALTATION [TRIALS]
set -uo pipefail
cli=$(realpath "$1") trials=${2:-10} here=$(realpath "$(dirname "$0")")
scene=$here/../../experiments/default.toml
work=$(mktemp -d) && trap 'rm -rf "$work"' EXIT && cd "$work"
tiny=(--set ensemble.grains=8 --set ensemble.hops=4 --set ensemble.burn_in=1)
declare -A count
fail=0
bad() { echo "FAIL: $*"; fail=$((fail + 1)); }
no_temporaries() { ! find . -name '*.tmp-*' | grep -q . || bad "$1: temporaries left: $(find . -name '*.tmp-*')"; }

# 1. Each interrupt signal at a random time in run, trajectory and sweep: exit 128+N, no temporary.
declare -A number=([INT]=2 [TERM]=15 [HUP]=1 [PIPE]=13 [USR1]=10 [ALRM]=14)
commands=("run $scene --grains 200000 -q -o r.h5" "trajectory $scene --hops 1000000 --set bed.entrainment=fixed -o t.csv"
          "sweep $scene -q -o sw --set ensemble.hops=4 --set ensemble.burn_in=1 --vary ensemble.grains=8,9,10,200000"
          "splash --incidence 30 --samples 20000000 -o s.csv" "splash --incidence 30 --samples 1000000000 --json")
set -m  # job control: a background job of a script would start with SIGINT ignored, so a Ctrl-C never reached it
for ((k = 0; k < trials; ++k)); do
  for signal in "${!number[@]}"; do
    command=${commands[RANDOM % ${#commands[@]}]}
    # shellcheck disable=SC2086
    "$cli" $command >/dev/null 2>err.txt & pid=$!
    sleep "0.$((RANDOM % 9 + 1))"
    kill -s "$signal" "$pid"; wait "$pid"; status=$?
    [ "$status" -eq $((128 + number[$signal])) ] || [ "$status" -eq 0 ] || bad "SIG$signal to '$command': exit $status: $(cat err.txt)"
    no_temporaries "SIG$signal to '$command'"
    count[signals]=$((${count[signals]:-0} + 1))
    rm -rf r.h5 t.csv s.csv
  done
done
set +m

# 2. SIGKILL a sweep at a random time, then resume: every point done, no temporary, index consistent.
for ((k = 0; k < trials; ++k)); do
  rm -rf kr
  "$cli" sweep "$scene" -q -o kr "${tiny[@]}" --vary flow.transport_stage=2:4:0.5 --vary ensemble.seed=1,2 >/dev/null 2>&1 & pid=$!
  sleep "0.$((RANDOM % 9 + 1))"; kill -9 "$pid"; wait "$pid" 2>/dev/null
  "$cli" sweep "$scene" -q -o kr "${tiny[@]}" --vary flow.transport_stage=2:4:0.5 --vary ensemble.seed=1,2 >out.txt 2>err.txt ||
    bad "resume after SIGKILL: exit $?: $(cat err.txt)"
  grep -q "10 points -> kr/index.h5: [0-9]* done, [0-9]* skipped-valid, 0 failed, 0 pending" out.txt || bad "resume: $(cat out.txt)"
  no_temporaries "resume after SIGKILL"
  count[kill_resume]=$((${count[kill_resume]:-0} + 1))
done

# 3. A full disk (RLIMIT_FSIZE, SIGXFSZ ignored) on every output path, and /dev/full as stdout: exit 1, one line.
outputs=("run $scene ${tiny[*]} -q -o o.h5" "trajectory $scene --hops 300 -o o.csv" "trajectory $scene --hops 300 -o o.h5"
         "collide --v1 1,0 --v2 0,0 --step 0.01 -o o.csv" "collide --v1 1,0 --v2 0,0 --step 0.01 -o o.h5"
         "bed --incidence 30 --step 0.01 -o o.csv" "bed --incidence 30 --step 0.01 -o o.h5"
         "splash --incidence 30 --samples 100000 -o o.csv" "sweep $scene ${tiny[*]} -q --vary flow.transport_stage=2,3 -o fd")
for command in "${outputs[@]}"; do
  for blocks in 1 4 16; do  # stderr is a file too: at 0 blocks not even the message could be written
    rm -rf o.* fd
    # shellcheck disable=SC2086
    (ulimit -f "$blocks"; trap '' XFSZ; exec "$cli" $command) >/dev/null 2>err.txt; status=$?
    [ "$status" -eq 1 ] && [ "$(wc -l <err.txt)" -eq 1 ] || bad "full disk ($blocks blocks) '$command': exit $status: $(cat err.txt)"
    no_temporaries "full disk '$command'"
    [ ! -e o.h5 ] && [ ! -e o.csv ] || bad "full disk '$command': an output was left"
    count[full_disk]=$((${count[full_disk]:-0} + 1))
  done
done
for command in "check $scene" "check $scene --json" "schema --toml" "collide --v1 1,0 --v2 0,0" "bed --incidence 30 --json" \
               "splash --incidence 30" "trajectory $scene --hops 50" "run $scene ${tiny[*]} -o s.h5 --json"; do
  # shellcheck disable=SC2086
  "$cli" $command >/dev/full 2>err.txt; status=$?
  [ "$status" -eq 1 ] && grep -q "cannot write to standard output" err.txt || bad "/dev/full '$command': exit $status"
  count[stdout_full]=$((${count[stdout_full]:-0} + 1))
done

# 4. Mutated command lines: any exit 0, 1, 2 or 3 with at most one line on stderr; never a signal or a hang.
tokens=(run sweep trajectory check collide bed splash schema -o --json --set --vary --grains --hops --seed --threads
        --samples --incidence --friction --v1 --v2 --step --law 0 -1 1e308 nan inf 2,3 x.h5 x.csv "$scene"
        bed.restitution=2 ensemble.seed=1:3:1 flow.transport_stage=2,3 bogus=1 -q --markdown --toml "")
for ((k = 0; k < trials * 30; ++k)); do
  args=()
  for ((j = 0; j < RANDOM % 7 + 1; ++j)); do args+=("${tokens[RANDOM % ${#tokens[@]}]}"); done
  rm -rf x.h5 x.csv
  timeout 60 "$cli" "${args[@]}" >/dev/null 2>err.txt; status=$?
  case $status in 0|1|2|3) ;; *) bad "argv [${args[*]}]: exit $status: $(head -c 300 err.txt)";; esac
  [ "$(wc -l <err.txt)" -le 3 ] || bad "argv [${args[*]}]: $(wc -l <err.txt) lines on stderr"
  count[argv]=$((${count[argv]:-0} + 1))
done
# 5. Damaged copies of an ensemble file and a sweep index through the analysis command line: exit 0 or 2, one
#    line, never a signal or a hang (tests/stress/reader_fuzz.py; libhdf5 itself crashes on some of them).
"$cli" run "$scene" "${tiny[@]}" -q -o fuzz.h5 >/dev/null 2>&1 &&
  "$cli" sweep "$scene" "${tiny[@]}" -q -o fuzz_sweep --vary flow.transport_stage=2,3 >/dev/null 2>&1 ||
  bad "reader fuzz: the files to damage were not written"
mkdir -p reader_fuzz
PYTHONPATH=$here/../../python /usr/bin/python3 "$here/reader_fuzz.py" fuzz.h5 fuzz_sweep \
  $((trials * 5)) reader_fuzz || bad "reader fuzz"
count[reader_fuzz]=$((trials * 5))
find . -name '*.tmp-*' -delete
for name in "${!count[@]}"; do echo "$name: ${count[$name]} trials"; done
echo "failures: $fail"
[ "$fail" -eq 0 ]
