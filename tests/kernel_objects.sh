#!/usr/bin/env bash
# The kernel bodies live in their own objects only (sim/simd/kernel_*.cpp): no other object of
# the engine library holds an instantiation of the batched loops, and the AVX2 and AVX-512
# objects share no weak (inline or template) function with the rest of the program except ones
# defined before their #pragma GCC target (so the linker can never keep a wide-ISA copy that
# baseline code calls). usage: kernel_objects.sh libesv_engine.a
set -euo pipefail
lib="$1"
syms=$(nm -C -A "$lib" 2>/dev/null)
outside=$(grep -E 'Batched(Continuous|Sampled)Loop<' <<<"$syms" | grep -v -E '^[^:]*:kernel_[a-z0-9]+\.cpp\.o:' || true)
[ -z "$outside" ] || { echo "kernel instantiations outside sim/simd/kernel_*.cpp:"; head <<<"$outside"; exit 1; }
checked=0
for pair in avx2:4 avx512:8; do
  obj="kernel_${pair%%:*}.cpp.o"; w="${pair##*:}"
  weak=$(grep -E "^[^:]*:$obj:[0-9a-f]* [WV] " <<<"$syms" | sed -E 's/^[^ ]* [WV] //' || true)
  [ -n "$weak" ] || continue  # not built for this architecture
  checked=$((checked + 1))
  shared=$(grep -v -E ", $w(>|, )" <<<"$weak" | grep -v -x -E 'esv::BatchObserver::needs_output\(\) const|DW\.ref\.__gxx_personality_v0' || true)
  [ -z "$shared" ] || { echo "$obj shares weak functions not of width $w:"; head <<<"$shared"; exit 1; }
done
echo "ok ($checked wide-ISA objects checked)"
