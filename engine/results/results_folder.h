// Whose results a folder holds, told by the files each command writes there, and the rule every
// command that writes a results folder applies before any work: a folder that holds other results
// (another command's, or another campaign's) is refused unless --force, so no run, map or search
// silently replaces another one's files. A command's own kind of results of the same campaign is
// left to its own rule (run and map: --resume or --force; falsify: --force).
#pragma once

#include <optional>
#include <string>

namespace esv {

enum class ResultsKind { Run, Map, Falsify, Outside, Simulate };

// "esv run", "esv map", "esv falsify", "esv falsify --outside", "esv simulate".
const char* command_of(ResultsKind k);

struct FolderResults {
  ResultsKind kind;
  std::string marker;  // the file that tells: cases.csv, map.csv, falsify.json, ...
};

// The results `dir` holds (the first marker found: DIR's own files, then the MPI parts
// DIR/rank-<k>/cases.csv and DIR/rank-<k>/map.csv), or none.
std::optional<FolderResults> results_in(const std::string& dir);

struct FolderClaim {
  std::string dir;
  std::string key;            // names the folder in messages: "--out", "output.dir", "name"
  ResultsKind mine;           // what the command writes
  std::string campaign_text;  // the bytes of its campaign file (DIR/campaign.toml's if same)
  bool force = false;
  bool own_kind_needs_force = false;  // true: the same command's results also need --force
};

// Refuses, with InputError(marker, key, one line), a folder holding another command's results or
// results of another campaign (DIR/campaign.toml differs from campaign_text), and with
// own_kind_needs_force also results of the same kind and campaign, unless `force`. Then creates
// the folder and proves that a file can be written in it (InputError(dir, key) otherwise), so
// an unwritable folder is refused before any simulation. With `force`, removes the marker files
// of the other kinds and the MPI part folders holding them: the folder then holds the new results
// only. Call it holding the folder's lock (folder_lock.h).
void claim_results_folder(const FolderClaim& claim);

}  // namespace esv
