#include "tt/core/config.hpp"

#include <gtest/gtest.h>

#include <cstdint>

using tt::config::ConfigError;
using tt::config::Reader;

namespace {

// Returns the message of the ConfigError that `fn` throws, or "" if none.
template <typename Fn>
std::string errorOf(Fn&& fn) {
  try {
    fn();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Config, ReadsTypedValuesAndNestedMappings) {
  auto root = Reader::fromString(
      "link:\n  port: 5555\n  host: 127.0.0.1\n  timeout_s: 0.25\n  enabled: true\n"
      "  gains: [1.0, 2.5, -3]\n",
      "test.yaml");
  auto link = root.child("link");
  EXPECT_EQ(link.get<int>("port", 1, 65535), 5555);
  EXPECT_EQ(link.get<std::string>("host"), "127.0.0.1");
  EXPECT_DOUBLE_EQ(link.get<double>("timeout_s"), 0.25);
  EXPECT_TRUE(link.get<bool>("enabled"));
  EXPECT_EQ(link.getVector<double>("gains", 3), (std::vector<double>{1.0, 2.5, -3.0}));
  EXPECT_EQ(link.getOr<int>("missing", 7), 7);
  EXPECT_NO_THROW(root.finish());
}

TEST(Config, ErrorNamesFileKeyAndValue) {
  auto root = Reader::fromString("link:\n  port: 99999\n", "config/link.yaml");
  const auto msg = errorOf([&] { (void)root.child("link").get<int>("port", 1, 65535); });
  EXPECT_NE(msg.find("config/link.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("link.port"), std::string::npos) << msg;
  EXPECT_NE(msg.find("99999"), std::string::npos) << msg;
  EXPECT_NE(msg.find("out of range"), std::string::npos) << msg;
}

TEST(Config, WrongTypeMissingKeyAndNonFiniteAreErrors) {
  auto root = Reader::fromString("a: hello\nb: .nan\nc: 1.5\nd: [1, 2]\n", "t.yaml");
  EXPECT_NE(errorOf([&] { (void)root.get<double>("a"); }).find("expected a number"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { (void)root.get<double>("b"); }).find("finite"), std::string::npos);
  EXPECT_NE(errorOf([&] { (void)root.get<int>("c"); }).find("expected an integer"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { (void)root.get<int>("zz"); }).find("missing required key 'zz'"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { (void)root.getVector<double>("d", 3); }).find("expected 3 values"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { (void)root.getVector<std::uint64_t>("a"); }).find("expected a list"),
            std::string::npos);
}

TEST(Config, UnknownKeyIsAnErrorAtAnyDepth) {
  auto root = Reader::fromString("link:\n  port: 1\n  prot: 2\nother: 3\n", "t.yaml");
  (void)root.child("link").get<int>("port");
  (void)root.get<int>("other");
  const auto msg = errorOf([&] { root.finish(); });
  EXPECT_NE(msg.find("unknown key 'link.prot'"), std::string::npos) << msg;

  auto top = Reader::fromString("porte: 1\n", "t.yaml");
  (void)top.getOr<int>("port", 5);
  EXPECT_NE(errorOf([&] { top.finish(); }).find("unknown key 'porte'"), std::string::npos);
}

TEST(Config, ListsOfMappingsHaveIndexedPaths) {
  auto root = Reader::fromString("joints:\n  - {min: -1, max: 1}\n  - {min: 2, mx: 1}\n", "r.yaml");
  auto joints = root.list("joints");
  ASSERT_EQ(joints.size(), 2U);
  EXPECT_DOUBLE_EQ(joints[0].get<double>("max"), 1.0);
  const auto msg = errorOf([&] { (void)joints[1].get<double>("max"); });
  EXPECT_NE(msg.find("joints[1].max"), std::string::npos) << msg;
  (void)joints[0].get<double>("min");
  (void)joints[1].get<double>("min");
  EXPECT_NE(errorOf([&] { root.finish(); }).find("joints[1].mx"), std::string::npos);
}

TEST(Config, EnumsAndCustomFailures) {
  auto root = Reader::fromString("mode: fast\nlo: 3\nhi: 1\n", "t.yaml");
  EXPECT_NE(errorOf([&] {
              (void)root.getEnum("mode", {"slow", "realtime"});
            }).find("expected one of: slow, realtime"),
            std::string::npos);
  const auto msg = errorOf([&] { root.fail("lo", "must be below hi"); });
  EXPECT_NE(msg.find("'lo' = '3': must be below hi"), std::string::npos) << msg;
}

TEST(Config, BadYamlAndMissingFileAreClearErrors) {
  EXPECT_NE(errorOf([] {
              (void)Reader::fromString("a: [1, 2\n", "bad.yaml");
            }).find("bad.yaml: invalid YAML"),
            std::string::npos);
  EXPECT_NE(errorOf([] { (void)Reader::loadFile("/nonexistent/x.yaml"); }).find("cannot open"),
            std::string::npos);
  EXPECT_NE(errorOf([] { (void)Reader::fromString("- 1\n- 2\n", "seq.yaml"); }).find("top level"),
            std::string::npos);
}
