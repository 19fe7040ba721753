#include "mc/runner.h"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>

#include "control/interruption.h"
#include "control/parallel_tasks.h"
#include "control/progress_listener.h"
#include "control/sigint_guard.h"
#include "control/test_hold.h"
#include "core/input_error.h"
#include "results/atomic_file.h"
#include "results/cases_csv.h"
#include "results/counterexample.h"
#include "sample/sampler.h"

namespace esv {

namespace fs = std::filesystem;

namespace {

void write_json_atomically(const fs::path& path, const nlohmann::json& j) {
  write_file_atomically(path, j.dump(2) + "\n", "output.dir");
}

}  // namespace

std::vector<std::int64_t> plan_chunks(const CampaignSpec& spec, std::vector<std::int64_t>& todo,
                                      int chunk, int threads,
                                      const std::function<int(std::int64_t)>& key) {
  const auto count = static_cast<std::int64_t>(todo.size());
  std::vector<std::int64_t> starts{0};
  std::int64_t width = std::max(1, chunk);
  if (width == 1) {
    for (std::int64_t k = 1; k < count; ++k) starts.push_back(k);
    if (count > 0) starts.push_back(count);
    return starts;
  }
  // Halve the chunk while there are fewer than 4 per thread (a small run would leave a thread
  // idle behind the last chunks), down to kMinChunk: a chunk still fills a SIMD batch.
  const std::int64_t floor_width = std::min<std::int64_t>(width, kMinChunk);
  while (width > floor_width && count < 4 * std::max(1, threads) * width)
    width = std::max(floor_width, width / 2);
  // The audited ids first, in chunks of their own: their dt/2 reruns then share SIMD batches
  // (at 5% audited, a mixed chunk would hold one, rerun alone in a batch of eight lanes). At most
  // kMinChunk per chunk: each holds its coarse trajectory until the rerun. Heavy chunks
  // first also balance the threads. Within each part, ids of one key are kept together.
  struct Item {
    bool audited;
    int key;
    std::int64_t id;
  };
  std::vector<Item> items;
  items.reserve(todo.size());
  for (std::int64_t id : todo) items.push_back({is_audited(spec, id), key ? key(id) : 0, id});
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    if (a.audited != b.audited) return a.audited;
    return a.key < b.key;
  });
  const std::int64_t audit_width = std::min<std::int64_t>(width, kMinChunk);
  std::int64_t open = 0;  // start of the chunk being filled
  for (std::int64_t k = 0; k < count; ++k) {
    todo[static_cast<std::size_t>(k)] = items[static_cast<std::size_t>(k)].id;
    if (k == open) continue;
    const Item &a = items[static_cast<std::size_t>(open)], &b = items[static_cast<std::size_t>(k)];
    const std::int64_t limit = a.audited ? audit_width : width;
    if (a.audited != b.audited || a.key != b.key || k - open >= limit) {
      starts.push_back(k);
      open = k;
    }
  }
  if (count > 0) starts.push_back(count);
  return starts;
}

int campaign_dimension(const CampaignSpec& spec) {
  return static_cast<int>(spec.algorithm.gains.size());
}

std::string format_progress(std::int64_t done, std::int64_t total, double rate,
                            std::int64_t violations) {
  std::string eta = "?";
  if (rate > 0) {
    const auto s = static_cast<std::int64_t>((total - done) / rate + 0.5);
    char buf[64];
    if (s >= 3600)
      std::snprintf(buf, sizeof buf, "%lldh%02lldm", static_cast<long long>(s / 3600),
                    static_cast<long long>(s / 60 % 60));
    else
      std::snprintf(buf, sizeof buf, "%lldm%02llds", static_cast<long long>(s / 60),
                    static_cast<long long>(s % 60));
    eta = buf;
  }
  char line[160];
  std::snprintf(line, sizeof line, "%lld/%lld cases, %.1f/s, ETA %s, %lld violations",
                static_cast<long long>(done), static_cast<long long>(total), rate, eta.c_str(),
                static_cast<long long>(violations));
  return line;
}

