#include "services/common/checkpoint_chunks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace btrl::dds {
namespace {

TEST(CheckpointChunksTest, PiecesInAnyOrderWithRepeatsGiveTheCheckpointBack) {
  std::string state(1000, 's'), rows;
  for (int i = 0; i < 5000; ++i) rows += static_cast<char>('a' + i % 26);
  const std::string all = state + rows;
  auto ranges = ChunkRanges(all.size(), 512);
  ASSERT_EQ(ranges.size(), 12u);
  EXPECT_EQ(ranges.back().second, all.size());
  std::vector<uint32_t> order;
  for (uint32_t k = 0; k < ranges.size(); ++k) order.insert(order.end(), {k, k});
  std::shuffle(order.begin(), order.end(), std::mt19937(7));
  ChunkMeta meta{static_cast<uint32_t>(ranges.size()), state.size(), 10, 60};
  ChunkAssembly a;
  for (uint32_t k : order) {
    const auto [b, e] = ranges[k];
    ASSERT_TRUE(a.Add(k, meta, std::string_view(all).substr(b, e - b)));
  }
  ASSERT_TRUE(a.complete());
  EXPECT_EQ(a.meta(), meta);
  std::string s, r;
  ASSERT_TRUE(a.Take(&s, &r));
  EXPECT_EQ(s, state);
  EXPECT_EQ(r, rows);
  EXPECT_FALSE(a.complete()) << "taken";
}

TEST(CheckpointChunksTest, ContradictingOrOutOfRangePiecesAreRefused) {
  ChunkAssembly a;
  ChunkMeta meta{2, 3, 0, 0};
  ASSERT_TRUE(a.Add(0, meta, "abc"));
  ChunkMeta other = meta;
  other.state_bytes = 4;
  EXPECT_FALSE(a.Add(1, other, "d"));
  EXPECT_FALSE(a.Add(2, meta, "d"));
  EXPECT_FALSE(a.complete());
  ASSERT_TRUE(a.Add(1, meta, ""));  // an empty last piece still counts
  ASSERT_TRUE(a.complete());
  std::string s, r;
  ASSERT_TRUE(a.Take(&s, &r));
  EXPECT_EQ(s, "abc");
  EXPECT_EQ(r, "");
}

TEST(CheckpointChunksTest, PiecesShorterThanTheStateAreABrokenCheckpoint) {
  ChunkAssembly a;
  ASSERT_TRUE(a.Add(0, {1, 10, 0, 0}, "short"));
  std::string s, r;
  EXPECT_FALSE(a.Take(&s, &r));
}

TEST(CheckpointChunksTest, AnEmptyCheckpointIsOneEmptyPiece) {
  auto ranges = ChunkRanges(0, 512);
  ASSERT_EQ(ranges.size(), 1u);
  EXPECT_EQ(ranges[0], std::make_pair(size_t{0}, size_t{0}));
}

}  // namespace
}  // namespace btrl::dds
