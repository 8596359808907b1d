#pragma once
// A parameter struct's numbers as (key, value) pairs, and back — through the struct's own visit(), so the
// keys exist once: the slave's Welcome lists an environment's parameters with the keys its config uses, and
// the master reads them into the same struct (docs/PROTOCOL.md, "The Welcome's parameters").
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/config/schema.hpp"
#include "common/types.hpp"

namespace forcelink::config {

using NamedValues = std::vector<std::pair<std::string, double>>;

/// What both visitors below skip: everything that is not a number, and sections and lists (a Welcome is one
/// flat list of names).
struct SkipsAllButNumbers {
  template <class... A>
  void section(A&&...) {}
  template <class... A>
  void list(A&&...) {}
  template <class... A>
  void path_list(A&&...) {}
  template <class... A>
  void flag(A&&...) {}
  template <class... A>
  void text(A&&...) {}
  template <class... A>
  void choice(A&&...) {}
  template <class... A>
  void path(A&&...) {}
  template <class... A>
  void vec3(A&&...) {}
  template <class... A>
  void gains3(A&&...) {}
  template <class... A>
  void points2(A&&...) {}
  void require(const std::string&, std::string_view) const {}
};

/// Visits a struct and keeps its numbers (numbers and integers; flags, texts, choices and vectors are not
/// numbers a Welcome carries).
class NumberCollector : public SkipsAllButNumbers {
 public:
  explicit NumberCollector(NamedValues& out) : out_(out) {}
  void number(std::string_view key, const double& v, Range, std::string_view) { out_.emplace_back(key, v); }
  void integer(std::string_view key, const int& v, int, int, std::string_view) { out_.emplace_back(key, v); }

 private:
  NamedValues& out_;
};

/// Visits a struct and sets each number found in `values` under its key; others keep their value.
class NumberReader : public SkipsAllButNumbers {
 public:
  explicit NumberReader(const NamedValues& values) : values_(values) {}
  void number(std::string_view key, double& v, Range, std::string_view) {
    for (const auto& [k, value] : values_)
      if (k == key) v = value;
  }
  template <class... A>
  void integer(A&&...) {}

 private:
  const NamedValues& values_;
};

template <class T>
NamedValues collect_numbers(T params) {
  NamedValues out;
  NumberCollector c(out);
  params.visit(c);
  return out;
}

template <class T>
T read_numbers(const NamedValues& values, T params = {}) {
  NumberReader r(values);
  params.visit(r);
  return params;
}

}  // namespace forcelink::config
