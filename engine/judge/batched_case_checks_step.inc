// The body of BatchedCaseChecks' check_block (the block steps_[0, steps_count_), in place),
// included once per lane width ESV_STEP_W by batched_case_checks.cpp, each under the #pragma GCC
// target of the kernel of that width (ESV_STEP = BatchedChecksStepAvx512: 8 lanes, ...Avx2: 4,
// ...Baseline: 2; ...Generic8: 8 lanes in baseline code). Its vector helpers and types are
// defined here too, so that each copy is lowered for its own instruction set. Only compares,
// selects, masks and sign clearing: exact in any instruction set, so every copy gives the same
// bits.
struct ESV_STEP {
  static constexpr int W = ESV_STEP_W;
  typedef double Lanes __attribute__((vector_size(W * sizeof(double)), aligned(W * 8)));
  typedef std::int64_t LaneInts
      __attribute__((vector_size(W * sizeof(std::int64_t)), aligned(W * 8)));
  static constexpr int kMaxN = BatchedCaseChecks::kMaxN;

  static Lanes load(const double* p) {
    Lanes v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  static LaneInts load(const std::int64_t* p) {
    LaneInts v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  static void store(double* p, Lanes v) { std::memcpy(p, &v, sizeof v); }
  static void store(std::int64_t* p, LaneInts v) { std::memcpy(p, &v, sizeof v); }
  static Lanes abs(Lanes x) {  // std::abs bit for bit: clear the sign bit
    return __builtin_bit_cast(Lanes, __builtin_bit_cast(LaneInts, x) & 0x7fffffffffffffffLL);
  }
  static Lanes select(LaneInts mask, Lanes if_true, Lanes if_false) {
    return mask ? if_true : if_false;
  }
  // Bit l set iff lane l of m (a mask: each lane all ones or zero) is true; x86 reads it off the
  // sign bits in one instruction (AVX-512: its mask register; AVX2, SSE2: movmskpd; the shuffle
  // reduction it replaced was the longest chain of the step).
  static std::uint32_t bits(LaneInts m) {
#ifdef ESV_STEP_AVX512
    return _mm512_movepi64_mask(__builtin_bit_cast(__m512i, m));
#elif defined(__x86_64__) && ESV_STEP_W == 4
    return static_cast<std::uint32_t>(_mm256_movemask_pd(__builtin_bit_cast(__m256d, m)));
#elif defined(__x86_64__) && ESV_STEP_W == 2
    return static_cast<std::uint32_t>(_mm_movemask_pd(__builtin_bit_cast(__m128d, m)));
#else
    std::uint32_t b = 0;
    for (int l = 0; l < W; ++l) b |= (m[l] != 0 ? 1u : 0u) << l;
    return b;
#endif
  }
  static bool any(LaneInts m) { return bits(m) != 0; }
  // m = (a > m) ? a : m on the lanes of `live` (bits `live_bits`), for m never NaN: DecayFit's
  // window maximum, and TailMax's for an a that is not NaN. AVX-512's masked max gives the same
  // bits: it returns its second operand m when a is NaN and when a == m (never ±0 apart here:
  // both are absolute values or m's initial +0).
  static Lanes raise(Lanes m, Lanes a, LaneInts live, std::uint32_t live_bits) {
#ifdef ESV_STEP_AVX512
    (void)live;
    return __builtin_bit_cast(
        Lanes, _mm512_mask_max_pd(__builtin_bit_cast(__m512d, m), static_cast<__mmask8>(live_bits),
                                  __builtin_bit_cast(__m512d, a), __builtin_bit_cast(__m512d, m)));
#elif defined(__x86_64__) && ESV_STEP_W == 4
    // maxpd(x, m) = (x > m) ? x : m, on x = a where live, m elsewhere: the same bits.
    (void)live_bits;
    return __builtin_bit_cast(Lanes, _mm256_max_pd(__builtin_bit_cast(__m256d, select(live, a, m)),
                                                   __builtin_bit_cast(__m256d, m)));
#elif defined(__x86_64__) && ESV_STEP_W == 2
    (void)live_bits;
    return __builtin_bit_cast(Lanes, _mm_max_pd(__builtin_bit_cast(__m128d, select(live, a, m)),
                                                __builtin_bit_cast(__m128d, m)));
#else
    (void)live_bits;
    return select(live & (a > m), a, m);
#endif
  }
  // (a > m) ? a : m on every lane (maxpd; the generic form elsewhere): raise() without the mask,
  // for a block's own maxima, whose dead lanes raise() masks off when they are taken.
  static Lanes larger(Lanes a, Lanes m) {
#ifdef ESV_STEP_AVX512
    // the masked form, all lanes on (GCC 12 reports the unmasked one's undefined start vector
    // as maybe-uninitialized)
    return __builtin_bit_cast(
        Lanes, _mm512_mask_max_pd(__builtin_bit_cast(__m512d, m), static_cast<__mmask8>(0xff),
                                  __builtin_bit_cast(__m512d, a), __builtin_bit_cast(__m512d, m)));
#elif defined(__x86_64__) && ESV_STEP_W == 4
    return __builtin_bit_cast(
        Lanes, _mm256_max_pd(__builtin_bit_cast(__m256d, a), __builtin_bit_cast(__m256d, m)));
#elif defined(__x86_64__) && ESV_STEP_W == 2
    return __builtin_bit_cast(
        Lanes, _mm_max_pd(__builtin_bit_cast(__m128d, a), __builtin_bit_cast(__m128d, m)));
#else
    return select(a > m, a, m);
#endif
  }
  // The lanes of `live` failing ve_i <= quick_v_i or te_i <= lim_t_i for some i: a superset of
  // those failing the floor test (quick_v <= lim_v and, for ve <= quick_v, floor_v - ve >=
  // min_margin: refresh()), and only live lanes whose ve, te are not NaN pass it.
  template <int N>
  static std::uint32_t quick_fail(const Lanes* ve, const Lanes* te, const Lanes* quick_v,
                                  const Lanes* lim_t, LaneInts live, std::uint32_t live_bits) {
#ifdef ESV_STEP_AVX512
    (void)live;
    __mmask8 ok = static_cast<__mmask8>(live_bits);
    for (int i = 0; i < N; ++i) {
      ok = _mm512_mask_cmp_pd_mask(ok, __builtin_bit_cast(__m512d, ve[i]),
                                   __builtin_bit_cast(__m512d, quick_v[i]), _CMP_LE_OQ);
      ok = _mm512_mask_cmp_pd_mask(ok, __builtin_bit_cast(__m512d, te[i]),
                                   __builtin_bit_cast(__m512d, lim_t[i]), _CMP_LE_OQ);
    }
    return live_bits & ~static_cast<std::uint32_t>(ok);
#else
    (void)live_bits;
    LaneInts ok = ~LaneInts{};
    for (int i = 0; i < N; ++i) ok &= (ve[i] <= quick_v[i]) & (te[i] <= lim_t[i]);
    return bits(live & ~ok);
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
  // block's steps. The steps run in a tight loop without calls as long as nothing but the
  // register state changes; a step where something else happens (a lane's liveness changes, a
  // lane fails the floor test, a new DecayFit window) leaves it for the general step, which
  // makes the out-of-line calls (every vector register is caller-saved: calls inside the tight
  // loop made GCC keep its state in memory). Per step, in the order the scalar CaseChecks sees
  // them: liveness, the audit recording (done first for all the block's steps), EnvelopeCheck,
  // TailMax, DecayFit.
  template <int N>
  static void run_n(BatchedCaseChecks& c) {
    BatchedCaseChecks::Batch& s = c.batches_[static_cast<std::size_t>(c.batch_first_ / W)];
    // (c.lanes_ == W: check_block() picks this copy by the width)
    const BatchedStepView* views = c.steps_;
    const int steps = c.steps_count_;
    if (s.records) [[unlikely]]
      c.record(s);
    Lanes lim_v[N], floor_v[N], lim_t[N], quick_v[N], min_margin;
    const auto thresholds = [&] {  // the floor test's, after refresh()
      for (int i = 0; i < N; ++i) lim_v[i] = load(s.lim_v[i]), floor_v[i] = load(s.floor_v[i]);
      for (int i = 0; i < N; ++i) lim_t[i] = load(s.lim_t[i]), quick_v[i] = load(s.quick_v[i]);
      min_margin = load(s.min_margin);
    };
    thresholds();
    Lanes tail_max[N], theta_max[N];
    LaneInts tail_samples[N], env_samples = load(s.env_samples), live = load(s.live_mask);
    // The view's live bits, and those of the lanes holding a case (the bits of `live`).
    const std::uint32_t cases = s.count >= 32 ? ~0u : (1u << s.count) - 1u;
    std::uint32_t view_live = s.live_bits, live_bits = view_live & cases;
    for (int i = 0; i < N; ++i) {
      tail_max[i] = load(s.tail_max[i]);
      theta_max[i] = load(s.theta_max[i]);
      tail_samples[i] = load(s.tail_samples[i]);
    }
    // The DecayFit window whose maxima are in `row`: the locator's, once it has located a step.
    bool row_valid = false;
    std::size_t row_k = 0;
    Lanes row[N] = {};
    const auto get_row = [&] {
      row_k = s.locator.current_window();
      row_valid = true;
      const double* at = &s.decay[row_k * static_cast<std::size_t>(N * W)];
      for (int i = 0; i < N; ++i) row[i] = load(at + i * W);
    };
    const auto put_row = [&] {
      if (!row_valid) return;
      double* at = &s.decay[row_k * static_cast<std::size_t>(N * W)];
      for (int i = 0; i < N; ++i) store(at + i * W, row[i]);
    };
    if (s.windows_open > 0) get_row();
    const double env_start = c.env_start_, theta_start = c.theta_start_;
    const double decay_start = c.decay_start_;
    double floor_until = s.floor_until;  // a step from there moves the floors on
    double tail_start[N];
    for (int i = 0; i < N; ++i) tail_start[i] = c.tail_start_[i];

    // TailMax and DecayFit of one step whose window is row_k; `finite`: no live lane's ve, te is
    // NaN (TailMax's NaN case cannot arise).
    const auto maxima = [&](double t, const Lanes* ve, const Lanes* te, bool finite) {
      for (int i = 0; i < N; ++i)
        if (t >= tail_start[i]) {
          tail_samples[i] -= live;
          tail_max[i] = finite ? raise(tail_max[i], ve[i], live, live_bits)
                               : running_max(tail_max[i], ve[i], live);
        }
      if (t >= theta_start)
        for (int i = 0; i < N; ++i)
          theta_max[i] = finite ? raise(theta_max[i], te[i], live, live_bits)
                                : running_max(theta_max[i], te[i], live);
      if (t >= decay_start)
        for (int i = 0; i < N; ++i) row[i] = raise(row[i], ve[i], live, live_bits);
    };
    const auto floor_fail = [&](const Lanes* ve, const Lanes* te) {
      LaneInts ok = ~LaneInts{};
      for (int i = 0; i < N; ++i)
        ok &= (ve[i] <= lim_v[i]) & ((floor_v[i] - ve[i]) >= min_margin) & (te[i] <= lim_t[i]);
      return bits(live & ~ok);
    };

    // The whole block at once, where every step of it would take the tight loop below with the
    // same branches: one liveness, every step past env_start, each start (tails, θ, decay) on the
    // same side for the first and the last step (the times increase), the decay steps in the
    // current window, and every live lane passing the quick test at every step. The maxima of a
    // block are then the maxima of its steps' maxima, and max is exact (the values are absolute
    // and, having passed the quick test, not NaN on live lanes), so the records get the same bits
    // as step by step. Otherwise (or when a step fails the quick test) the block goes step by step.
    const auto whole_block = [&] {
      const double t0 = views[0].t, t1 = views[steps - 1].t;
      if (!(t0 >= env_start) || !(t1 < floor_until)) return false;
      const auto same_side = [&](double start) { return (t0 >= start) == (t1 >= start); };
      if (!same_side(theta_start) || !same_side(decay_start)) return false;
      for (int i = 0; i < N; ++i)
        if (!same_side(tail_start[i])) return false;
      if (t0 >= decay_start &&
          !(row_valid && s.locator.same_window(t0) && s.locator.same_window(t1)))
        return false;
      LaneInts ok = ~LaneInts{};
      Lanes ve_max[N], te_max[N];
      for (int i = 0; i < N; ++i) ve_max[i] = te_max[i] = Lanes{};
      bool one_liveness = true;
      for (int k = 0; k < steps; ++k) {
        const BatchedStepView& b = views[k];
        one_liveness = one_liveness && b.live == view_live;
        for (int i = 0; i < N; ++i) {
          const Lanes ve = abs(load(b.vartheta_err + i * W)), te = abs(load(b.theta_err + i * W));
          ok &= (ve <= quick_v[i]) & (te <= lim_t[i]);
          ve_max[i] = larger(ve, ve_max[i]);  // dead lanes: masked off below
          te_max[i] = larger(te, te_max[i]);
        }
      }
      if (!one_liveness || bits(live & ~ok)) return false;
      // -steps on the live lanes (live: all ones there), 0 elsewhere, as `-= live` per step counts
      const LaneInts counted = live & (LaneInts{} - static_cast<std::int64_t>(steps));
      env_samples -= counted;
      for (int i = 0; i < N; ++i)
        if (t0 >= tail_start[i]) {
          tail_samples[i] -= counted;
          tail_max[i] = raise(tail_max[i], ve_max[i], live, live_bits);
        }
      if (t0 >= theta_start)
        for (int i = 0; i < N; ++i) theta_max[i] = raise(theta_max[i], te_max[i], live, live_bits);
      if (t0 >= decay_start)
        for (int i = 0; i < N; ++i) row[i] = raise(row[i], ve_max[i], live, live_bits);
      return true;
    };

    int j = steps > 0 && whole_block() ? steps : 0;
    while (j < steps) {
      Lanes ve[N], te[N];
      for (; j < steps; ++j) {  // the tight loop: no calls
        const BatchedStepView& b = views[j];
        const double t = b.t;
        if (b.live != view_live || !(t >= env_start) || !(t < floor_until)) break;
        if (t >= decay_start && !(row_valid && s.locator.same_window(t))) break;
        for (int i = 0; i < N; ++i) {
          ve[i] = abs(load(b.vartheta_err + i * W));
          te[i] = abs(load(b.theta_err + i * W));
        }
        // EnvelopeCheck: the quick floor test passed, so cannot_change holds: ++samples only.
        if (quick_fail<N>(ve, te, quick_v, lim_t, live, live_bits)) break;
        env_samples -= live;
        maxima(t, ve, te, true);
      }
      if (j == steps) break;
      // The general step j.
      const BatchedStepView& b = views[j];
      const double t = b.t;
      if (b.live != view_live) {
        c.set_live(s, b.live);
        live = load(s.live_mask);
        view_live = s.live_bits;
        live_bits = view_live & cases;
      }
      for (int i = 0; i < N; ++i) {
        ve[i] = abs(load(b.vartheta_err + i * W));
        te[i] = abs(load(b.theta_err + i * W));
      }
      if (t >= env_start) {
        env_samples -= live;
        if (t >= floor_until) {  // the window's floors (EnvelopeCheck::operator() does the same)
          c.advance_floors(s, t);
          thresholds();
          floor_until = s.floor_until;
        }
        if (const std::uint32_t lanes = floor_fail(ve, te)) {
          c.exact(s, lanes, b);
          thresholds();
        }
      }
      if (t >= decay_start) {  // DecayFit: the shared window index
        s.locator(t, nullptr, nullptr, nullptr, 0.0);
        const std::size_t k = s.locator.current_window();
        if (!row_valid || k != row_k) {
          put_row();
          if (k >= s.windows_open) c.open_windows(s, k);
          get_row();
        }
      }
      maxima(t, ve, te, false);
      ++j;
    }

    put_row();
    store(s.env_samples, env_samples);
    for (int i = 0; i < N; ++i) {
      store(s.tail_max[i], tail_max[i]);
      store(s.theta_max[i], theta_max[i]);
      store(s.tail_samples[i], tail_samples[i]);
    }
  }

  static void run(BatchedCaseChecks& c) {
    switch (c.n_) {
      case 1:
        return run_n<1>(c);
      case 2:
        return run_n<2>(c);
      case 3:
        return run_n<3>(c);
      default:
        return run_n<4>(c);  // n <= kMaxN (constructor)
    }
  }
};
