// Everything the batched kernels use except the vector code itself, included by each
// sim/simd/kernel_*.cpp BEFORE its `#pragma GCC target`: these inline functions and templates
// are then built for the baseline instruction set in every translation unit, so the linker can
// never keep an AVX2 or AVX-512 copy of a function that baseline code shares (an instruction the
// CPU lacks, reached from the scalar path).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <stdexcept>
#include <vector>

#include "core/case.h"
#include "core/delay_profile.h"
#include "core/dither.h"
#include "sim/batched_kernel.h"
#include "sim/batched_step_view.h"
#include "sim/continuous_loop.h"
#include "sim/loop_spec.h"
#include "sim/step_view.h"
