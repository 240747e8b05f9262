#include <cmath>

#include "ocelot/error.hpp"
#include "ocelot/params.hpp"
#include "test_support.hpp"

using namespace ocelot;

namespace {

Schema exampleSchema() {
  Schema s;
  s.required("friction", ParamType::Double, "friction coefficient").positive();
  s.withDefault("points", ParamType::Int, "4", "contact points per foot").range(1, 16);
  s.withDefault("method", ParamType::String, "bdf", "method").choices({"bdf", "adams"});
  s.optional("gains", ParamType::DoubleList, "gains").size(3);
  s.withDefault("flag", ParamType::Bool, "false", "a switch");
  s.optional("bounds", ParamType::DoubleList, "bounds, may be infinite").allowInfinite();
  s.optional("extra", ParamType::Any, "read by the plugin");
  return s;
}

Params validate(const std::string& yaml) {
  return validateParams(exampleSchema(), YAML::Load(yaml), "cfg.yaml", "plugin 'contacts'",
                        {"plugin"});
}

}  // namespace

TEST(Params, FillsDefaultsAndReadsValues) {
  Params p = validate("{plugin: x, friction: 0.3}");
  EXPECT_DOUBLE_EQ(p.getDouble("friction"), 0.3);
  EXPECT_EQ(p.getInt("points"), 4);
  EXPECT_EQ(p.getString("method"), "bdf");
  EXPECT_FALSE(p.has("gains"));
}

TEST(Params, UnknownKeySuggestsClosestWithLocation) {
  expectErrorContaining<ConfigError>(
      [] { validate("friction: 0.3\nfriciton_x: 1\n"); },
      {"cfg.yaml:2:1", "unknown key 'friciton_x'", "did you mean 'friction'"});
}

TEST(Params, WrongTypeIsRefused) {
  expectErrorContaining<ConfigError>([] { validate("{friction: high}"); },
                                     {"key 'friction'", "expected double", "'high'"});
  expectErrorContaining<ConfigError>([] { validate("{friction: 1, points: 2.5}"); },
                                     {"key 'points'", "expected int"});
  expectErrorContaining<ConfigError>([] { validate("{friction: 1, gains: {a: 3}}"); },
                                     {"key 'gains'", "expected list of doubles"});
}

TEST(Params, OutOfRangeIsRefused) {
  expectErrorContaining<ConfigError>([] { validate("{friction: -0.1}"); },
                                     {"key 'friction'", "out of range", "> 0"});
  expectErrorContaining<ConfigError>([] { validate("{friction: 1, points: 40}"); },
                                     {"key 'points'", "<= 16"});
  expectErrorContaining<ConfigError>([] { validate("{friction: 1, gains: [1, 2]}"); },
                                     {"key 'gains'", "expected 3 elements, got 2"});
  expectErrorContaining<ConfigError>([] { validate("{friction: 1, method: bfd}"); },
                                     {"'bfd' is not one of", "did you mean 'bdf'"});
}

TEST(Params, MissingRequiredIsRefused) {
  expectErrorContaining<ConfigError>(
      [] { validate("{points: 2}"); },
      {"cfg.yaml:1:1", "missing required key 'friction'", "friction coefficient"});
}

TEST(Params, ClosestMatch) {
  EXPECT_EQ(closestMatch("ipot", {"ipopt", "nlopt"}), "ipopt");
  EXPECT_EQ(closestMatch("zzzzzz", {"ipopt", "nlopt"}), "");
}

// A quoted "1" was taken for the number 1, yes/on for true, 0x10 for 16.
TEST(Params, NumbersAndBooleansArePlainScalars) {
  expectErrorContaining<ConfigError>([] { validate("{friction: \"0.3\"}"); },
                                     {"cfg.yaml:1:", "key 'friction'", "quoted string"});
  expectErrorContaining<ConfigError>([] { validate("{friction: !!float 0.3}"); },
                                     {"key 'friction'", "tagged"});
  expectErrorContaining<ConfigError>([] { validate("{friction: 1, points: '4'}"); },
                                     {"key 'points'", "quoted string"});
  expectErrorContaining<ConfigError>([] { validate("{friction: 1, points: 0x4}"); },
                                     {"key 'points'", "expected int"});
  expectErrorContaining<ConfigError>([] { validate("{friction: 1, points: 3000000000}"); },
                                     {"key 'points'", "out of range"});
  expectErrorContaining<ConfigError>([] { validate("{friction: 1, flag: yes}"); },
                                     {"key 'flag'", "true or false"});
  expectErrorContaining<ConfigError>([] { validate("{friction: 1, gains: [1, \"2\", 3]}"); },
                                     {"key 'gains'", "list element", "quoted string"});
  EXPECT_TRUE(validate("{friction: 1, flag: true}").getBool("flag"));
}

TEST(Params, InfinityOnlyWhereTheSchemaSaysSo) {
  expectErrorContaining<ConfigError>([] { validate("{friction: .inf}"); },
                                     {"key 'friction'", "expected a finite number"});
  expectErrorContaining<ConfigError>([] { validate("{friction: 1, gains: [1, -.inf, 3]}"); },
                                     {"key 'gains'", "expected a finite number"});
  EXPECT_EQ(validate("{friction: 1, bounds: [-.inf, 1]}").getDoubles("bounds")[0], -INFINITY);
  expectErrorContaining<ConfigError>([] { validate("{friction: 1, bounds: [.nan]}"); },
                                     {"key 'bounds'", "NaN"});
}

// A getter on a key the schema does not type threw yaml-cpp's "bad conversion".
TEST(Params, GettersNameTheKeyAndLocation) {
  const Params p = validate("{friction: 1, extra: [1]}");
  expectErrorContaining<ConfigError>([&] { p.getInt("extra"); },
                                     {"cfg.yaml:1:", "key 'extra'", "expected an int", "a list"});
  expectErrorContaining<ConfigError>([&] { p.getString("extra"); },
                                     {"key 'extra'", "expected a string"});
  expectErrorContaining<ConfigError>([&] { p.getBool("extra"); }, {"key 'extra'", "true or false"});
  expectErrorContaining<ConfigError>(
      [&] { validate("{friction: 1, extra: {a: 1}}").getDoubles("extra"); },
      {"key 'extra'", "list of numbers"});
  expectErrorContaining<ConfigError>(
      [&] { validate("{friction: 1, extra: [a, [b]]}").getStrings("extra"); },
      {"key 'extra'", "is not a string"});
}

TEST(Params, DuplicateKeysAreRefused) {
  expectErrorContaining<ConfigError>(
      [] { validate("{friction: 1, friction: 2}"); },
      {"cfg.yaml:1:15", "duplicate key 'friction'", "first at cfg.yaml:1:2"});
}