RunReport run_campaign(const CampaignSpec& spec, CaseRange range, const CaseEvaluator& evaluate,
                       const RunOptions& options) {
  const ChunkEvaluator one = [&evaluate](std::span<const Case> cases) {
    std::vector<CaseResult> r;
    r.reserve(cases.size());
    for (const Case& c : cases) r.push_back(evaluate(c));
    return r;
  };
  return run_campaign_chunked(spec, range, one, options, 1);
}

RunReport run_campaign_chunked(const CampaignSpec& spec, CaseRange range,
                               const ChunkEvaluator& evaluate, const RunOptions& options, int chunk,
                               const CaseGroup& group) {
  const auto t0 = std::chrono::steady_clock::now();
  const int n = campaign_dimension(spec);
  const std::string where = spec.source_file;
  if (range.begin < 0 || range.end > spec.sampling.cases || range.begin >= range.end)
    throw InputError(where, "--cases",
                     "range [" + std::to_string(range.begin) + ", " + std::to_string(range.end) +
                         ") is empty or outside [0, " + std::to_string(spec.sampling.cases) + ")");
  if (!(options.epsilon > 0)) throw InputError(where, "algorithm.epsilon", "must be > 0");
  if (options.out_dir.empty()) throw InputError(where, "output.dir", "no results folder given");
  if (options.resume && options.force)
    throw InputError(where, "--resume", "cannot be combined with --force");

  const fs::path dir(options.out_dir), csv = dir / "cases.csv", cx_dir = dir / "counterexamples";
  std::error_code ec;
  fs::create_directories(cx_dir, ec);
  if (ec) throw InputError(dir.string(), "output.dir", "cannot create: " + ec.message());

  // Which ids are already done (resume), and the writer.
  std::set<std::int64_t> done;
  std::optional<CasesCsvWriter> writer;
  const bool exists = fs::exists(csv);
  if (exists && !options.resume && !options.force)
    throw InputError(csv.string(), "output.dir",
                     "results already exist; use --resume to continue or --force to replace");
  const RowSetIdentity identity = identity_of(spec);
  if (exists && options.resume) {
    const CasesFile f = read_cases_csv(csv.string(), n);
    if (f.valid_bytes > 0) require_identity(f, identity, csv.string(), "--resume");
    for (const auto& r : f.rows) done.insert(r.id);
    writer.emplace(CasesCsvWriter::open_resume(csv.string(), n, f.valid_bytes, identity));
  } else {
    if (exists)  // --force: old counterexamples would belong to the old run
      for (const auto& e : fs::directory_iterator(cx_dir)) fs::remove(e.path());
    writer.emplace(CasesCsvWriter::open_new(csv.string(), n, identity));
  }

  std::vector<std::int64_t> todo;
  for (std::int64_t id = range.begin; id < range.end; ++id)
    if (!done.count(id)) todo.push_back(id);

  RunReport report;
  report.resumed = (range.end - range.begin) - static_cast<std::int64_t>(todo.size());
  const bool show = options.progress == ProgressMode::Always ||
                    (options.progress == ProgressMode::Auto && isatty(STDERR_FILENO));
  std::mutex io;
  std::int64_t finished = 0, violations = 0;
  TestHold hold = TestHold::from_environment();
  ProgressLine progress(show);
  {
    SigintGuard guard;
    const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
    const auto count = static_cast<std::int64_t>(todo.size());
    std::function<int(std::int64_t)> key;
    if (group)
      key = [&](std::int64_t id) {
        const Case c = draw_case(spec, id, options.epsilon);
        return assumption_violation(spec, c) ? -1 : group(c);
      };
    const std::vector<std::int64_t> starts = plan_chunks(spec, todo, chunk, threads, key);
    const auto chunks = static_cast<std::int64_t>(starts.size()) - 1;
    run_tasks_in_parallel(chunks, threads, [&](std::int64_t q) {
      if (hold.kind() == TestHold::Kind::InFlight) [[unlikely]] {
        const std::lock_guard lock(io);
        hold.before_work(SigintGuard::received);
      }
      const std::int64_t first = starts[q], last = starts[q + 1];
      std::vector<CaseResult> rows(static_cast<std::size_t>(last - first));
      std::vector<Case> inside;
      std::vector<std::size_t> slot;  // inside[j] fills rows[slot[j]]
      for (std::int64_t k = first; k < last; ++k) {
        const auto at = static_cast<std::size_t>(k - first);
        const Case c = draw_case(spec, todo[k], options.epsilon);
        if (const auto why = assumption_violation(spec, c)) {
          rows[at] = blank_case_result(c, n);
          rows[at].status = CaseStatus::OutsideAssumptions;
          rows[at].note = *why;
        } else {
          inside.push_back(c);
          slot.push_back(at);
        }
      }
      if (!inside.empty()) {
        std::vector<CaseResult> got = evaluate(std::span<const Case>(inside));
        if (got.size() != inside.size())
          throw std::logic_error("run_campaign: the evaluator returned " +
                                 std::to_string(got.size()) + " results for " +
                                 std::to_string(inside.size()) + " cases");
        for (std::size_t j = 0; j < inside.size(); ++j) {
          CaseResult& r = rows[slot[j]];
          r = std::move(got[j]);
          r.id = inside[j].id;
          r.drawn = inside[j];
        }
      }
      const std::lock_guard lock(io);
      for (const CaseResult& r : rows) {
        // The counterexample before its row: a kill between the two leaves a file that the
        // resumed run rewrites, never a violation row without its replayable case.
        if (r.status == CaseStatus::Violation || r.status == CaseStatus::Diverged) {
          ++violations;
          write_counterexample(cx_dir.string(), spec, options.epsilon, r);
        }
        writer->write(r);
        ++finished;
      }
      notify_progress(report.resumed + finished, range.end - range.begin);
      hold.after_rows(finished, SigintGuard::interrupted);
      if (progress.due(finished == count)) {
        const double secs =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        progress.print(format_progress(report.resumed + finished, range.end - range.begin,
                                       secs > 0 ? finished / secs : 0.0, violations));
      }
    });
    report.interrupted = SigintGuard::interrupted() && finished < count;
  }
  progress.finish();
  writer.reset();  // close before reading back

  report.evaluated = finished;
  report.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const CasesFile back = read_cases_csv(csv.string(), n);
  nlohmann::json summary;
  summary["statistics"] = summarise_cases(spec, back.rows, n, options.summary);
  std::int64_t in_range = 0;
  for (const auto& r : back.rows) in_range += r.id >= range.begin && r.id < range.end;
  summary["complete"] = in_range == range.end - range.begin;
  summary["range"] = {range.begin, range.end};
  summary["identity"] = {{"campaign_hash", identity.campaign},
                         {"seed", identity.seed},
                         {"esv_version", identity.version}};
  // Not reproducible by nature (clock, machine): kept apart from "statistics".
  summary["run"] = {
      {"evaluated_now", report.evaluated},
      {"resumed", report.resumed},
      {"interrupted", report.interrupted},
      {"threads", options.threads > 0 ? options.threads : omp_get_max_threads()},
      {"kernel", options.kernel},
      {"wall_seconds", report.wall_seconds},
      {"cases_per_second", report.wall_seconds > 0 ? report.evaluated / report.wall_seconds : 0.0}};
  if (!options.numerics.is_null()) summary["numerics"] = options.numerics;
  write_json_atomically(dir / "summary.json", summary);
  report.summary = summary;
  return report;
}

nlohmann::json merge_results(const CampaignSpec& spec, const std::vector<std::string>& dirs,
                             const SummaryOptions& options) {
  const int n = campaign_dimension(spec);
  const RowSetIdentity identity = identity_of(spec);
  std::vector<CaseResult> rows;
  for (const auto& d : dirs) {
    const std::string csv = (fs::path(d) / "cases.csv").string();
    auto f = read_cases_csv(csv, n);
    if (f.valid_bytes > 0) require_identity(f, identity, csv, "merge");
    for (auto& r : f.rows) rows.push_back(std::move(r));
  }
  return summarise_cases(spec, std::move(rows), n, options);
}

}  // namespace esv
