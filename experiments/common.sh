# Sourced by experiments/figNN.sh. Usage of every figure script: figNN.sh [OUT_DIR] (default out/figures).
# The CLI is ${SALTATION_BUILD_DIR:-<repo>/build}/saltation.
set -euo pipefail
out=${1:-out/figures}
mkdir -p "$out"
bin=${SALTATION_BUILD_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/build}/saltation
if [ ! -x "$bin" ]; then
  echo "error: $bin not found: build the project or set SALTATION_BUILD_DIR" >&2
  exit 2
fi

# run_json DEST ARGS...: runs the CLI and stores its stdout (one JSON object) in DEST, atomically.
run_json() {
  local dest=$1
  shift
  "$bin" "$@" > "$dest.tmp" || { local rc=$?; rm -f "$dest.tmp"; return "$rc"; }
  mv "$dest.tmp" "$dest"
}

# json_line KEY=VALUE... -- ARGS...: prints the CLI's JSON object with the KEY=VALUE numbers
# prepended, on one line (for .jsonl files).
json_line() {
  local prefix=""
  while [ "$1" != "--" ]; do prefix+="\"${1%%=*}\": ${1#*=}, "; shift; done
  shift
  local obj
  obj=$("$bin" "$@")
  obj=${obj#*\{}
  printf '{%s%s\n' "$prefix" "$(printf '%s' "$obj" | tr -d '\n')"
}
