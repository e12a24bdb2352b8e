#include "semiactive/io/toml_table.hpp"

#include <gtest/gtest.h>

#include <string>
#include <variant>
#include <vector>

namespace semiactive::io {
namespace {

/// A reader of the kind the laws have: a required key, keys with defaults, a key only tested for.
void read_settings(TomlTable& t) {
  (void)t.number_or("gain", 2.5);
  (void)t.integer_or("horizon", 40);
  if (t.has("mode")) (void)t.string_or("mode", "fast");
  (void)t.boolean_or("verbose", false);
  (void)t.string_or("name", "law");
  (void)t.number_or("gain", 2.5);  // asked twice: listed once
}

std::vector<std::string> keys_of(const TomlTable& t) {
  std::vector<std::string> keys;
  for (const TomlTable::AskedKey& k : t.asked()) keys.push_back(k.key);
  return keys;
}

TEST(TomlTable, AskedKeysAreTheReadersKeysWithTheirDefaults) {
  const toml::table empty;
  TomlTable t(empty, "settings.toml", "controllers.law");
  read_settings(t);
  ASSERT_EQ(keys_of(t), (std::vector<std::string>{"gain", "horizon", "mode", "verbose", "name"}));
  const auto& asked = t.asked();
  EXPECT_EQ(std::get<double>(asked[0].fallback), 2.5);
  EXPECT_EQ(std::get<std::int64_t>(asked[1].fallback), 40);
  EXPECT_TRUE(std::holds_alternative<std::monostate>(asked[2].fallback));  // only tested with has()
  EXPECT_EQ(std::get<bool>(asked[3].fallback), false);
  EXPECT_EQ(std::get<std::string>(asked[4].fallback), "law");

  // A table holding every key asked for is one the reader accepts (finish() finds no unknown key), and the
  // same keys are asked whatever the values; one more key is unknown.
  toml::table full{{"gain", 1.0}, {"horizon", 20}, {"mode", "slow"}, {"verbose", true}, {"name", "x"}};
  TomlTable given(full, "settings.toml", "controllers.law");
  read_settings(given);
  EXPECT_NO_THROW(given.finish());
  EXPECT_EQ(keys_of(given), keys_of(t));
  full.insert("extra", 1);
  TomlTable more(full, "settings.toml", "controllers.law");
  read_settings(more);
  EXPECT_THROW(more.finish(), std::invalid_argument);
}

TEST(TomlTable, AValueReadAsParsedIsReadAndAMissingOneIsNamed) {
  const toml::table document{{"seeds", toml::array{1, "two"}}, {"sub", toml::table{{"k", 1}}}};
  TomlTable t(document, "sweep.toml", "grid");
  EXPECT_TRUE(t.value("seeds").is_array());
  EXPECT_EQ(t.value("seeds").as_array()->size(), 2u);
  EXPECT_TRUE(t.value("sub").is_table());
  EXPECT_NO_THROW(t.finish());  // both keys were read, whatever their types
  try {
    (void)t.value("seed");
    ADD_FAILURE() << "a missing key was read";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "sweep.toml: grid.seed: missing key");
  }
}

}  // namespace
}  // namespace semiactive::io
