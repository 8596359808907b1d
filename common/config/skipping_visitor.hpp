#pragma once
// A parameter visitor that skips every entry: the base of the visitors that want one or two kinds of entry
// out of a struct (its numbers for a Welcome, its obstacles for a view). A derived visitor declares the
// entries it keeps; the others fall through to these.
#include <string>
#include <string_view>

namespace forcelink::config {

struct SkippingVisitor {
  template <class... A>
  void number(A&&...) {}
  template <class... A>
  void integer(A&&...) {}
  template <class... A>
  void flag(A&&...) {}
  template <class... A>
  void text(A&&...) {}
  template <class... A>
  void choice(A&&...) {}
  template <class... A>
  void path(A&&...) {}
  template <class... A>
  void path_list(A&&...) {}
  template <class... A>
  void vec3(A&&...) {}
  template <class... A>
  void gains3(A&&...) {}
  template <class... A>
  void points2(A&&...) {}
  template <class... A>
  void section(A&&...) {}
  template <class... A>
  void list(A&&...) {}
  void require(const std::string&, std::string_view) const {}
};

}  // namespace forcelink::config
