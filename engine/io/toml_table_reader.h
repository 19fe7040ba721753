// TomlTableReader: typed, strict access to one TOML table. Every key read is marked; finish()
// reports the first key nobody read (typo protection), with a suggestion when one is close.
// Internal to engine/io: nothing outside this folder includes toml++.
#pragma once

#include <toml++/toml.h>

#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/input_error.h"

namespace esv::io {

class TomlTableReader {
 public:
  // `path` is the dotted name of the table ("" for the root); `allowed_tables` are sub-tables that
  // are read by other readers and so are not unknown.
  TomlTableReader(const toml::table& table, std::string file, std::string path);

  bool has(const std::string& key) const;
  bool is_string(const std::string& key) const;  // present and a string
  [[noreturn]] void fail(const std::string& key, const std::string& reason) const;
  std::string full_key(const std::string& key) const;

  std::optional<double> number(const std::string& key);
  double number(const std::string& key, double fallback);
  double required_number(const std::string& key);
  std::optional<std::int64_t> integer(const std::string& key);
  std::optional<bool> boolean(const std::string& key);
  std::optional<std::string> string(const std::string& key);
  // Enumerations: the value must be one of `names`; returns its index.
  std::optional<int> choice(const std::string& key, const std::vector<std::string>& names);
  std::optional<Eigen::VectorXd> vector(const std::string& key);
  std::optional<Eigen::MatrixXd> matrix(const std::string& key);
  std::optional<std::vector<std::string>> string_array(const std::string& key);
  // Sub-table (marked as read); nullopt when absent.
  std::optional<TomlTableReader> table(const std::string& key);

  // Marks `keys` as known (so finish() and the early check accept them) and fails at once on any
  // other key: lets a typo in a section name be reported before a missing-section error.
  void expect_only(const std::vector<std::string>& keys);

  // Throws on the first key that was not read.
  void finish() const;

  const std::string& file() const { return file_; }

 private:
  const toml::node* node(const std::string& key);
  double to_double(const toml::node& n, const std::string& key) const;

  const toml::table* table_;
  std::string file_;
  std::string path_;
  std::set<std::string> read_;
};

}  // namespace esv::io
