#pragma once
// Registries of kinds — the slave's environments, the master's devices — and the config value that picks
// one. A kind is a row: its name, a description, its parameter struct (declared once with visit()) and a
// factory. The config loads the kind's name and its parameters at load time and keeps the parameters behind
// a small virtual interface, so after loading nothing compares a kind's name: make() goes straight to the
// chosen row's factory. Adding a kind is one row in the registry's list; tests may add rows at run time.
#include <deque>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "common/config/loader.hpp"
#include "common/config/numbers.hpp"
#include "common/config/obstacle_collector.hpp"
#include "common/config/printer.hpp"

namespace forcelink::config {

/// The parameters of one kind, type-erased; Context is what the factory needs beside them.
template <class Product, class Context>
class KindParams {
 public:
  virtual ~KindParams() = default;
  virtual void visit(YamlLoader& v) = 0;
  virtual void visit(YamlPrinter& v) = 0;
  virtual void visit(ObstacleCollector& v) = 0;  ///< what a view draws of the kind's parameters
  virtual void visit(NumberReader& v) = 0;       ///< a study sets a number by its key
  /// What the kind says of itself with these parameters, by key: an environment's Welcome parameters.
  [[nodiscard]] virtual NamedValues described() const = 0;
  [[nodiscard]] virtual Product make(const Context& context) const = 0;
  [[nodiscard]] virtual std::unique_ptr<KindParams> clone() const = 0;
};

template <class Product, class Context, class Params>
class KindParamsOf final : public KindParams<Product, Context> {
 public:
  using Factory = std::function<Product(const Params&, const Context&)>;
  using Describe = std::function<NamedValues(const Params&)>;  ///< none: the parameters' own numbers
  explicit KindParamsOf(Factory factory, Describe describe = {})
      : factory_(std::move(factory)), describe_(std::move(describe)) {}
  void visit(YamlLoader& v) override { params.visit(v); }
  void visit(YamlPrinter& v) override { params.visit(v); }
  void visit(ObstacleCollector& v) override { params.visit(v); }
  void visit(NumberReader& v) override { params.visit(v); }
  [[nodiscard]] NamedValues described() const override {
    return describe_ ? describe_(params) : collect_numbers(params);
  }
  [[nodiscard]] Product make(const Context& context) const override { return factory_(params, context); }
  [[nodiscard]] std::unique_ptr<KindParams<Product, Context>> clone() const override {
    return std::make_unique<KindParamsOf>(*this);
  }
  Params params;

 private:
  Factory factory_;
  Describe describe_;
};

template <class Product, class Context>
struct Kind {
  std::string name;
  std::string description;
  std::function<std::unique_ptr<KindParams<Product, Context>>()> defaults;  ///< parameters at their defaults
};

/// One row of a registry: `name`, `description`, the parameter struct P, its factory, and what the kind says
/// of itself with given parameters (none: P's numbers).
template <class Product, class Context, class P>
Kind<Product, Context> kind(std::string name, std::string description,
                            typename KindParamsOf<Product, Context, P>::Factory factory,
                            typename KindParamsOf<Product, Context, P>::Describe describe = {}) {
  return {std::move(name), std::move(description), [factory, describe] {
            return std::make_unique<KindParamsOf<Product, Context, P>>(factory, describe);
          }};
}

/// The factory of a kind whose code is a library of its own — hardware (libusb, comedilib), linked only by the
/// programs that drive it (docs/ARCHITECTURE.md, "Rooms"). The kind's row stays in the shared registry, so
/// every program loads, prints and describes its configs; the row's factory is this slot's. The library
/// fills the slot when a program that links it asks (its provide function, called first thing in main);
/// in a program that has not, building the kind is refused with a ConfigError naming the library. One slot
/// per parameter struct P (a kind's parameters are its own type).
template <class Product, class Context, class P>
class FactorySlot {
 public:
  using Factory = typename KindParamsOf<Product, Context, P>::Factory;

  static void fill(Factory factory) { slot() = std::move(factory); }
  [[nodiscard]] static bool filled() { return static_cast<bool>(slot()); }

  /// The factory a row of `kind` names: the slot's, filled or not when it is called.
  [[nodiscard]] static Factory factory_of(std::string kind, std::string library) {
    return [kind = std::move(kind), library = std::move(library)](const P& p, const Context& c) -> Product {
      const Factory& filled_factory = slot();
      if (!filled_factory)
        throw ConfigError("kind '" + kind + "': this program cannot build it (the kind's code, " + library +
                          ", is not linked into it)");
      return filled_factory(p, c);
    };
  }

