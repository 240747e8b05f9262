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
