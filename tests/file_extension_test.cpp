// Tests of lowerExtension (file_extension.hpp): case folding, the last extension only, and names
// without one.
#include "ssch/file_extension.hpp"

#include <gtest/gtest.h>

namespace ssch {
namespace {

TEST(FileExtension, IsTheLastExtensionInLowerCase) {
  EXPECT_EQ(lowerExtension("ARM.STL"), ".stl");
  EXPECT_EQ(lowerExtension("robots/arm.Urdf"), ".urdf");
  EXPECT_EQ(lowerExtension("arm.urdf.XACRO"), ".xacro");
  EXPECT_EQ(lowerExtension("a.tar.GZ"), ".gz");
}

TEST(FileExtension, IsEmptyWithoutOne) {
  EXPECT_EQ(lowerExtension("Makefile"), "");
  EXPECT_EQ(lowerExtension(".bashrc"), "");
  EXPECT_EQ(lowerExtension("mesh.d/part"), "");
}

}  // namespace
}  // namespace ssch
