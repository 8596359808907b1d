#pragma once
// A visitor that picks a kind's obstacles out of its parameter struct, whatever the kind: what a view draws
// of a slave's config (the operator is not told of them; the researcher watching may be). Every other
// entry is skipped.
#include <string_view>
#include <type_traits>
#include <vector>

#include "common/config/skipping_visitor.hpp"
#include "common/model/manipulator3.hpp"

namespace forcelink::config {

class ObstacleCollector : public SkippingVisitor {
 public:
  template <class T>
  void section(std::string_view, T& inner, std::string_view) {
    inner.visit(*this);
  }
  template <class T>
  void list(std::string_view, std::vector<T>& items, std::size_t, std::string_view) {
    if constexpr (std::is_same_v<T, Obstacle>) obstacles.insert(obstacles.end(), items.begin(), items.end());
  }

  std::vector<Obstacle> obstacles;
};

}  // namespace forcelink::config
