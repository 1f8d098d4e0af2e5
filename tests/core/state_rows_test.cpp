// StateRows: the simulation log's contiguous rows of equal width.
#include "core/state_rows.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace softik::core {
namespace {

TEST(StateRows, StoresRowsOfOneWidthInOrder) {
  StateRows rows;
  EXPECT_TRUE(rows.empty());
  rows.reserve(3);
  rows.push_back(Eigen::Vector3d(1, 2, 3));
  rows.push_back(Eigen::Vector3d(4, 5, 6));
  Eigen::VectorXd third(3);
  third << 7, 8, 9;
  rows.push_back(third);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows.width(), 3);
  EXPECT_EQ(rows[1][2], 6.0);
  EXPECT_EQ(rows.front()[0], 1.0);
  EXPECT_EQ(rows.back()[1], 8.0);
  EXPECT_EQ((rows.back() - third).norm(), 0.0);
  std::vector<double> firsts;
  for (const auto& r : rows) firsts.push_back(r[0]);
  EXPECT_EQ(firsts, (std::vector<double>{1, 4, 7}));
  EXPECT_EQ(rows.end() - rows.begin(), 3);
  EXPECT_THROW(rows.push_back(Eigen::Vector2d(1, 2)), std::logic_error);
}

TEST(StateRows, WidthZeroStillCountsRows) {
  StateRows rows(0);
  rows.push_back(Eigen::VectorXd());
  rows.push_back(Eigen::VectorXd());
  EXPECT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].size(), 0);
  const StateRows list = {Eigen::VectorXd(), Eigen::VectorXd()};
  EXPECT_EQ(list.size(), 2u);
  EXPECT_EQ(list.width(), 0);
}

TEST(StateRows, AppendingOneOfItsOwnRowsCopiesItFirst) {
  StateRows rows;
  rows.push_back(Eigen::Vector2d(1, 2));
  for (int k = 0; k < 100; ++k) rows.push_back(rows[0]);  // grows, moving the storage
  ASSERT_EQ(rows.size(), 101u);
  for (const auto& r : rows) EXPECT_EQ(r, Eigen::Vector2d(1, 2));
}

}  // namespace
}  // namespace softik::core
