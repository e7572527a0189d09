#include <gtest/gtest.h>

#include <string>

#include "g4motion/algebra/version.hpp"

TEST(Version, IsSemantic) { EXPECT_EQ(std::string(g4motion::version()).size(), 5u); }
