#include "results/junit_report.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>

#include "core/input_error.h"
#include "results/atomic_file.h"

namespace esv {

namespace {

// XML 1.0 text: the five entities escaped, the control characters it forbids replaced.
std::string xml_text(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += (c < 0x20 && ch != '\n' && ch != '\t' && ch != '\r') ? '?' : ch;
    }
  }
  return out;
}

std::int64_t count_of(const nlohmann::json& counts, const char* key) {
  return counts.contains(key) && counts.at(key).is_number_integer()
             ? counts.at(key).get<std::int64_t>()
             : 0;
}

}  // namespace

std::string junit_xml(const std::string& name, const std::vector<JunitSuite>& suites) {
  std::size_t tests = 0, failures = 0, skipped = 0;
  double seconds = 0;
  for (const auto& s : suites) {
    seconds += s.seconds;
    for (const auto& c : s.cases) {
      ++tests;
      failures += c.outcome == JunitCase::Outcome::Failure;
      skipped += c.outcome == JunitCase::Outcome::Skipped;
    }
  }
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += fmt::format(
      "<testsuites name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"0\" skipped=\"{}\" "
      "time=\"{:.3f}\">\n",
      xml_text(name), tests, failures, skipped, seconds);
  for (const auto& s : suites) {
    std::size_t f = 0, k = 0;
    for (const auto& c : s.cases) {
      f += c.outcome == JunitCase::Outcome::Failure;
      k += c.outcome == JunitCase::Outcome::Skipped;
    }
    x += fmt::format(
        "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"0\" skipped=\"{}\" "
        "time=\"{:.3f}\">\n",
        xml_text(s.name), s.cases.size(), f, k, s.seconds);
    for (const auto& c : s.cases) {
      x += fmt::format("    <testcase classname=\"{}\" name=\"{}\" time=\"{:.3f}\"",
                       xml_text(s.name), xml_text(c.name), c.seconds);
      switch (c.outcome) {
        case JunitCase::Outcome::Pass:
          x += "/>\n";
          break;
        case JunitCase::Outcome::Failure:
          x += fmt::format(
              ">\n      <failure message=\"{}\" type=\"failure\">{}</failure>\n"
              "    </testcase>\n",
              xml_text(c.message), xml_text(c.detail));
          break;
        case JunitCase::Outcome::Skipped:
          x += fmt::format(">\n      <skipped message=\"{}\"/>\n    </testcase>\n",
                           xml_text(c.message));
          break;
      }
    }
    x += "  </testsuite>\n";
  }
  x += "</testsuites>\n";
  return x;
}

void write_junit(const std::string& path, const std::string& key, const std::string& name,
                 const std::vector<JunitSuite>& suites) {
  write_file_atomically(path, junit_xml(name, suites), key);
}

std::vector<JunitCase> junit_run_checks(const nlohmann::json& statistics) {
  std::vector<JunitCase> out;
  static const nlohmann::json none = nlohmann::json::object();
  const nlohmann::json& counts = statistics.contains("counts") ? statistics.at("counts") : none;
  const std::int64_t cases = count_of(statistics, "cases"),
                     violation = count_of(counts, "violation"),
                     diverged = count_of(counts, "diverged"),
                     inconclusive = count_of(counts, "inconclusive");
  // A testcase that passes unless `count` cases fell on its side.
  const auto check = [&](const char* name, std::int64_t count, JunitCase::Outcome outcome,
                         const char* what, const char* detail) {
    out.push_back(count > 0
                      ? junit_case(name, outcome,
                                   fmt::format("{} of {} case(s) {}", count, cases, what), detail)
                      : junit_case(name));
  };
  const char* replay = "replayable counterexamples: <results folder>/counterexamples/";
  check("envelope, ultimate bound and decay", violation, JunitCase::Outcome::Failure,
        "violate the guarantee", replay);
  check("divergence", diverged, JunitCase::Outcome::Failure, "diverged", replay);
  check("decided", inconclusive, JunitCase::Outcome::Skipped,
        "inconclusive (cases.csv's note says why)", "");
  return out;
}

}  // namespace esv
