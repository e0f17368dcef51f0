// The stored BEM solutions of the built-in rail sections
// (analysis/section_bem_table.hpp) against a fresh solve: every tabled band of
// UIC60 and UIC54 equal to 1e-12 (the same code on the same mesh; the last
// bits may differ between libm builds), and no stored solution off the table.
// With RAILDYN_WRITE_SECTION_BEM_TABLE=1 the table file is first rewritten.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "raildyn/analysis/octave.hpp"
#include "raildyn/analysis/section_bem_table.hpp"

namespace raildyn::analysis {
namespace {

TEST(SectionBemTable, StoredSolutionsOfTheBuiltInSectionsEqualTheComputedOnes) {
  if (std::getenv("RAILDYN_WRITE_SECTION_BEM_TABLE")) {
    std::ofstream(std::string(RAILDYN_SOURCE_DIR) + "/src/raildyn/analysis/section_bem_table_data.cpp")
        << section_bem_table_source();
    GTEST_SKIP() << "table rewritten: rebuild and run again";
  }
  for (const char* name : {"UIC60", "UIC54"}) {
    const SectionPolygon s = builtin_rail_section(name);
    for (int k = detail::kStoredFirstBand; k <= detail::kStoredLastBand; ++k) {
      const double f = third_octave_band(k).centre;
      const auto stored = stored_section_vertical_translation(s, f);
      ASSERT_TRUE(stored.has_value()) << name << " " << f;
      const SectionRadiation solved = solve_section_translation(s, f, {0, 1});
      ASSERT_EQ(stored->pressure.size(), solved.pressure.size()) << name << " " << f;
      double scale = 0;
      for (const auto& p : solved.pressure) scale = std::max(scale, std::abs(p));
      for (std::size_t j = 0; j < solved.pressure.size(); ++j)
        EXPECT_LE(std::abs(stored->pressure[j] - solved.pressure[j]), 1e-12 * scale) << name << " " << f << " " << j;
      EXPECT_NEAR(stored->translation_efficiency / solved.translation_efficiency, 1, 1e-12) << name << " " << f;
      EXPECT_EQ(stored->length, solved.length);
      const SectionPoint at{0.033, 0.09};
      EXPECT_NEAR(std::abs(section_field_pressure(s, *stored, at)) / std::abs(section_field_pressure(s, solved, at)), 1,
                  1e-12);
    }
  }
}

TEST(SectionBemTable, NoStoredSolutionOffTheTable) {
  const SectionPolygon uic60 = builtin_rail_section("UIC60");
  EXPECT_FALSE(stored_section_vertical_translation(uic60, 1001.0));                         // not a band centre
  EXPECT_FALSE(stored_section_vertical_translation(uic60, third_octave_band(8).centre));    // 6.3 kHz
  EXPECT_FALSE(stored_section_vertical_translation(uic60, third_octave_band(-21).centre));  // 8 Hz
  EXPECT_FALSE(stored_section_vertical_translation(uic60, 1000.0, Air{1.2, 340.0}));        // other air
  SectionPolygon other = uic60;
  other.vertices[0].y += 1e-4;
  EXPECT_FALSE(stored_section_vertical_translation(other, 1000.0));
  // Off the table the solver answers.
  const SectionRadiation r = section_vertical_translation(other, 1000.0);
  EXPECT_NEAR(r.translation_efficiency, solve_section_translation(other, 1000.0, {0, 1}).translation_efficiency, 0);
}

}  // namespace
}  // namespace raildyn::analysis
