#pragma once
// A parameter struct's numbers as (key, value) pairs, and back — through the struct's own visit(), so the
// keys exist once: the slave's Welcome lists an environment's parameters with the keys its config uses, and
// the master reads them into the same struct (docs/PROTOCOL.md, "The Welcome's parameters").
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/config/schema.hpp"
#include "common/config/skipping_visitor.hpp"
#include "common/error.hpp"
#include "common/types.hpp"

namespace forcelink::config {

using NamedValues = std::vector<std::pair<std::string, double>>;

/// Visits a struct and keeps its numbers (numbers and integers; flags, texts, choices and vectors are not
/// numbers a Welcome carries).
class NumberCollector : public SkippingVisitor {
 public:
  explicit NumberCollector(NamedValues& out) : out_(out) {}
  void number(std::string_view key, const double& v, Range, std::string_view) { out_.emplace_back(key, v); }
  void integer(std::string_view key, const int& v, int, int, std::string_view) { out_.emplace_back(key, v); }

 private:
  NamedValues& out_;
};

/// Visits a struct and sets each number found in `values` under its key; others keep their value.
class NumberReader : public SkippingVisitor {
 public:
  explicit NumberReader(const NamedValues& values) : values_(values) {}
  /// A value outside the key's range is the peer's error (a slave built from another schema, or a hostile
  /// one), refused here so that no reader takes it in: the view, the master's mapping, the operators.
  void number(std::string_view key, double& v, Range range, std::string_view) {
    for (const auto& [k, value] : values_) {
      if (k != key) continue;
      if (!range.contains(value))
        throw ProtocolViolation("the Welcome's parameter '" + k + "' is " + (std::ostringstream() << value).str() +
                                "; it must be " + range.describe());
      v = value;
    }
  }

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
