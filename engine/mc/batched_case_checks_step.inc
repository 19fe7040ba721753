// The body of BatchedCaseChecks' flush, included twice by batched_case_checks.cpp: under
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
  static void store(double* p, Lanes v) { std::memcpy(p, &v, sizeof v); }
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

  // Dimension N at compile time: the coordinate loops unroll, and the batch's running state
  // (maxima, counts, floor-test thresholds, the current DecayFit row) stays in registers over the
  // buffered steps; it goes back to the Batch at the end and around the rare out-of-line calls
  // that read or change it. Per step, in the order the scalar CaseChecks sees them: liveness,
  // the audit recording, EnvelopeCheck, TailMax, DecayFit.
  template <int N>
  static void run_n(BatchedCaseChecks& c) {
    BatchedCaseChecks::Batch& s = c.batches_[static_cast<std::size_t>(c.buffer_first_ / W)];
    const int steps = c.buffered_;
    Lanes lim_v[N], floor_v[N], lim_t[N], min_margin;
    const auto thresholds = [&] {  // the floor test's, after refresh()
      for (int i = 0; i < N; ++i) lim_v[i] = s.lim_v[i], floor_v[i] = s.floor_v[i];
      for (int i = 0; i < N; ++i) lim_t[i] = s.lim_t[i];
      min_margin = s.min_margin;
    };
    thresholds();
    Lanes tail_max[N], theta_max[N];
    LaneInts tail_samples[N], env_samples = s.env_samples, live = s.live_mask;
    for (int i = 0; i < N; ++i) {
      tail_max[i] = s.tail_max[i];
      theta_max[i] = s.theta_max[i];
      tail_samples[i] = s.tail_samples[i];
    }
    constexpr std::size_t kNoRow = ~std::size_t{0};
    std::size_t row_k = kNoRow;  // the DecayFit window whose maxima are in `row`
    Lanes row[N] = {};
    const auto put_row = [&] {
      if (row_k == kNoRow) return;
      double* at = &s.decay[row_k * static_cast<std::size_t>(N * W)];
      for (int i = 0; i < N; ++i) store(at + i * W, row[i]);
    };

    for (int j = 0; j < steps; ++j) {
      const double t = c.buffer_t_[j];
      const double* slot = c.buffer_ + static_cast<std::size_t>(j) * (2 * N * W);
      if (c.buffer_live_[j] != s.live_bits) [[unlikely]] {
        c.set_live(s, c.buffer_live_[j]);
        live = s.live_mask;
      }
      if (s.records) [[unlikely]]
        c.record(s, t, slot);
      Lanes ve[N], te[N];
      for (int i = 0; i < N; ++i) {
        ve[i] = abs(load(slot + i * W));
        te[i] = abs(load(slot + (N + i) * W));
      }
      if (t >= c.env_start_) {  // EnvelopeCheck: ++samples, then the floor test (cannot_change)
        env_samples -= live;
        LaneInts ok = ~LaneInts{};
        for (int i = 0; i < N; ++i)
          ok &= (ve[i] <= lim_v[i]) & ((floor_v[i] - ve[i]) >= min_margin) & (te[i] <= lim_t[i]);
        const LaneInts fail = live & ~ok;
        if (const std::uint32_t lanes = bits(fail)) [[unlikely]] {
          c.exact(s, lanes, t, slot);
          thresholds();
        }
      }
      for (int i = 0; i < N; ++i)  // TailMax
        if (t >= c.tail_start_[i]) {
          tail_samples[i] -= live;
          tail_max[i] = running_max(tail_max[i], ve[i], live);
        }
      if (t >= c.theta_start_)
        for (int i = 0; i < N; ++i) theta_max[i] = running_max(theta_max[i], te[i], live);
      if (t >= c.decay_start_) {  // DecayFit: the shared window index, then the window maxima
        s.locator(t, nullptr, nullptr, nullptr, 0.0);
        const std::size_t k = s.locator.current_window();
        if (k != row_k) [[unlikely]] {
          put_row();
          if (k >= s.windows_open) c.open_windows(s, k);
          row_k = k;
          const double* at = &s.decay[k * static_cast<std::size_t>(N * W)];
          for (int i = 0; i < N; ++i) row[i] = load(at + i * W);
        }
        for (int i = 0; i < N; ++i) row[i] = select(live & (ve[i] > row[i]), ve[i], row[i]);
      }
    }

    put_row();
    s.env_samples = env_samples;
    for (int i = 0; i < N; ++i) {
      s.tail_max[i] = tail_max[i];
      s.theta_max[i] = theta_max[i];
      s.tail_samples[i] = tail_samples[i];
    }
  }

  static void run(BatchedCaseChecks& c) {
    switch (c.n_) {
      case 1: return run_n<1>(c);
      case 2: return run_n<2>(c);
      case 3: return run_n<3>(c);
      default: return run_n<4>(c);  // n <= kMaxN (constructor)
    }
  }
};
