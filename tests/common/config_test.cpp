#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/config/loader.hpp"
#include "common/config/printer.hpp"
#include "support/temp_files.hpp"

namespace forcelink::config {
namespace {

struct Inner {
  double mass_kg = 1.0;
  Vec3 start_m = Vec3::Zero();
  Vec3 gains = Vec3::Constant(2.0);
  template <class V>
  void visit(V& v) {
    v.number("mass_kg", mass_kg, positive(), "mass [kg]");
    v.vec3("start_m", start_m, any(), "start [m]");
    v.gains3("gains", gains, non_negative(), "per-axis gains");
  }
};

struct Sample {
  double rate_hz = 1000.0;
  int rounds = 3;
  bool verbose = false;
  std::string model = "a";
  Inner inner;
  template <class V>
  void visit(V& v) {
    v.number("rate_hz", rate_hz, positive(100000), "rate [Hz]");
    v.integer("rounds", rounds, 1, 100, "rounds");
    v.flag("verbose", verbose, "talk more");
    v.choice("model", model, {"a", "b"}, "which model");
    v.section("inner", inner, "inner section");
  }
};

std::string write_temp(const std::string& text) {
  static int n = 0;
  const std::string path = testing::temp_file("cfg_" + std::to_string(n++) + ".yaml");
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& text) {
  try {
    load_file<Sample>(write_temp(text));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, ValidFileLoads) {
  const auto s = load_file<Sample>(
      write_temp("rate_hz: 500\nrounds: 2\nmodel: b\ninner:\n  mass_kg: 0.5\n  start_m: [1, 2, 3]\n"));
  EXPECT_EQ(s.rate_hz, 500.0);
  EXPECT_EQ(s.rounds, 2);
  EXPECT_EQ(s.model, "b");
  EXPECT_EQ(s.inner.mass_kg, 0.5);
  EXPECT_EQ(s.inner.start_m, Vec3(1, 2, 3));
}

TEST(Config, AbsentKeysKeepTheirDefaults) {
  const auto s = load_file<Sample>(write_temp("rounds: 5\n"));
  EXPECT_EQ(s.rate_hz, 1000.0);
  EXPECT_EQ(s.inner.mass_kg, 1.0);
}

TEST(Config, WrongTypeNamesFileLineAndKey) {
  const std::string e = error_of("rounds: 2\nrate_hz: fast\n");
  EXPECT_NE(e.find(":2: key 'rate_hz'"), std::string::npos) << e;
  EXPECT_NE(e.find("'fast'"), std::string::npos) << e;
}

TEST(Config, UnknownKeyIsRefusedWithItsLine) {
  const std::string e = error_of("rate_hz: 5\ninner:\n  mass_kg: 1\n  mas_kg: 2\n");
  EXPECT_NE(e.find(":4: key 'inner.mas_kg': unknown key"), std::string::npos) << e;
}

TEST(Config, NegativeMassIsRefused) {
  const std::string e = error_of("inner:\n  mass_kg: -1\n");
  EXPECT_NE(e.find(":2: key 'inner.mass_kg': must be > 0, got -1"), std::string::npos) << e;
}

TEST(Config, ZeroRateIsRefused) {
  EXPECT_NE(error_of("rate_hz: 0\n").find("key 'rate_hz': must be between 0 (exclusive)"), std::string::npos);
}

TEST(Config, BadChoiceListsTheChoices) {
  EXPECT_NE(error_of("model: c\n").find("must be one of {a, b}, got 'c'"), std::string::npos);
}

TEST(Config, WrongVectorLengthIsRefused) {
  EXPECT_NE(error_of("inner:\n  start_m: [1, 2]\n").find("key 'inner.start_m': expected a list of 3"),
            std::string::npos);
}

TEST(Config, GainsAreOneNumberForAllAxesOrAListOfThree) {
  EXPECT_EQ(load_file<Sample>(write_temp("inner:\n  gains: 5\n")).inner.gains, Vec3(5, 5, 5));
  EXPECT_EQ(load_file<Sample>(write_temp("inner:\n  gains: [1, 2, 3]\n")).inner.gains, Vec3(1, 2, 3));
  EXPECT_NE(error_of("inner:\n  gains: [1, 2]\n").find("key 'inner.gains': expected a list of 3"),
            std::string::npos);
  EXPECT_NE(error_of("inner:\n  gains: -1\n").find("key 'inner.gains'"), std::string::npos);
  // Printed back: one number when the axes agree, the list when not; both load to the same values.
  Sample s;
  s.inner.gains = {1, 2, 3};
  EXPECT_NE(to_yaml(s).find("gains: [1, 2, 3]"), std::string::npos) << to_yaml(s);
  EXPECT_EQ(load_file<Sample>(write_temp(to_yaml(s))).inner.gains, Vec3(1, 2, 3));
  EXPECT_NE(to_yaml(Sample{}).find("gains: 2"), std::string::npos) << to_yaml(Sample{});
}

TEST(Config, InvalidYamlNamesTheLine) {
  EXPECT_NE(error_of("rate_hz: 5\nrounds: [1,\n").find("not valid YAML"), std::string::npos);
}

TEST(Config, MissingFileIsAConfigError) {
  EXPECT_THROW(load_file<Sample>("/nonexistent/forcelink.yaml"), ConfigError);
}

TEST(Config, PrintedConfigLoadsBackToTheSameValues) {
  Sample s;
  s.rate_hz = 250.5;
  s.model = "b";
  s.inner.start_m = Vec3(0.1, -0.2, 0.3);
  const auto back = load_file<Sample>(write_temp(to_yaml(s)));
  EXPECT_EQ(back.rate_hz, 250.5);
  EXPECT_EQ(back.model, "b");
  EXPECT_EQ(back.inner.start_m, s.inner.start_m);
}

}  // namespace
}  // namespace forcelink::config

namespace forcelink::config {
namespace {

TEST(Config, ADuplicateKeyIsAnErrorNamingBothLines) {
  const auto e = error_of("rate_hz: 500\nrounds: 2\nrate_hz: 700\n");
  EXPECT_NE(e.find(":3: key 'rate_hz': duplicate key (first given on line 1)"), std::string::npos) << e;
  EXPECT_NE(error_of("inner:\n  mass_kg: 1\n  mass_kg: 2\n").find("key 'inner.mass_kg': duplicate"),
            std::string::npos);
}

TEST(Config, ASymlinkLoopIsAConfigErrorNotACrash) {
  const auto dir = std::filesystem::temp_directory_path() / ("forcelink_loop_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::filesystem::remove(dir / "a.yaml");
  std::filesystem::remove(dir / "b.yaml");
  std::filesystem::create_symlink(dir / "b.yaml", dir / "a.yaml");
  std::filesystem::create_symlink(dir / "a.yaml", dir / "b.yaml");
  try {
    load_file<Sample>((dir / "a.yaml").string());
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("a.yaml: cannot open configuration file"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(Config, AFileOverTheSizeLimitIsRefusedBeforeItIsRead) {
  const auto e = error_of("rate_hz: 500\n# " + std::string(kMaxConfigBytes, 'x') + "\n");
  EXPECT_NE(e.find("a configuration file is at most"), std::string::npos) << e;
}

}  // namespace
}  // namespace forcelink::config

namespace forcelink::config {
namespace {

struct Named {
  std::string task_file, firmware_file;
  template <class V>
  void visit(V& v) {
    v.number("unused", unused, any(), "a key before the path");
    v.path("task_file", task_file, "a file read as the program starts");
    v.path("firmware_file", firmware_file, "a device's file", FileCheck::kByTheDevice);
  }
  double unused = 0;
};

/// The error of a config whose line 2 names `target` as its task_file ("" when it loads).
std::string named_error(const std::string& target) {
  try {
    load_file<Named>(write_temp("unused: 1\ntask_file: " + target + "\n"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// Every kind of bad file a key can name is refused at load, at the key's line, before anything uses it.
TEST(Config, AFileAKeyNamesIsCheckedAtLoadNamingTheConfigsLineAndKey) {
  const auto dir = std::filesystem::temp_directory_path() / ("forcelink_named_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "folder");
  std::filesystem::create_symlink(dir / "loop_b", dir / "loop_a");
  std::filesystem::create_symlink(dir / "loop_a", dir / "loop_b");
  std::ofstream(dir / "ok.yaml") << "path_m: [[0, 0], [1, 0]]\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {(dir / "missing.yaml").string(), "which does not exist"},
      {(dir / "folder").string(), "a directory, not a file"},
      {(dir / "loop_a").string(), "which cannot be opened"},
      {"/dev/zero", "which is not a regular file"},
  };
  for (const auto& [target, why] : cases) {
    const std::string e = named_error(target);
    EXPECT_NE(e.find(".yaml:2: key 'task_file': names " + target + ", " + why), std::string::npos) << e;
  }
  EXPECT_EQ(named_error((dir / "ok.yaml").string()), "");
  // A device's file is the device's to check (the Falcon's firmware is named before it is there).
  EXPECT_NO_THROW(load_string<Named>("firmware_file: " + (dir / "missing.bin").string() + "\n", "c.yaml"));
  std::filesystem::remove_all(dir);
}

TEST(Config, AKeyFoundAfterLoadIsNamedByItsFileAndLine) {
  const std::string path = write_temp("rate_hz: 10\n\ninner:\n  mass_kg: 2\n");
  EXPECT_EQ(key_location(path, "rate_hz"), path + ":1: key 'rate_hz'");
  EXPECT_EQ(key_location(path, "inner.mass_kg"), path + ":4: key 'inner.mass_kg'");
  EXPECT_EQ(key_location(path, "rounds"), path + ": key 'rounds' (not set there: its default)");
}

}  // namespace
}  // namespace forcelink::config
