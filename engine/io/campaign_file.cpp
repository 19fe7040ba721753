#include "io/campaign_file.h"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/diagonalisation.h"
#include "core/safe_name.h"
#include "io/toml_table_reader.h"
#include "results/row_set_identity.h"

namespace esv {

namespace {

using io::TomlTableReader;

// Checks shared by all vector keys: the length is the dimension n of the study.
Eigen::VectorXd sized(TomlTableReader& r, const std::string& key, int n, bool required) {
  auto v = r.vector(key);
  if (!v) {
    if (required) r.fail(key, "missing (required)");
    return {};
  }
  if (v->size() != n)
    r.fail(key, fmt::format("has {} entries but the study has n = {} (length of algorithm.gains)",
                            v->size(), n));
  return *v;
}

void require_positive(TomlTableReader& r, const std::string& key, const Eigen::VectorXd& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!(v(i) > 0)) r.fail(key, fmt::format("entry {} must be > 0, got {}", i + 1, v(i)));
}

Eigen::MatrixXd square_symmetric(TomlTableReader& r, const std::string& key, int n) {
  auto m = r.matrix(key);
  if (!m) return {};
  if (m->rows() != n || m->cols() != n)
    r.fail(key, fmt::format("is {}x{} but the study has n = {}", m->rows(), m->cols(), n));
  const double scale = std::max(1.0, m->cwiseAbs().maxCoeff());
  if ((*m - m->transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) r.fail(key, "must be symmetric");
  return *m;
}

void read_algorithm(TomlTableReader r, CampaignSpec& s, int& n) {
  auto gains = r.vector("gains");
  if (!gains) r.fail("gains", "missing (required)");
  n = static_cast<int>(gains->size());
  s.plant.n = n;
  s.algorithm.gains = *gains;
  for (int i = 0; i < n; ++i)
    if ((*gains)(i) == 0) r.fail("gains", fmt::format("entry {} must be non-zero", i + 1));
  s.algorithm.amplitudes = sized(r, "amplitudes", n, true);
  for (int i = 0; i < n; ++i)
    if (s.algorithm.amplitudes(i) == 0)
      r.fail("amplitudes",
             fmt::format("entry {} is 0: a dither amplitude a_i must be non-zero", i + 1));
  auto dither = r.choice("dither", {"sine", "square"});
  if (!dither) r.fail("dither", "missing (required): \"sine\" or \"square\"");
  s.algorithm.dither = static_cast<Dither>(*dither);
  s.algorithm.epsilon = r.number("epsilon");
  if (s.algorithm.epsilon && !(*s.algorithm.epsilon > 0))
    r.fail("epsilon", fmt::format("must be > 0, got {}", *s.algorithm.epsilon));
  if (auto q = r.integer("q")) {
    if (*q < 1) r.fail("q", fmt::format("must be an integer >= 1, got {}", *q));
    if (s.algorithm.epsilon) r.fail("q", "give either epsilon or q, not both");
    s.algorithm.q = static_cast<int>(*q);
  }
  r.finish();
}

void read_guarantee(TomlTableReader r, CampaignSpec& s, int n) {
  auto th = r.choice("theorem", {"theorem1", "corollary2", "theorem2", "corollary3"});
  if (!th) r.fail("theorem", "missing (required): theorem1, corollary2, theorem2 or corollary3");
  auto& g = s.guarantee;
  g.theorem = static_cast<Theorem>(*th);
  if (is_one_dimensional(g.theorem) && n != 1)
    r.fail("theorem", fmt::format("{} is for n = 1, but algorithm.gains has {} entries",
                                  to_string(g.theorem), n));
  g.sigma0 = sized(r, "sigma0", n, true);
  g.sigma = sized(r, "sigma", n, true);
  require_positive(r, "sigma0", g.sigma0);
  for (int i = 0; i < n; ++i)
    if (!(g.sigma(i) > g.sigma0(i)))
      r.fail("sigma",
             fmt::format("entry {} must exceed sigma0 ({} <= {})", i + 1, g.sigma(i), g.sigma0(i)));
  if (auto v = r.choice("variant", {"proof", "printed"}))
    g.variant = static_cast<FormulaVariant>(*v);
  g.beta = r.number("beta", g.beta);
  g.gamma = r.number("gamma", g.gamma);
  if (!(g.beta > 0)) r.fail("beta", "must be > 0");
  if (!(g.gamma > 0)) r.fail("gamma", "must be > 0");
  g.commensurability_tol = r.number("commensurability_tol", g.commensurability_tol);
  if (!(g.commensurability_tol > 0 && g.commensurability_tol < 0.1))
    r.fail("commensurability_tol", "must be in (0, 0.1)");
  if (auto m = r.integer("max_multiplier")) {
    if (*m < 1 || *m > 1000000) r.fail("max_multiplier", "must be in [1, 1000000]");
    g.max_multiplier = static_cast<int>(*m);
  }
  g.finite_time_margin = r.number("finite_time_margin", g.finite_time_margin);
  if (!(g.finite_time_margin >= 0)) r.fail("finite_time_margin", "must be >= 0");
  r.finish();
}

// plant.U (rows = channels) or plant.channel_order: which eigenvector of H_bar is channel i.
void read_channels(TomlTableReader& r, PlantBounds& p) {
  if (auto order = r.choice("channel_order", {"aligned", "ascending", "descending"})) {
    if (r.has("U")) r.fail("channel_order", "give either U or channel_order, not both");
    p.channel_order = static_cast<ChannelOrder>(*order);
  }
  if (auto U = r.matrix("U")) {
    try {
      diagonalise_with(p.H_bar, *U);  // the checks, with their residuals
    } catch (const std::invalid_argument& e) {
      r.fail("U", e.what());
    }
    p.U = *U;
  }
}

void read_plant(TomlTableReader r, CampaignSpec& s, int n) {
  auto& p = s.plant;
  const Theorem th = s.guarantee.theorem;
  p.theta_lo = sized(r, "theta_lo", n, true);
  p.theta_hi = sized(r, "theta_hi", n, true);
  for (int i = 0; i < n; ++i)
    if (p.theta_lo(i) > p.theta_hi(i))
      r.fail("theta_hi", fmt::format("entry {} is below theta_lo ({} < {})", i + 1, p.theta_hi(i),
                                     p.theta_lo(i)));
  p.Q_M = r.required_number("Q_M");
  if (p.Q_M < 0) r.fail("Q_M", fmt::format("must be >= 0, got {}", p.Q_M));
  if (auto e = r.choice("extremum", {"minimum", "maximum"})) p.extremum = static_cast<Extremum>(*e);

  if (is_one_dimensional(th)) {
    p.h_m = r.required_number("h_m");
    p.h_M = r.required_number("h_M");
    if (!(p.h_m > 0)) r.fail("h_m", fmt::format("must be > 0 (bounds on |h|), got {}", p.h_m));
    if (p.h_M < p.h_m) r.fail("h_M", fmt::format("must be >= h_m ({} < {})", p.h_M, p.h_m));
    if (r.has("H_bar")) r.fail("H_bar", "not used by the corollaries: give h_m, h_M and extremum");
    if (r.has("kappa")) r.fail("kappa", "not used by the corollaries: give h_m and h_M");
    for (const char* k : {"U", "channel_order"})
      if (r.has(k)) r.fail(k, "not used by the corollaries (n = 1: one channel)");
    const double sign = p.extremum == Extremum::Minimum ? 1.0 : -1.0;
    p.H_bar = Eigen::MatrixXd::Constant(1, 1, sign * 0.5 * (p.h_m + p.h_M));
    p.kappa = 0.5 * (p.h_M - p.h_m);
  } else {
    for (const char* k : {"h_m", "h_M"})
      if (r.has(k)) r.fail(k, "only for the 1-D corollaries: the theorems use H_bar and kappa");
    p.H_bar = square_symmetric(r, "H_bar", n);
    if (p.H_bar.size() == 0) r.fail("H_bar", "missing (required)");
    p.kappa = r.number("kappa", 0.0);
    if (p.kappa < 0) r.fail("kappa", fmt::format("must be >= 0, got {}", p.kappa));
    read_channels(r, p);
  }

  p.input_delays = sized(r, "input_delays", n, true);
  require_positive(r, "input_delays", p.input_delays);
  if (is_sampled(th)) {
    if (r.has("output_delay"))
      r.fail("output_delay", "the sampled-data results have no output delay: give input_delays");
    if (r.has("mu")) r.fail("mu", "the sampled-data results have no delay perturbation");
  } else {
    p.output_delay = r.required_number("output_delay");
    if (!(p.output_delay > 0))
      r.fail("output_delay", fmt::format("must be > 0, got {}", p.output_delay));
    p.mu = r.required_number("mu");
    if (p.mu < 0) r.fail("mu", fmt::format("must be >= 0, got {}", p.mu));
  }
  r.finish();
}

void read_delay(TomlTableReader r, DelayProfileSpec& d) {
  if (auto k = r.choice("kind", {"none", "constant", "sine", "square", "switching"}))
    d.kind = static_cast<DelayProfileKind>(*k);
  d.amplitude = r.number("amplitude", d.amplitude);
  if (d.amplitude < -1 || d.amplitude > 1)
    r.fail("amplitude",
           fmt::format("is a fraction of rho and must be in [-1, 1], got {}", d.amplitude));
  d.nu = r.number("nu", d.nu);
  if (d.nu < 0) r.fail("nu", "must be >= 0");
  d.phi = r.number("phi", d.phi);
  d.min_dwell = r.number("min_dwell", d.min_dwell);
  d.max_dwell = r.number("max_dwell", d.max_dwell);
  if (d.min_dwell < 0) r.fail("min_dwell", "must be >= 0");
  if (!(d.max_dwell > 0) || d.max_dwell < d.min_dwell)
    r.fail("max_dwell", "must be > 0 and >= min_dwell");
  if (auto l = r.choice("levels", {"interval", "extremes"}))
    d.levels = static_cast<SwitchingLevels>(*l);
  if (auto seed = r.integer("seed")) {
    if (*seed < 0) r.fail("seed", "must be >= 0");
    d.seed = static_cast<std::uint64_t>(*seed);
  }
  r.finish();
}

void read_simulation(TomlTableReader r, CampaignSpec& s, int n) {
  auto& sim = s.simulation;
  if (auto h = r.number("horizon")) {
    if (!(*h > 0)) r.fail("horizon", fmt::format("must be > 0, got {}", *h));
    sim.horizon = *h;
  }
  sim.dt = r.number("dt");
  if (sim.dt && !(*sim.dt > 0)) r.fail("dt", fmt::format("must be > 0, got {}", *sim.dt));
  if (r.is_string("steps_per_period")) {
    if (*r.string("steps_per_period") != "auto")
      r.fail("steps_per_period", "must be an integer in [4, 1000000] or \"auto\"");
    sim.auto_steps = true;  // chosen by prepare_campaign (judge/step_choice.h)
  } else if (auto k = r.integer("steps_per_period")) {
    if (*k < 4 || *k > 1000000) r.fail("steps_per_period", "must be in [4, 1000000]");
    sim.steps_per_period = static_cast<int>(*k);
  }
  if (sim.dt && r.has("steps_per_period")) r.fail("dt", "give either dt or steps_per_period");
  sim.theta_star = sized(r, "theta_star", n, false);
  if (sim.theta_star.size() == 0) sim.theta_star = 0.5 * (s.plant.theta_lo + s.plant.theta_hi);
  for (int i = 0; i < n; ++i)
    if (sim.theta_star(i) < s.plant.theta_lo(i) || sim.theta_star(i) > s.plant.theta_hi(i))
      r.fail("theta_star",
             fmt::format("entry {} = {} is outside the assumed box [{}, {}] (A2)", i + 1,
                         sim.theta_star(i), s.plant.theta_lo(i), s.plant.theta_hi(i)));
  sim.Q_star = r.number("Q_star", 0.0);
  if (std::abs(sim.Q_star) > s.plant.Q_M)
    r.fail("Q_star",
           fmt::format("|Q_star| = {} exceeds Q_M = {} (A3)", std::abs(sim.Q_star), s.plant.Q_M));
  if (r.has("H"))
    sim.H = square_symmetric(r, "H", n);
  else
    r.matrix("H");  // mark as known
  sim.theta_hat0 = sized(r, "theta_hat0", n, false);
  if (sim.theta_hat0.size() == 0) sim.theta_hat0 = sim.theta_star;
  if (auto k = r.integer("stride")) {
    if (*k < 1 || *k > 1000000000) r.fail("stride", fmt::format("must be in [1, 1e9], got {}", *k));
    sim.stride = static_cast<int>(*k);
  }
  sim.blowup = r.number("blowup", sim.blowup);
  if (!(sim.blowup > 0)) r.fail("blowup", "must be > 0");
  if (auto d = r.table("delay")) read_delay(*d, sim.delay);
  if (is_sampled(s.guarantee.theorem)) sim.delay.kind = DelayProfileKind::None;
  r.finish();
}

void read_sampling(TomlTableReader r, CampaignSpec& s) {
  auto& m = s.sampling;
  if (auto c = r.integer("cases")) {
    if (*c < 0 || *c > 1000000000) r.fail("cases", "must be in [0, 1e9]");
    m.cases = *c;
  }
  if (auto seed = r.integer("seed")) {
    if (*seed < 0) r.fail("seed", "must be >= 0");
    m.seed = static_cast<std::uint64_t>(*seed);
  }
  if (auto d = r.choice("design", {"monte_carlo", "latin_hypercube"}))
    m.design = static_cast<SamplingDesign>(*d);
  m.include_extremes = r.boolean("include_extremes").value_or(m.include_extremes);
  if (auto names = r.string_array("profiles")) {
    const std::vector<std::string> known{"none", "constant", "sine", "square", "switching"};
    for (const auto& name : *names) {
      auto it = std::find(known.begin(), known.end(), name);
      if (it == known.end())
        r.fail("profiles", fmt::format("unknown profile \"{}\" (expected none, constant, sine, "
                                       "square or switching)",
                                       name));
      m.profiles.push_back(static_cast<DelayProfileKind>(it - known.begin()));
    }
    if (is_sampled(s.guarantee.theorem))
      for (auto k : m.profiles)
        if (k != DelayProfileKind::None)
          r.fail("profiles", "the sampled-data results have no output delay: only \"none\"");
  }
  r.finish();
}

void read_checks(TomlTableReader r, CampaignSpec& s) {
  auto& c = s.checks;
  c.audit_fraction = r.number("audit_fraction", c.audit_fraction);
  if (c.audit_fraction < 0 || c.audit_fraction > 1) r.fail("audit_fraction", "must be in [0, 1]");
  c.audit_tolerance = r.number("audit_tolerance", c.audit_tolerance);
  if (!(c.audit_tolerance > 0)) r.fail("audit_tolerance", "must be > 0");
  c.bound_scale = r.number("bound_scale", c.bound_scale);
  if (!(c.bound_scale > 0)) r.fail("bound_scale", "must be > 0 (test-only key)");
  r.finish();
}

}  // namespace

CampaignSpec parse_campaign(const std::string& text, const std::string& file_name) {
  toml::table root;
  try {
    root = toml::parse(text, file_name);
  } catch (const toml::parse_error& e) {
    throw InputError(file_name, "",
                     fmt::format("malformed TOML at line {}, column {}: {}", e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
  CampaignSpec s;
  s.source_file = file_name;
  s.content_hash = content_hash(text);
  TomlTableReader r(root, file_name, "");
  r.expect_only({"version", "name", "description", "algorithm", "guarantee", "plant", "simulation",
                 "sampling", "checks", "output"});
  auto version = r.integer("version");
  if (!version) r.fail("version", "missing (required): this reader knows version = 1");
  if (*version != 1)
    r.fail("version", fmt::format("unsupported version {} (this reader knows 1)", *version));
  s.name = r.string("name").value_or(std::filesystem::path(file_name).stem().string());
  if (const auto why = unsafe_name_reason(s.name))
    r.fail("name", fmt::format("\"{}\" {}{}", printable(s.name), *why,
                               r.has("name") ? "" : " (the name defaults to the file's stem)"));
  s.description = r.string("description").value_or("");

  // Order matters: n comes from algorithm.gains, the theorem decides which plant keys apply.
  auto algorithm = r.table("algorithm");
  if (!algorithm) r.fail("algorithm", "missing section [algorithm]");
  int n = 0;
  read_algorithm(*algorithm, s, n);
  auto guarantee = r.table("guarantee");
  if (!guarantee) r.fail("guarantee", "missing section [guarantee]");
  read_guarantee(*guarantee, s, n);
  const bool sampled = is_sampled(s.guarantee.theorem);
  if (sampled != (s.algorithm.dither == Dither::Square))
    throw InputError(file_name, "algorithm.dither",
                     fmt::format("{} needs the {} dither", to_string(s.guarantee.theorem),
                                 sampled ? "square" : "sine"));
  auto plant = r.table("plant");
  if (!plant) r.fail("plant", "missing section [plant]");
  read_plant(*plant, s, n);
  if (auto sim = r.table("simulation"))
    read_simulation(*sim, s, n);
  else {
    s.simulation.theta_star = 0.5 * (s.plant.theta_lo + s.plant.theta_hi);
    s.simulation.theta_hat0 = s.simulation.theta_star;
    if (sampled) s.simulation.delay.kind = DelayProfileKind::None;
  }
  if (auto sampling = r.table("sampling")) read_sampling(*sampling, s);
  if (auto checks = r.table("checks")) read_checks(*checks, s);
  if (auto output = r.table("output")) {
    s.output.dir = output->string("dir").value_or("");
    if (output->has("dir"))
      if (const auto why = unsafe_path_reason(s.output.dir)) output->fail("dir", *why);
    output->finish();
  }
  r.finish();
  return s;
}

CampaignSpec load_campaign(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path, "",
                     std::filesystem::exists(path, ec) ? "not a regular file" : "no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot be read");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_campaign(buffer.str(), path);
}

}  // namespace esv