 private:
  static Factory& slot() {
    static Factory factory;
    return factory;
  }
};

template <class Product, class Context>
class Registry {
 public:
  explicit Registry(std::vector<Kind<Product, Context>> kinds) : kinds_(kinds.begin(), kinds.end()) {}

  /// Adds a kind at run time (tests); a name already taken is a programming error.
  void add(Kind<Product, Context> k) {
    if (find(k.name)) throw std::logic_error("kind '" + k.name + "' is registered twice");
    kinds_.push_back(std::move(k));
  }
  [[nodiscard]] const Kind<Product, Context>* find(std::string_view name) const {
    for (const auto& k : kinds_)
      if (k.name == name) return &k;
    return nullptr;
  }
  [[nodiscard]] std::vector<std::string_view> names() const {
    std::vector<std::string_view> out;
    for (const auto& k : kinds_) out.emplace_back(k.name);
    return out;
  }
  /// "  name  description" lines, for --help.
  [[nodiscard]] std::string help() const {
    std::string out;
    for (const auto& k : kinds_) out += "  " + k.name + ": " + k.description + "\n";
    return out;
  }

 private:
  std::deque<Kind<Product, Context>> kinds_;  // a deque: adding a kind keeps pointers to the others valid
};

/// A config value: the chosen kind and its parameters. Traits names the registry:
///   using Product = ...; using Context = ...; static Registry<Product, Context>& registry();
template <class Traits>
class KindChoice {
 public:
  using Product = typename Traits::Product;
  using Context = typename Traits::Context;
  using Params = KindParams<Product, Context>;

  explicit KindChoice(std::string_view name) { select(name); }
  KindChoice(const KindChoice& o) : kind_(o.kind_), params_(o.params_->clone()) {}
  KindChoice& operator=(const KindChoice& o) {
    if (this != &o) kind_ = o.kind_, params_ = o.params_->clone();
    return *this;
  }

  /// Chooses a kind with its default parameters (programs and tests; configs choose through visit()).
  void select(std::string_view name) {
    kind_ = Traits::registry().find(name);
    if (!kind_) throw std::logic_error("no kind '" + std::string(name) + "' is registered");
    params_ = kind_->defaults();
  }
  [[nodiscard]] const std::string& name() const { return kind_->name; }
  [[nodiscard]] const std::string& description() const { return kind_->description; }
  [[nodiscard]] Product make(const Context& context) const { return params_->make(context); }

  /// The chosen kind's parameters as their struct P (the caller knows the kind).
  template <class P>
  [[nodiscard]] P& params() {
    auto* typed = dynamic_cast<KindParamsOf<Product, Context, P>*>(params_.get());
    if (!typed) throw std::logic_error("kind '" + name() + "' has other parameters");
    return typed->params;
  }
  template <class P>
  [[nodiscard]] const P& params() const {
    return const_cast<KindChoice*>(this)->params<P>();
  }
  /// The parameters as P when the chosen kind's are of that type, else null.
  template <class P>
  [[nodiscard]] const P* params_if() const {
    const auto* typed = dynamic_cast<const KindParamsOf<Product, Context, P>*>(params_.get());
    return typed ? &typed->params : nullptr;
  }

  /// The name under `key`, refused unless registered (the error lists the kinds); then the parameters,
  /// in the mapping `v` (inline) — the caller wraps it in a section when the kind's keys have their own.
  template <class V>
  void visit_name(V& v, std::string_view key, std::string_view doc) {
    std::string name = kind_->name;
    v.choice(key, name, Traits::registry().names(), doc);
    if (name != kind_->name) select(name);
  }
  template <class V>
  void visit_params(V& v) {
    params_->visit(v);
  }
  /// The obstacles among the chosen kind's parameters (none for most kinds).
  [[nodiscard]] std::vector<Obstacle> obstacles() const {
    ObstacleCollector c;
    params_->visit(c);
    return c.obstacles;
  }
  /// What the chosen kind says of itself with its parameters (an environment: its Welcome's parameters,
  /// without building it).
  [[nodiscard]] NamedValues described() const { return params_->described(); }
  /// Sets the numbers of the chosen kind's parameters found in `values` under their keys; others stay.
  void set_numbers(const NamedValues& values) {
    NumberReader r(values);
    params_->visit(r);
  }
  /// The parameters as a section named after the kind (environment.model: arm1dof → environment.arm1dof).
  template <class V>
  void visit_section(V& v) {
    struct Section {
      KindChoice& choice;
      void visit(V& inner) { choice.visit_params(inner); }
    } section{*this};
    v.section(kind_->name, section, kind_->description);
  }

 private:
  const Kind<Product, Context>* kind_ = nullptr;
  std::unique_ptr<Params> params_;
};

}  // namespace forcelink::config
