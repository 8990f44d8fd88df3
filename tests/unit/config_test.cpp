// Service configuration: YAML + --set overrides, errors that name the key.
#include "common/service/config.hpp"

#include <gtest/gtest.h>

using ece::service::Config;

namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ece::Error& e) {
    return e.what();
  }
  return "";
}

TEST(Config, TypedGettersAndDefaults) {
  const auto c = Config::fromString("hand:\n  width_m: 0.12\n  name: rbo\nseed: 7\n", "svc.yaml");
  EXPECT_DOUBLE_EQ(c.get<double>("hand.width_m", 0.1), 0.12);
  EXPECT_EQ(c.get<std::string>("hand.name", ""), "rbo");
  EXPECT_EQ(c.get<int>("seed", 0), 7);
  EXPECT_EQ(c.get<int>("missing.key", 42), 42);
  EXPECT_TRUE(c.has("hand.width_m"));
  EXPECT_FALSE(c.has("hand.width"));
  // Reading did not insert anything (yaml-cpp's operator[] would on a non-const node).
  EXPECT_FALSE(c.has("missing"));
}

TEST(Config, WrongTypeNamesFileAndKey) {
  const auto c = Config::fromString("hand:\n  width_m: wide\n", "svc.yaml");
  const auto err = errorOf([&] { c.get<double>("hand.width_m", 0.1); });
  EXPECT_NE(err.find("svc.yaml"), std::string::npos) << err;
  EXPECT_NE(err.find("hand.width_m"), std::string::npos) << err;
  EXPECT_NE(err.find("wide"), std::string::npos) << err;
}

TEST(Config, OverridesReplaceAndCreateKeys) {
  auto c = Config::fromString("a:\n  b: 1\n");
  c.applyOverride("a.b=2.5");
  c.applyOverride("x.y.z=hello");
  EXPECT_DOUBLE_EQ(c.get<double>("a.b", 0), 2.5);
  EXPECT_EQ(c.get<std::string>("x.y.z", ""), "hello");
  EXPECT_NE(errorOf([&] { c.applyOverride("novalue"); }).find("key.path=value"), std::string::npos);
}

TEST(Config, UnknownKeysAreRejected) {
  const auto c = Config::fromString("hand:\n  widht_m: 0.1\n", "svc.yaml");
  const auto err = errorOf([&] { c.rejectUnknown({"hand.width_m", "seed"}); });
  EXPECT_NE(err.find("hand.widht_m"), std::string::npos) << err;
  EXPECT_EQ(errorOf([&] {
              Config::fromString("seed: 1\nhand: {width_m: 2}\n").rejectUnknown({"hand.width_m", "seed"});
            }),
            "");
}

TEST(Config, SyntaxErrorsAndMissingFiles) {
  EXPECT_NE(errorOf([] { Config::fromString("a: [1, 2\n", "bad.yaml"); }).find("bad.yaml"), std::string::npos);
  EXPECT_NE(errorOf([] { Config::fromFile("/nonexistent/x.yaml"); }).find("/nonexistent/x.yaml"), std::string::npos);
  EXPECT_NE(errorOf([] { Config::fromString("- 1\n- 2\n", "list.yaml"); }).find("map"), std::string::npos);
}

}  // namespace
