#pragma once
// The registry of the slave's environments: one row per kind in slave/environments.cpp. The config's
// `environment.model` names the row; its parameters are the section of the same name.
#include <memory>

#include <type_traits>

#include "common/config/kinds.hpp"
#include "common/rt/configure_only.hpp"
#include "slave/environment.hpp"
#include "slave/hardware_environment.hpp"

namespace forcelink::slave {

/// What an environment's factory gets beside its parameters (nothing yet: a hardware environment will get
/// its device path here).
struct EnvironmentContext {};

struct EnvironmentKinds {
  using Product = std::unique_ptr<Environment>;
  using Context = EnvironmentContext;
  static config::Registry<Product, Context>& registry();
};

/// The row of an environment class Env built from its parameter struct P: `Env(const P&)` for a model,
/// `Env(const P&, ConfigureOnly)` for hardware (configured here, activated by its owner: the lifecycle). What it says of
/// itself is its Welcome's parameters: `Env::welcome_parameters(p)` when Env has it (hardware, which must not
/// be opened to be described), else those of a model built from p and never stepped. The rest of the kind —
/// units, scene, tip, what it offers a task — is its row in the programs' table
/// (common/model/environment_kind.hpp), under the same name.
template <class Env, class P>
config::Kind<EnvironmentKinds::Product, EnvironmentContext> environment_kind(std::string name,
                                                                             std::string description) {
  return config::kind<EnvironmentKinds::Product, EnvironmentContext, P>(
      std::move(name), std::move(description),
      [](const P& p, const EnvironmentContext&) -> EnvironmentKinds::Product {
        if constexpr (std::is_base_of_v<HardwareEnvironment, Env>)
          return std::make_unique<Env>(p, ConfigureOnly{});  // its owner activates it
        else
          return std::make_unique<Env>(p);
      },
      [](const P& p) -> config::NamedValues {
        if constexpr (requires { Env::welcome_parameters(p); })
          return Env::welcome_parameters(p);
        else
          return Env(p).parameters();
      });
}

/// The row of a hardware environment class Env: its parameters P here, and what it says of itself,
/// `Env::welcome_parameters(p)`, which must not open the hardware (nor need its library: define it in Env's
/// header); its factory is filled by Env's own library (EnvironmentFactorySlot<P>::fill, in the library's
/// provide function) in the programs that link it.
template <class P>
using EnvironmentFactorySlot = config::FactorySlot<EnvironmentKinds::Product, EnvironmentContext, P>;
template <class Env, class P>
config::Kind<EnvironmentKinds::Product, EnvironmentContext> hardware_environment_kind(std::string name,
                                                                                      std::string description,
                                                                                      std::string library) {
  auto factory = EnvironmentFactorySlot<P>::factory_of(name, std::move(library));
  return config::kind<EnvironmentKinds::Product, EnvironmentContext, P>(
      std::move(name), std::move(description), std::move(factory),
      [](const P& p) -> config::NamedValues { return Env::welcome_parameters(p); });
}

}  // namespace forcelink::slave
