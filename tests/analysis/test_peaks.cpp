// Local maxima by prominence (analysis/peaks.hpp) and the parabolic vertex
// used to place a peak between grid points.
#include <gtest/gtest.h>

#include "raildyn/core/error.hpp"

#include <cmath>
#include <vector>

#include "raildyn/analysis/peaks.hpp"

namespace raildyn::analysis {
namespace {

TEST(FindPeaks, ProminenceIsTheDropToTheHigherOfTheTwoSaddles) {
  //                       0  1  2  3  4  5  6  7  8
  const std::vector<double> y{0, 5, 1, 3, 2, 9, 4, 6, 0};
  const auto p = find_peaks(y, 0.0);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0].index, 1u);
  EXPECT_DOUBLE_EQ(p[0].prominence, 5 - 1);  // left: the curve end (0); right: lowest before 9 is 1
  EXPECT_EQ(p[1].index, 3u);
  EXPECT_DOUBLE_EQ(p[1].prominence, 3 - 2);  // left saddle 1 (up to 5), right saddle 2 (up to 9)
  EXPECT_EQ(p[2].index, 5u);
  EXPECT_DOUBLE_EQ(p[2].prominence, 9 - 0);  // the highest: no higher sample, both curve ends at 0
  EXPECT_EQ(p[3].index, 7u);
  EXPECT_DOUBLE_EQ(p[3].prominence, 6 - 4);
  EXPECT_DOUBLE_EQ(p[2].value, 9.0);
  const auto big = find_peaks(y, 3.0);
  ASSERT_EQ(big.size(), 2u);
  EXPECT_EQ(big[0].index, 1u);
  EXPECT_EQ(big[1].index, 5u);
}

TEST(FindPeaks, EndsAreNeverPeaksAndFlatTopsCountOnce) {
  EXPECT_TRUE(find_peaks(std::vector<double>{3, 2, 1, 2, 4}, 0).empty());
  EXPECT_TRUE(find_peaks(std::vector<double>{1, 2, 3}, 0).empty());
  EXPECT_TRUE(find_peaks(std::vector<double>{}, 0).empty());
  EXPECT_TRUE(find_peaks(std::vector<double>{1, 2, 2, 2}, 0).empty());  // rising into the end
  const auto p = find_peaks(std::vector<double>{0, 1, 4, 4, 4, 1, 0}, 0);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].index, 3u);
  EXPECT_DOUBLE_EQ(p[0].prominence, 4.0);
}

TEST(FindPeaks, RejectsNanAndNegativeProminence) {
  EXPECT_THROW(find_peaks(std::vector<double>{0, std::nan(""), 0}, 0), raildyn::InputError);
  EXPECT_THROW(find_peaks(std::vector<double>{0, 1, 0}, -1), raildyn::InputError);
}

TEST(ParabolaVertex, IsExactForAParabolaOnAnUnevenGrid) {
  auto y = [](double x) { return 7 - 3 * (x - 1.37) * (x - 1.37); };
  const Vertex v = parabola_vertex(1.0, y(1.0), 1.25, y(1.25), 2.0, y(2.0));
  EXPECT_NEAR(v.x, 1.37, 1e-12);
  EXPECT_NEAR(v.y, 7.0, 1e-12);
  const Vertex flat = parabola_vertex(0, 1, 1, 2, 2, 3);  // collinear
  EXPECT_EQ(flat.x, 1.0);
  EXPECT_EQ(flat.y, 2.0);
}

}  // namespace
}  // namespace raildyn::analysis
