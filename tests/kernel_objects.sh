#!/usr/bin/env bash
# The kernel bodies live in their own objects only (sim/simd/kernel_*.cpp): no other object of
# the engine library holds an instantiation of the batched loops, and every weak (inline or
# template) function of the AVX2 and AVX-512 objects names that object's own inline namespace
# (sim/simd/kernel_target.h: isa_avx2, isa_avx512), so it is one no other object can define,
# except ones defined before their #pragma GCC target (so the linker can never keep a wide-ISA
# copy that baseline code calls, nor merge two kernels of the same width: AVX-512 and
# generic8). usage: kernel_objects.sh libesv_engine.a
set -euo pipefail
lib="$1"
syms=$(nm -C -A "$lib" 2>/dev/null)
outside=$(grep -E 'Batched(Continuous|Sampled)Loop<' <<<"$syms" | grep -v -E '^[^:]*:kernel_[a-z0-9]+\.cpp\.o:' || true)
[ -z "$outside" ] || { echo "kernel instantiations outside sim/simd/kernel_*.cpp:"; head <<<"$outside"; exit 1; }
checked=0
for isa in avx2 avx512; do
  obj="kernel_${isa}.cpp.o"
  grep -q -E "^[^:]*:$obj:" <<<"$syms" || continue  # not built for this architecture
  checked=$((checked + 1))
  weak=$(grep -E "^[^:]*:$obj:[0-9a-f]* [WV] " <<<"$syms" | sed -E 's/^[^ ]* [WV] //' || true)
  shared=$(grep -v -F "isa_$isa::" <<<"$weak" | grep -v -x -E '|esv::BatchObserver::needs_output\(\) const|DW\.ref\.__gxx_personality_v0' || true)
  [ -z "$shared" ] || { echo "$obj shares weak functions outside its namespace isa_$isa:"; head <<<"$shared"; exit 1; }
done
# Each kernel object defines its instantiations in its own namespace (none in plain esv::).
plain=$(grep -E '^[^:]*:kernel_[a-z0-9]+\.cpp\.o:[0-9a-f]* [TtWV] ' <<<"$syms" | grep -E ' esv::(simd::)?Batched(Continuous|Sampled)Loop<' || true)
[ -z "$plain" ] || { echo "kernel instantiations outside an isa_ namespace:"; head <<<"$plain"; exit 1; }
echo "ok ($checked wide-ISA objects checked)"
