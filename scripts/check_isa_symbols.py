#!/usr/bin/env python3
"""Checks that no AVX code can reach baseline code through the linker (docs/architecture.md, "Instruction sets").

The engine's units for AVX2 and AVX-512 (build/CMakeFiles/saltation_flight.dir/generated/engine_*_{4,8}.cpp.o)
keep their own code in the namespace saltation::avx2 or ::avx512. A weak symbol they define outside it (a
template or inline function of the standard library, Boost or a shared type) may be the copy the linker keeps
for every unit, baseline ones included, whatever the link order. This fails when such a symbol's code contains
a VEX or EVEX instruction (one that faults on a CPU without AVX), naming it.
    check_isa_symbols.py BUILD_DIR
"""
import glob
import re
import subprocess
import sys

VECTOR = re.compile(r"^\s*[0-9a-f]+:\s+(v[a-z0-9]+|kmov[a-z]*)\b|%[yz]mm|%k[0-7]\b")


def weak_functions(obj, isa):
    """Mangled names of the weak functions defined in obj outside saltation::<isa>."""
    out = subprocess.run(["nm", "--defined-only", obj], capture_output=True, text=True, check=True).stdout
    names = [line.split()[2] for line in out.splitlines() if len(line.split()) == 3 and line.split()[1] == "W"]
    demangled = subprocess.run(["c++filt"], input="\n".join(names), capture_output=True, text=True).stdout.split("\n")
    return {m: d for m, d in zip(names, demangled) if f"::{isa}::" not in d and not m.startswith(f"_ZN9saltation{len(isa)}{isa}")}


def vector_code(obj):
    """Symbol -> whether its disassembly has a VEX/EVEX instruction."""
    out = subprocess.run(["objdump", "-d", "--no-show-raw-insn", obj], capture_output=True, text=True, check=True).stdout
    found, current = {}, None
    for line in out.splitlines():
        label = re.match(r"^[0-9a-f]+ <(.+)>:$", line)
        if label:
            current = label.group(1)
            found.setdefault(current, False)
        elif current and VECTOR.search(line):
            found[current] = True
    return found


def main(build):
    units = glob.glob(f"{build}/CMakeFiles/saltation_flight.dir/generated/engine_*_[48].cpp.o")
    if not units:
        print(f"check_isa_symbols: no AVX engine units under {build}", file=sys.stderr)
        return 2
    hazards = 0
    for obj in sorted(units):
        isa = "avx512" if obj.endswith("_8.cpp.o") else "avx2"
        code = vector_code(obj)
        for mangled, name in sorted(weak_functions(obj, isa).items()):
            if code.get(mangled):
                hazards += 1
                print(f"{obj.rsplit('/', 1)[-1]}: AVX code in weak symbol outside saltation::{isa}: {name}")
    print(f"check_isa_symbols: {len(units)} units, {hazards} weak symbols with AVX code outside their namespace")
    return 1 if hazards else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "build"))
