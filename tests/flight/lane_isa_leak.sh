#!/usr/bin/env bash
# The AVX2 and AVX-512 engine units (widths 4 and 8) must not leak their instructions into baseline code: where a
# template (Boost's error paths, std::string) is instantiated both there and in a baseline unit, the linked
# binary must hold the baseline copy (the linker keeps the first; CMakeLists.txt lists the AVX units last).
# Usage: lane_isa_leak.sh OBJECT_DIR BINARY. Fails naming the symbol whose linked copy uses VEX/EVEX registers.
set -euo pipefail
objects=$1 binary=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
weak() { nm --defined-only "$@" 2>/dev/null | awk '$2 ~ /^[WVu]$/ {print $3}' | sort -u; }
weak $(find "$objects" -name 'engine_*_[48].cpp.o') > "$tmp/lanes"
weak $(find "$objects" -name '*.o' ! -name 'engine_*_[48].cpp.o') > "$tmp/others"
comm -12 "$tmp/lanes" "$tmp/others" | grep -v '^_ZT[ISV]\|^DW\.ref' > "$tmp/shared" || true
[ -s "$tmp/lanes" ] || { echo "no lane objects under $objects" >&2; exit 1; }
status=0
while read -r sym; do
  if objdump -d --no-show-raw-insn "$binary" --disassemble="$sym" | grep -qE '%[yz]mm|%k[0-7]'; then
    echo "lane instructions leaked into $(echo "$sym" | c++filt)" >&2
    status=1
  fi
done < "$tmp/shared"
echo "checked $(wc -l < "$tmp/shared") symbols shared by the lane units and the baseline"
exit $status
