// Name tables (core/names.hpp): string <-> enum in one place per enum, the
// "valid: ..." list in the table's order, a "did you mean" for misspellings.
#include <gtest/gtest.h>

#include <string>

#include "raildyn/core/names.hpp"

namespace raildyn {

enum class Colour { red, green, blue };

template <>
struct EnumNames<Colour> {
  static constexpr std::array<NamedValue<Colour>, 4> table{
      {{Colour::red, "red"}, {Colour::green, "green"}, {Colour::green, "verde"}, {Colour::blue, "blue"}}};
};

namespace {

TEST(Names, NameOfGivesTheFirstNameOfAValue) {
  EXPECT_EQ(name_of(Colour::red), "red");
  EXPECT_EQ(name_of(Colour::green), "green");  // not the alias "verde"
  EXPECT_EQ(name_of(Colour::blue), "blue");
  EXPECT_THROW(name_of(static_cast<Colour>(7)), std::logic_error);
}

TEST(Names, ParseAcceptsEveryNameIncludingAliases) {
  EXPECT_EQ(parse_name<Colour>("red", "colour"), Colour::red);
  EXPECT_EQ(parse_name<Colour>("verde", "colour"), Colour::green);
  EXPECT_EQ(find_name<Colour>("blue"), Colour::blue);
  EXPECT_FALSE(find_name<Colour>("Blue").has_value());  // exact, case-sensitive
}

TEST(Names, ListsTheNamesInTheTablesOrder) {
  EXPECT_EQ(enum_names<Colour>(), (std::vector<std::string>{"red", "green", "verde", "blue"}));
  EXPECT_EQ(enum_name_list<Colour>(), "red, green, verde, blue");
}

TEST(Names, UnknownNameIsAnInputErrorListingTheValidNames) {
  try {
    parse_name<Colour>("purple", "colour");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "unknown colour 'purple' (valid: red, green, verde, blue)");
  }
}

TEST(Names, CloseMisspellingGetsADidYouMean) {
  try {
    parse_name<Colour>("gren", "colour");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "unknown colour 'gren' (valid: red, green, verde, blue; did you mean 'green'?)");
  }
  // No suggestion for a word that is not close to any name, nor for one
  // that would need as many edits as it has letters.
  EXPECT_FALSE(closest_name("xy", {"red", "blue"}).has_value());
  EXPECT_EQ(closest_name("bleu", {"red", "blue"}), "blue");
}

TEST(Names, EditDistance) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("timoshenco", "timoshenko"), 1u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
}

}  // namespace
}  // namespace raildyn
