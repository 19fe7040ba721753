// The results folder's integrity (docs/limits.md): the row set's identity line, duplicate rows, the
// one-writer lock, safe names and the work limits.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/input_error.h"
#include "core/safe_name.h"
#include "mc/runner.h"
#include "mc/work_limits.h"
#include "results/cases_csv.h"
#include "results/folder_lock.h"
#include "results/row_set_identity.h"
#include "sample/sampler.h"
#include "sim/loop_spec.h"
#include "test_mc_fake_evaluator.h"
#include "test_mc_specs.h"

using namespace esv;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("esv_results_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

RunOptions options_for(const fs::path& dir) {
  RunOptions o;
  o.out_dir = dir.string();
  o.epsilon = 0.25;
  o.threads = 1;
  o.progress = ProgressMode::Never;
  return o;
}

RunReport run_fake(const CampaignSpec& spec, const RunOptions& o, CaseRange range) {
  return run_campaign(
      spec, range, [&spec](const Case& c) { return test::fake_evaluate(spec, c, false); }, o);
}

}  // namespace

TEST_CASE("identity line: round trip, hash, and refusal of anything else", "[results]") {
  const RowSetIdentity id{content_hash("version = 1\n"), 77, "0.1.0"};
  CHECK(id.campaign.size() == 16);
  CHECK(content_hash("a") != content_hash("b"));
  CHECK(content_hash("") == "cbf29ce484222325");  // FNV-1a 64 offset basis: the empty input
  const auto back = parse_identity_line(identity_line(id));
  REQUIRE(back);
  CHECK(*back == id);
  CHECK_FALSE(parse_identity_line("id,status"));
  CHECK_FALSE(parse_identity_line("# esv rows: campaign=abc seed=x esv=1"));
  CHECK_FALSE(parse_identity_line("# esv rows: seed=1 esv=1"));
}

TEST_CASE("cases.csv: identity read back, identical duplicates dropped, different ones refused",
          "[results]") {
  const auto spec = test::example_3_2(6);
  const fs::path dir = fresh_dir("dups");
  const fs::path csv = dir / "cases.csv";
  const RowSetIdentity id = identity_of(spec);
  std::vector<CaseResult> rows;
  for (int k = 0; k < 3; ++k)
    rows.push_back(test::fake_evaluate(spec, draw_case(spec, k, 0.25), false));
  {
    auto w = CasesCsvWriter::open_new(csv.string(), 2, id);
    for (const auto& r : rows) w.write(r);
    w.write(rows[1]);  // an identical repeat (two writers that raced, before the lock)
  }
  CHECK(slurp(csv).rfind(std::string(kIdentityPrefix), 0) == 0);
  const CasesFile f = read_cases_csv(csv.string(), 2);
  REQUIRE(f.identity);
  CHECK(*f.identity == id);
  CHECK(f.rows.size() == 3);
  CHECK(f.duplicate_rows == 1);
  CHECK_NOTHROW(require_identity(f, id, csv.string(), "--resume"));
  RowSetIdentity other = id;
  other.seed += 1;
  CHECK_THAT(error_of([&] { require_identity(f, other, csv.string(), "--resume"); }),
             Catch::Contains("cases.csv: --resume: its rows were made by") &&
                 Catch::Contains("seed " + std::to_string(id.seed)));
  // The same id with a different row: the file and the line are named.
  CaseResult changed = rows[2];
  changed.worst_ratio *= 1.5;
  {
    auto w = CasesCsvWriter::open_resume(csv.string(), 2, f.valid_bytes, id);
    w.write(changed);
  }
  CHECK_THAT(error_of([&] { read_cases_csv(csv.string(), 2); }),
             Catch::Contains(csv.string()) && Catch::Contains("line 7") &&
                 Catch::Contains("appears twice with different results"));
  // A file without an identity (an older esv, or not esv): readable, but never resumed.
  {
    auto w = CasesCsvWriter::open_new(csv.string(), 2);
    w.write(rows[0]);
  }
  const CasesFile bare = read_cases_csv(csv.string(), 2);
  CHECK_FALSE(bare.identity);
  CHECK_THAT(error_of([&] { require_identity(bare, id, csv.string(), "--resume"); }),
             Catch::Contains("carry no identity"));
}

TEST_CASE("runner: --resume refuses another campaign's rows; a duplicate row stays complete",
          "[results]") {
  auto spec = test::example_3_2(6);
  spec.content_hash = content_hash("campaign A");
  const fs::path dir = fresh_dir("resume_identity");
  const RunOptions o = options_for(dir);
  run_fake(spec, o, {0, 3});
  RunOptions resume = o;
  resume.resume = true;
  auto other = spec;
  other.content_hash = content_hash("campaign B");
  CHECK_THAT(error_of([&] {
               run_fake(other, resume, {0, 6});
             }),
             Catch::Contains("--resume") && Catch::Contains("its rows were made by"));
  auto reseeded = spec;
  reseeded.sampling.seed += 1;
  CHECK_THAT(error_of([&] { run_fake(reseeded, resume, {0, 6}); }), Catch::Contains("seed"));
  // An identical repeated row (as two racing writers left) does not keep the run incomplete.
  const fs::path csv = dir / "cases.csv";
  const std::string text = slurp(csv);
  const auto last_row = text.substr(text.rfind('\n', text.size() - 2) + 1);
  write_text(csv, text + last_row);
  const RunReport rep = run_fake(spec, resume, {0, 6});
  CHECK(rep.summary.at("complete").get<bool>());
  CHECK(rep.summary.at("statistics").at("cases").get<int>() == 6);
  CHECK(rep.summary.at("identity").at("campaign_hash") == spec.content_hash);
}

