// ctest-labels: unit
// GlHandle, the one owner of a GL object name, with a deleter that records instead of calling
// GL: a name is deleted exactly once, by whichever handle holds it last; 0 is never deleted.
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "vvrt/engine/gl/gl_handle.h"

namespace vvrt::gl {
namespace {

std::vector<unsigned int> deleted;
void recordDelete(unsigned int name) { deleted.push_back(name); }
using TestHandle = GlHandle<recordDelete>;

class GlHandleTest : public testing::Test {
 protected:
  void SetUp() override { deleted.clear(); }
};

TEST_F(GlHandleTest, DeletesItsNameOnceWhenItGoes) {
  {
    TestHandle h(7);
    EXPECT_EQ(h.get(), 7u);
  }
  EXPECT_EQ(deleted, std::vector<unsigned int>{7});
}

TEST_F(GlHandleTest, NameZeroIsNoneAndNeverDeleted) {
  {
    TestHandle h;
    EXPECT_FALSE(h);
  }
  {
    TestHandle h(0);
    EXPECT_FALSE(h);
  }
  EXPECT_TRUE(deleted.empty());
}

TEST_F(GlHandleTest, MovingHandsTheNameOverWithoutDeletingIt) {
  TestHandle a(3);
  TestHandle b(std::move(a));
  EXPECT_EQ(b.get(), 3u);
  EXPECT_FALSE(a);  // NOLINT(bugprone-use-after-move): a moved-from handle holds none
  EXPECT_TRUE(deleted.empty());
}

TEST_F(GlHandleTest, MoveAssignmentDeletesTheOldNameAndTakesTheNew) {
  TestHandle a(3), b(5);
  b = std::move(a);
  EXPECT_EQ(b.get(), 3u);
  EXPECT_EQ(deleted, std::vector<unsigned int>{5});
}

TEST_F(GlHandleTest, ResetDeletesAndTakesAnother) {
  TestHandle h(4);
  h.reset(9);
  EXPECT_EQ(h.get(), 9u);
  h.reset();
  EXPECT_FALSE(h);
  EXPECT_EQ(deleted, (std::vector<unsigned int>{4, 9}));
}

}  // namespace
}  // namespace vvrt::gl
