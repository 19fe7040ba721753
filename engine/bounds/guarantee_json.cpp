#include "bounds/guarantee_json.h"

#include <vector>

namespace esv {

namespace {
nlohmann::json vec(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}
template <class T>
nlohmann::json opt(const std::optional<T>& x) {
  return x ? nlohmann::json(*x) : nlohmann::json(nullptr);
}
nlohmann::json optvec(const std::optional<Eigen::VectorXd>& x) {
  return x ? vec(*x) : nlohmann::json(nullptr);
}
}  // namespace

nlohmann::json to_json(const Guarantee& g, bool with_trace) {
  nlohmann::json j;
  j["theorem"] = to_string(g.theorem);
  j["variant"] = to_string(g.variant);
  j["n"] = g.n;
  j["kappa"] = g.inputs.kappa;
  j["mu"] = g.inputs.mu;
  j["h_bar"] = vec(g.h_bar);
  nlohmann::json U = nlohmann::json::array();
  for (Eigen::Index r = 0; r < g.U.rows(); ++r) U.push_back(vec(g.U.row(r).transpose()));
  j["U"] = U;
  nlohmann::json pairing = nlohmann::json::array();  // 1-based: channel i <-> theta_(pairing[i])
  for (int c : g.pairing) pairing.push_back(c + 1);
  j["pairing"] = pairing;
  j["channel_rule"] = g.channel_rule;
  j["pairing_warning"] = g.pairing_warning;
  j["multipliers"] = g.multipliers;
  j["epsilon_rule"] = g.epsilon_rule;
  j["epsilon"] = g.epsilon > 0.0 ? nlohmann::json(g.epsilon) : nlohmann::json(nullptr);
  j["epsilon_source"] = g.epsilon_source;
  j["q"] = opt(g.q);
  j["epsilon_star"] = opt(g.eps_star);
  j["omega_star"] = g.eps_star ? nlohmann::json(2.0 * 3.14159265358979323846 / *g.eps_star)
                               : nlohmann::json(nullptr);
  j["epsilon_star_admissible"] = opt(g.eps_star_admissible);
  j["feasible"] = g.feasible;
  j["reason"] = g.reason;
  j["sigma0"] = vec(g.sigma0);
  j["sigma"] = vec(g.sigma);
  j["delta"] = vec(g.delta);
  j["growth_rate"] = vec(g.growth_rate);
  const bool have = g.epsilon > 0.0 && g.D_iM.size() == g.n;
  j["D_M"] = have ? nlohmann::json(g.D_M) : nlohmann::json(nullptr);
  for (const char* key : {"D_iM", "g", "W", "Omega", "Omega_theta", "Phi1", "Phi2"})
    j[key] = nullptr;
  if (have) {
    j["D_iM"] = vec(g.D_iM);
    j["g"] = vec(g.g);
    j["W"] = vec(g.W);
    j["Omega"] = vec(g.Omega);
    j["Omega_theta"] = vec(g.Omega_theta);
    j["Phi1"] = vec(g.Phi1);
    j["Phi2"] = vec(g.Phi2);
  }
  j["finite_time_T"] = g.finite_time_T.size() ? vec(g.finite_time_T) : nlohmann::json(nullptr);
  j["refined_B"] = optvec(g.refined_B);
  j["refined_B_theta"] = optvec(g.refined_B_theta);
  j["refinement_rounds"] = g.trace.size();
  j["refinement_stop"] = g.refinement_stop;
  j["warnings"] = g.warnings;
  if (with_trace) {
    nlohmann::json t = nlohmann::json::array();
    for (const auto& s : g.trace)
      t.push_back({{"sigma0", vec(s.sigma0)},
                   {"sigma", vec(s.sigma)},
                   {"B", vec(s.bound)},
                   {"fixed_point_iterations", s.fixed_point_iterations}});
    j["trace"] = t;
  }
  return j;
}

}  // namespace esv