TEST_CASE("folder lock: one holder; released when the holder ends, even by SIGKILL", "[results]") {
  const fs::path dir = fresh_dir("lock");
  {
    const FolderLock held = FolderLock::acquire(dir.string(), "--out");
    // A second descriptor is a second writer, even in this process (flock is per open file).
    CHECK_THAT(error_of([&] { FolderLock::acquire(dir.string(), "--out"); }),
               Catch::Contains("--out") &&
                   Catch::Contains("another esv process (pid " + std::to_string(::getpid()) + ")"));
  }
  CHECK_NOTHROW(FolderLock::acquire(dir.string(), "--out"));  // released by the destructor
  // A child takes the lock and is killed: the kernel releases it.
  int ready[2];
  REQUIRE(::pipe(ready) == 0);
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    ::close(ready[0]);
    try {
      const FolderLock mine = FolderLock::acquire(dir.string(), "--out");
      const char ok = 1;
      if (::write(ready[1], &ok, 1) != 1) ::_exit(2);
      ::pause();
    } catch (...) {
    }
    ::_exit(1);
  }
  ::close(ready[1]);
  char got = 0;
  REQUIRE(::read(ready[0], &got, 1) == 1);
  ::close(ready[0]);
  CHECK_THAT(error_of([&] { FolderLock::acquire(dir.string(), "--out"); }),
             Catch::Contains("pid " + std::to_string(child)));
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  CHECK(WIFSIGNALED(status));
  CHECK_NOTHROW(FolderLock::acquire(dir.string(), "--out"));
}

TEST_CASE("safe names: the documented set only", "[results]") {
  for (const char* ok : {"ex3_2_theorem1", "a", "A-1.b_c", "9lives"})
    CHECK_FALSE(unsafe_name_reason(ok));
  for (const char* bad : {"", ".", "..", ".hidden", "-rf", "a/b", "a b", "a\nb", "q'$(x)'", "a\\b"})
    CHECK(unsafe_name_reason(bad));
  CHECK(unsafe_name_reason(std::string(101, 'a')));
  CHECK_FALSE(unsafe_name_reason(std::string(100, 'a')));
  CHECK(unsafe_path_reason("a\tb"));
  CHECK_FALSE(unsafe_path_reason("o'$(touch X)'; rm -rf /"));  // odd, but only a path
  CHECK(printable("a\nb") == "a\\x0ab");
}

TEST_CASE("work limits: each estimate refused above its limit, accepted below it", "[results]") {
  auto spec = test::example_3_2(1000);
  LoopSpec loop = make_loop_spec(spec, 0.25);
  CHECK_NOTHROW(enforce_run_limits(spec, loop, 1000, false));
  CHECK_NOTHROW(enforce_simulate_limits(loop, 1, true, false));
  LoopSpec long_run = loop;
  long_run.horizon = 1e12;
  CHECK_THAT(error_of([&] { enforce_simulate_limits(long_run, 1, false, false); }),
             Catch::Contains("simulation.horizon") && Catch::Contains("--allow-large"));
  CHECK_NOTHROW(enforce_simulate_limits(long_run, 1, false, true));
  // A trajectory too large at stride 1 fits at the stride the message names.
  LoopSpec wide = loop;
  wide.horizon = 2e5;  // 1e8 steps: below the step limit, 3 GB of CSV rows... at 8 columns
  const std::string why = error_of([&] { enforce_simulate_limits(wide, 1, false, false); });
  REQUIRE_THAT(why, Catch::Contains("simulation.stride"));
  const auto at = why.find("a stride of ");
  REQUIRE(at != std::string::npos);
  const long fit = std::stol(why.substr(at + 12));
  CHECK_NOTHROW(enforce_simulate_limits(wide, fit, false, false));
  CHECK_THROWS_AS(enforce_simulate_limits(wide, fit / 2, false, false), InputError);
  // The history ring: a long delay at a fine step.
  LoopSpec deep = loop;
  deep.output_delay = 100.0;
  deep.dt = 1e-6;
  deep.horizon = 102.0;
  CHECK_THAT(error_of([&] { enforce_simulate_limits(deep, 1000000, false, false); }),
             Catch::Contains("history"));
  // The campaign: cases, total work.
  CHECK_THAT(error_of([&] { enforce_run_limits(spec, loop, 200000000, false); }),
             Catch::Contains("sampling.cases"));
  CHECK_THAT(error_of([&] { enforce_run_limits(spec, loop, 5000000, false); }),
             Catch::Contains("case-steps"));
  CHECK_NOTHROW(enforce_run_limits(spec, loop, 5000000, true));
}
