#include "hexembed/core/errors.hpp"
#include "hexembed/core/types.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

using namespace hexembed;

TEST(Types, DimNamesAndEntityRefs) {
  EXPECT_STREQ(dim_name(Dim::Vertex), "vertex");
  EXPECT_STREQ(dim_name(Dim::Curve), "curve");
  EXPECT_STREQ(dim_name(Dim::Surface), "surface");
  EXPECT_STREQ(dim_name(Dim::Volume), "volume");
  EXPECT_STREQ(dim_name(Dim::None), "none");
  EXPECT_FALSE(EntityRef{}.valid());
  EXPECT_TRUE((EntityRef{Dim::Curve, 3}.valid()));
  EXPECT_EQ((EntityRef{Dim::Curve, 3}), (EntityRef{Dim::Curve, 3}));
  EXPECT_NE((EntityRef{Dim::Curve, 3}), (EntityRef{Dim::Surface, 3}));
}

TEST(Errors, DeriveFromTheStandardOnes) {
  EXPECT_THROW(throw InvalidInput("x"), std::invalid_argument);
  EXPECT_THROW(throw IOError("x"), std::runtime_error);
  EXPECT_THROW(throw TopologyError("x"), std::runtime_error);
  EXPECT_THROW(throw ResourceError("x"), std::runtime_error);
}
