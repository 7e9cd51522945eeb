#include "retractbench/common/names.h"

#include <gtest/gtest.h>

#include "retractbench/common/error.h"
#include "retractbench/common/json_file.h"
#include "retractbench/common/yaml_map.h"

namespace rb {
namespace {

TEST(Names, AcceptsTheRegisteredKinds) {
  for (const char* n : {"xpbd", "simbody", "ppo", "gail", "phantom-v1", "xpbd-ppo-seed1", "a_b", "0"}) {
    EXPECT_TRUE(IsValidName(n)) << n;
    EXPECT_EQ(CheckName(n, "here"), n);
  }
}

TEST(Names, RefusesPathsQuotesAndControlCharacters) {
  for (const char* n : {"", "..", "../x", "a/b", "-a", "_a", "Bullet", "a b", "a\"b", "a'b", "a`b",
                        "a;b", "a\nb", "a.b", "\xc3\xa9"}) {
    EXPECT_FALSE(IsValidName(n)) << n;
  }
  EXPECT_FALSE(IsValidName(std::string(kMaxNameLength + 1, 'a')));
  EXPECT_TRUE(IsValidName(std::string(kMaxNameLength, 'a')));
  try {
    CheckName("a\nb", "f.json: key 'backend'");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "f.json: key 'backend': expected a name of 1-64 characters a-z, 0-9, '_' or "
                           "'-' (starting with a letter or digit), got \"a\\x0ab\"");
  }
}

TEST(StrictJson, RefusesDuplicateKeysAtAnyDepth) {
  EXPECT_NO_THROW(ParseJsonStrict(R"({"a": 1, "b": {"a": 2}, "c": [{"a": 1}, {"a": 2}]})", "s"));
  EXPECT_THROW(ParseJsonStrict(R"({"a": 1, "a": 2})", "s"), Error);
  EXPECT_THROW(ParseJsonStrict(R"({"b": {"x": 1, "x": 1}})", "s"), Error);
  EXPECT_THROW(ParseJsonStrict(R"([{"x": 1}, {"y": 1, "y": 2}])", "s"), Error);
  try {
    ParseJsonStrict(R"({"backend": "xpbd", "backend": "../x"})", "m.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "m.json: key 'backend' appears twice in one object (expected each key once)");
  }
  EXPECT_THROW(ParseJsonStrict("{\"a\": 1", "s"), Error);
}

TEST(StrictYaml, RefusesDuplicateKeysAtAnyDepth) {
  EXPECT_NO_THROW(YamlMap::Parse("a: 1\nb:\n  a: 2\n", "s"));
  try {
    YamlMap::Parse("a: 1\nb: 2\na: 3\n", "f.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "f.yaml:3: key 'a' given twice in one mapping (first on line 1)");
  }
  EXPECT_THROW(YamlMap::Parse("b:\n  x: 1\n  x: 2\n", "s"), Error);
  EXPECT_THROW(YamlMap::Parse("l:\n  - {x: 1, x: 2}\n", "s"), Error);
}

TEST(StrictYaml, BoundsAliasExpansion) {
  // Each level doubles the tree through aliases: 2^30 nodes from a few lines.
  std::string text = "a0: &a0 [1, 1]\n";
  for (int i = 1; i <= 30; ++i) {
    const std::string n = std::to_string(i), p = std::to_string(i - 1);
    text += "a";
    text += n;
    text += ": &a";
    text += n;
    text += " [*a";
    text += p;
    text += ", *a";
    text += p;
    text += "]\n";
  }
  EXPECT_THROW(YamlMap::Parse(text, "s"), Error);
}

}  // namespace
}  // namespace rb
