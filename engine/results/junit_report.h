// JUnit XML for CI systems (`esv run --junit FILE`, `esv regress --junit FILE`): one <testsuite>
// per campaign, one <testcase> per check. A violation or a drift beyond tolerance is a <failure>
// with the figures; an inconclusive check is <skipped> with its reason. The schema is the one
// Jenkins, GitLab and junitparser read (testsuites > testsuite > testcase).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace esv {

struct JunitCase {
  enum class Outcome { Pass, Failure, Skipped };
  std::string name;
  Outcome outcome = Outcome::Pass;
  std::string message;  // one line: the failure's or the skip's reason
  std::string detail;   // the figures behind a failure (several lines)
  double seconds = 0;
};

inline JunitCase junit_case(std::string name, JunitCase::Outcome outcome = JunitCase::Outcome::Pass,
                            std::string message = {}, std::string detail = {}) {
  JunitCase c;
  c.name = std::move(name);
  c.outcome = outcome;
  c.message = std::move(message);
  c.detail = std::move(detail);
  return c;
}

struct JunitSuite {
  std::string name;
  double seconds = 0;
  std::vector<JunitCase> cases;
};

// The document; `name` names the whole set (e.g. "esv regress").
std::string junit_xml(const std::string& name, const std::vector<JunitSuite>& suites);

// Writes it atomically (temporary file, then rename); InputError naming `key` when it cannot.
void write_junit(const std::string& path, const std::string& key, const std::string& name,
                 const std::vector<JunitSuite>& suites);

// The checks of one campaign's summary "statistics" (its "cases" and "counts"): "envelope,
// ultimate bound and decay" (fails on a violating case), "divergence" (fails on a diverged case)
// and "decided" (skipped when cases are inconclusive, with their count).
std::vector<JunitCase> junit_run_checks(const nlohmann::json& statistics);

}  // namespace esv
