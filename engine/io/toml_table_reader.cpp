#include "io/toml_table_reader.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "core/edit_distance.h"

namespace esv::io {

namespace {

const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    default:
      return "nothing";
  }
}

}  // namespace

TomlTableReader::TomlTableReader(const toml::table& table, std::string file, std::string path)
    : table_(&table), file_(std::move(file)), path_(std::move(path)) {}

std::string TomlTableReader::full_key(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void TomlTableReader::fail(const std::string& key, const std::string& reason) const {
  throw InputError(file_, key.empty() ? path_ : full_key(key), reason);
}

bool TomlTableReader::has(const std::string& key) const { return table_->contains(key); }

bool TomlTableReader::is_string(const std::string& key) const {
  const toml::node* n = table_->get(key);
  return n && n->is_string();
}

const toml::node* TomlTableReader::node(const std::string& key) {
  read_.insert(key);
  return table_->get(key);
}

double TomlTableReader::to_double(const toml::node& n, const std::string& key) const {
  double v;
  if (auto i = n.as_integer())
    v = static_cast<double>(i->get());
  else if (auto f = n.as_floating_point())
    v = f->get();
  else
    fail(key, fmt::format("expected a number, got {}", type_name(n)));
  if (!std::isfinite(v)) fail(key, fmt::format("must be finite, got {}", v));
  return v;
}

std::optional<double> TomlTableReader::number(const std::string& key) {
  const auto* n = node(key);
  if (!n) return std::nullopt;
  return to_double(*n, key);
}

double TomlTableReader::number(const std::string& key, double fallback) {
  return number(key).value_or(fallback);
}

double TomlTableReader::required_number(const std::string& key) {
  auto v = number(key);
  if (!v) fail(key, "missing (required)");
  return *v;
}

std::optional<std::int64_t> TomlTableReader::integer(const std::string& key) {
  const auto* n = node(key);
  if (!n) return std::nullopt;
  if (auto i = n->as_integer()) return i->get();
  fail(key, fmt::format("expected an integer, got {}", type_name(*n)));
}

std::optional<bool> TomlTableReader::boolean(const std::string& key) {
  const auto* n = node(key);
  if (!n) return std::nullopt;
  if (auto b = n->as_boolean()) return b->get();
  fail(key, fmt::format("expected true or false, got {}", type_name(*n)));
}

std::optional<std::string> TomlTableReader::string(const std::string& key) {
  const auto* n = node(key);
  if (!n) return std::nullopt;
  if (auto s = n->as_string()) return s->get();
  fail(key, fmt::format("expected a string, got {}", type_name(*n)));
}

std::optional<int> TomlTableReader::choice(const std::string& key,
                                           const std::vector<std::string>& names) {
  auto s = string(key);
  if (!s) return std::nullopt;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (*s == names[i]) return static_cast<int>(i);
  std::string list;
  for (const auto& name : names) list += (list.empty() ? "" : ", ") + name;
  fail(key, fmt::format("unknown value \"{}\" (expected one of: {})", *s, list));
}

std::optional<Eigen::VectorXd> TomlTableReader::vector(const std::string& key) {
  const auto* n = node(key);
  if (!n) return std::nullopt;
  const auto* arr = n->as_array();
  if (!arr) fail(key, fmt::format("expected an array of numbers, got {}", type_name(*n)));
  if (arr->empty()) fail(key, "must not be empty");
  Eigen::VectorXd v(static_cast<Eigen::Index>(arr->size()));
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto& e = *arr->get(i);
    if (!e.is_number())
      fail(key, fmt::format("element {} must be a number, got {}", i + 1, type_name(e)));
    v(static_cast<Eigen::Index>(i)) = to_double(e, key);
  }
  return v;
}

std::optional<Eigen::MatrixXd> TomlTableReader::matrix(const std::string& key) {
  const auto* n = node(key);
  if (!n) return std::nullopt;
  const auto* rows = n->as_array();
  if (!rows || rows->empty() || !rows->get(0)->is_array())
    fail(key, "expected a matrix as an array of rows, e.g. [[2.0, 0.0], [0.0, 2.0]]");
  const std::size_t r = rows->size();
  const std::size_t c = rows->get(0)->as_array()->size();
  Eigen::MatrixXd m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
  for (std::size_t i = 0; i < r; ++i) {
    const auto* row = rows->get(i)->as_array();
    if (!row) fail(key, fmt::format("row {} is not an array", i + 1));
    if (row->size() != c)
      fail(key, fmt::format("row {} has {} entries, row 1 has {}", i + 1, row->size(), c));
    for (std::size_t j = 0; j < c; ++j) {
      const auto& e = *row->get(j);
      if (!e.is_number())
        fail(key,
             fmt::format("entry ({}, {}) must be a number, got {}", i + 1, j + 1, type_name(e)));
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = to_double(e, key);
    }
  }
  return m;
}

std::optional<std::vector<std::string>> TomlTableReader::string_array(const std::string& key) {
  const auto* n = node(key);
  if (!n) return std::nullopt;
  const auto* arr = n->as_array();
  if (!arr) fail(key, fmt::format("expected an array of strings, got {}", type_name(*n)));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto* s = arr->get(i)->as_string();
    if (!s) fail(key, fmt::format("element {} must be a string", i + 1));
    out.push_back(s->get());
  }
  return out;
}

std::optional<TomlTableReader> TomlTableReader::table(const std::string& key) {
  const auto* n = node(key);
  if (!n) return std::nullopt;
  const auto* t = n->as_table();
  if (!t) fail(key, fmt::format("expected a table [{}], got {}", full_key(key), type_name(*n)));
  return TomlTableReader(*t, file_, full_key(key));
}

void TomlTableReader::expect_only(const std::vector<std::string>& keys) {
  for (const auto& k : keys) read_.insert(k);
  finish();
  read_.clear();
}

void TomlTableReader::finish() const {
  for (const auto& [k, v] : *table_) {
    const std::string key(k.str());
    if (read_.count(key)) continue;
    std::string best;
    std::size_t best_d = 3;
    for (const auto& known : read_) {
      const std::size_t d = edit_distance(key, known);
      if (d < best_d) best_d = d, best = known;
    }
    fail(key, best.empty() ? std::string("unknown key")
                           : fmt::format("unknown key (did you mean \"{}\"?)", best));
  }
}

}  // namespace esv::io
