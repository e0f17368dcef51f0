// The version every output names is the one the build declares.
#include "raildyn/core/version.hpp"

#include <gtest/gtest.h>

#include <string>

namespace raildyn {
namespace {

TEST(Version, IsTheProjectVersionOfTheBuild) { EXPECT_EQ(std::string(kVersion), RAILDYN_PROJECT_VERSION); }

}  // namespace
}  // namespace raildyn
