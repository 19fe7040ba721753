// The body of BatchedCaseChecks' step, included twice by batched_case_checks.cpp: under
// #pragma GCC target(avx512...) with ESV_STEP = BatchedChecksStepAvx512, and portable with
// ESV_STEP = BatchedChecksStepPortable. Its vector helpers are defined here too, so that each
// copy is lowered for its own instruction set. Only compares, selects, masks and sign clearing:
// exact in any instruction set, so both copies give the same bits.
struct ESV_STEP {
  using Lanes = BatchedCaseChecks::Lanes;
  using LaneInts = BatchedCaseChecks::LaneInts;
  static constexpr int W = BatchedCaseChecks::W;
  static constexpr int kMaxN = BatchedCaseChecks::kMaxN;

  static Lanes load(const double* p) {
    Lanes v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  static Lanes abs(Lanes x) {  // std::abs bit for bit: clear the sign bit
    return __builtin_bit_cast(Lanes, __builtin_bit_cast(LaneInts, x) & 0x7fffffffffffffffLL);
  }
  static Lanes select(LaneInts mask, Lanes if_true, Lanes if_false) {
    return mask ? if_true : if_false;
  }
  static bool any(LaneInts m) {
    LaneInts a = m | __builtin_shufflevector(m, m, 4, 5, 6, 7, 0, 1, 2, 3);
    a |= __builtin_shufflevector(a, a, 2, 3, 0, 1, 6, 7, 4, 5);
    a |= __builtin_shufflevector(a, a, 1, 0, 3, 2, 5, 4, 7, 6);
    return a[0] != 0;
  }
  // Bit l set iff lane l of m is true; AVX-512 reads it off the sign bits in one instruction
  // (the shuffle reduction of any() was the longest chain of the step).
  static std::uint32_t bits(LaneInts m) {
#ifdef ESV_STEP_AVX512
    return _mm512_movepi64_mask(__builtin_bit_cast(__m512i, m));
#else
    if (!any(m)) return 0;
    std::uint32_t b = 0;
    for (int l = 0; l < W; ++l) b |= (m[l] != 0 ? 1u : 0u) << l;
    return b;
#endif
  }
  // TailMax: m = (a > m or a is NaN) ? (NaN ? inf : a) : m, on the live lanes.
  static Lanes running_max(Lanes m, Lanes a, LaneInts live) {
    const LaneInts nan = a != a;
    const Lanes value = select(nan, Lanes{} + detail::kInf, a);
    return select(live & ((a > m) | nan), value, m);
  }

  // Dimension N at compile time: the coordinate loops unroll and the lanes stay in registers.
  template <int N>
  static void run_n(BatchedCaseChecks& c, const BatchedStepView& b) {
    BatchedCaseChecks::Batch& s = c.batches_[static_cast<std::size_t>(b.first_case / W)];
    if (b.live != s.live_bits) [[unlikely]]
      c.set_live(s, b.live);
    if (s.records) [[unlikely]]
      c.record(s, b);
    const double t = b.t;
    Lanes ve[N], te[N];
    for (int i = 0; i < N; ++i) {
      ve[i] = abs(load(b.vartheta_err + i * W));
      te[i] = abs(load(b.theta_err + i * W));
    }
    const LaneInts live = s.live_mask;
    if (t >= c.env_start_) {  // EnvelopeCheck: ++samples, then the floor test (cannot_change)
      s.env_samples -= live;
      LaneInts ok = ~LaneInts{};
      for (int i = 0; i < N; ++i)
        ok &= (ve[i] <= s.lim_v[i]) & ((s.floor_v[i] - ve[i]) >= s.min_margin) &
              (te[i] <= s.lim_t[i]);
      const LaneInts fail = live & ~ok;
      if (const std::uint32_t lanes = bits(fail)) [[unlikely]]
        c.exact(s, lanes, b);
    }
    for (int i = 0; i < N; ++i)  // TailMax
      if (t >= c.tail_start_[i]) {
        s.tail_samples[i] -= live;
        s.tail_max[i] = running_max(s.tail_max[i], ve[i], live);
      }
    if (t >= c.theta_start_)
      for (int i = 0; i < N; ++i) s.theta_max[i] = running_max(s.theta_max[i], te[i], live);
    if (t >= c.decay_start_) {  // DecayFit: the shared window index, then the window maxima
      s.locator(t, nullptr, nullptr, nullptr, 0.0);
      const std::size_t k = s.locator.current_window();
      if (k >= s.windows_open) [[unlikely]]
        c.open_windows(s, k);
      double* row = &s.decay[k * static_cast<std::size_t>(N * W)];
      for (int i = 0; i < N; ++i) {
        const Lanes m = load(row + i * W);
        const Lanes updated = select(live & (ve[i] > m), ve[i], m);
        std::memcpy(row + i * W, &updated, sizeof updated);
      }
    }
  }

  static void run(BatchedCaseChecks& c, const BatchedStepView& b) {
    switch (c.n_) {
      case 1: return run_n<1>(c, b);
      case 2: return run_n<2>(c, b);
      case 3: return run_n<3>(c, b);
      default: return run_n<4>(c, b);  // n <= kMaxN (constructor)
    }
  }
};
