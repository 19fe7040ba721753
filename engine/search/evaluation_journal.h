// The journal of `esv falsify` (DIR/evaluations.jsonl, docs/falsify.md "Resuming"): every chunk
// of candidates evaluated so far, one line per chunk, flushed before the search goes on, so a
// SIGKILL loses at most the chunk in flight. The search is deterministic (counter-based random
// streams, CMA-ES generations ranked by index), so a resumed search asks for the same chunks in
// the same order: chunk b of the journal is taken instead of simulating it, and the search ends
// with the falsify.json of an uninterrupted run.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/case.h"
#include "search/objectives.h"

namespace esv {

class EvaluationJournal {
 public:
  // Opens `path` for a new search (replacing any journal) or, with `resume`, reads the chunks it
  // holds (a torn last line, cut by a kill, is dropped) and appends after them. `identity` names
  // what must be the same for the chunks to be the same (campaign, seed, budget, objectives, ...):
  // a journal of another identity is refused with InputError(path, "--resume").
  EvaluationJournal(const std::string& path, const std::string& identity, bool resume);
  ~EvaluationJournal();
  EvaluationJournal(const EvaluationJournal&) = delete;
  EvaluationJournal& operator=(const EvaluationJournal&) = delete;

  // The next chunk of the search: the journal's when it holds it (InputError if its case ids
  // differ from `cases`'), else simulate() written to the journal first.
  std::vector<Evaluation> chunk(const std::vector<Case>& cases,
                                const std::function<std::vector<Evaluation>()>& simulate);

  std::int64_t replayed() const { return replayed_; }  // evaluations taken from the journal

 private:
  std::string path_;
  std::FILE* out_ = nullptr;
  std::vector<nlohmann::json> chunks_;  // read back (resume)
  std::size_t next_ = 0;
  std::int64_t replayed_ = 0;
};

// One evaluation as the journal holds it (the case itself is not stored: the search decodes it
// again), and back with `drawn` as its case.
nlohmann::json evaluation_to_json(const Evaluation& e);
Evaluation evaluation_from_json(const nlohmann::json& j, const Case& drawn);

}  // namespace esv
