#pragma once
// The instruction-set namespace of the engine's header-only code (docs/architecture.md, "Instruction sets"), as
// Google Highway's HWY_NAMESPACE: each lane-width unit is compiled with SALTATION_ISA set to its instruction set
// (CMakeLists.txt), every other unit with the default `baseline`. The engine's templates and inline functions then
// have different symbols in each instruction set, so the linker cannot pick an AVX copy for baseline code,
// whatever the link order. Types that cross between units (the scene, the flight setup, the runners' interface)
// stay outside it.
#ifndef SALTATION_ISA
#define SALTATION_ISA baseline
#endif
#define SALTATION_ISA_BEGIN inline namespace SALTATION_ISA {
#define SALTATION_ISA_END }
