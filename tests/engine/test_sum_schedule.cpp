// When the pair pass sums a member's staples (src/engine/sum_schedule.hpp): on made-up
// pair spans, the order of the blocks and the sums, which staples wait for the barrier,
// and that each staple is summed once, after all its pairs are computed.
#include "sum_schedule.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace staples {
namespace {

// What one member did: its blocks and its sums in order ("c 0 4" computed pairs [0, 4),
// "s 2 5" summed staples [2, 5)), and the staples that waited.
struct Trace {
    std::vector<std::string> steps;
    std::vector<std::uint32_t> waited;
};

Trace run(const std::vector<std::uint32_t>& span, IndexRange own, IndexRange pairs, std::size_t block,
          std::size_t window = std::numeric_limits<std::size_t>::max()) {
    Trace t;
    std::vector<std::uint32_t> waiting(own.end - own.begin);
    std::size_t computed = pairs.begin;
    const std::size_t waits = sum_in_blocks(
        span.data(), own, pairs, block, window, waiting.data(),
        [&](IndexRange r) {
            EXPECT_EQ(r.begin, computed);
            computed = r.end;
            t.steps.push_back("c " + std::to_string(r.begin) + " " + std::to_string(r.end));
        },
        [&](std::size_t b, std::size_t e) {
            for (std::size_t k = b; k < e; ++k) {
                // Every pair of the staple is computed and among the last `window`, or it
                // has none.
                if (span[2 * k] > span[2 * k + 1]) continue;
                EXPECT_LT(span[2 * k + 1], computed) << "staple " << k;
                EXPECT_GE(span[2 * k], computed - std::min(computed - pairs.begin, window)) << "staple " << k;
            }
            t.steps.push_back("s " + std::to_string(b) + " " + std::to_string(e));
        });
    t.waited.assign(waiting.begin(), waiting.begin() + static_cast<std::ptrdiff_t>(waits));
    return t;
}

TEST(SumSchedule, StaplesAreSummedRightAfterTheBlockOfTheirLastPair) {
    // Six staples, two pairs each, in order: 0-1, 2-3, ..., 10-11; blocks of 4 pairs.
    std::vector<std::uint32_t> span;
    for (std::uint32_t k = 0; k < 6; ++k) span.insert(span.end(), {2 * k, 2 * k + 1});
    const Trace t = run(span, {0, 6}, {0, 12}, 4);
    EXPECT_EQ(t.steps, (std::vector<std::string>{"c 0 4", "s 0 2", "c 4 8", "s 2 4", "c 8 12", "s 4 6"}));
    EXPECT_TRUE(t.waited.empty());
}

TEST(SumSchedule, AStapleWithAPairFarAheadDoesNotHoldTheOthers) {
    // Staple 0 also has the last pair (a first-row staple with a pair found from the last
    // row, across the box's edge): it waits for the barrier, and the others are summed
    // block by block as before. Holding them behind it would sum everything at the end.
    std::vector<std::uint32_t> span;
    for (std::uint32_t k = 0; k < 6; ++k) span.insert(span.end(), {2 * k, 2 * k + 1});
    span[1] = 11;
    const Trace t = run(span, {0, 6}, {0, 12}, 4);
    EXPECT_EQ(t.steps, (std::vector<std::string>{"c 0 4", "s 1 2", "c 4 8", "s 2 4", "c 8 12", "s 4 6"}));
    EXPECT_EQ(t.waited, (std::vector<std::uint32_t>{0}));
}

TEST(SumSchedule, AStapleWhoseLastPairIsInTheNextBlockWaitsForIt) {
    // Staple 1's pairs run to pair 5, in the second block: it is not sent to the barrier,
    // and staple 2 (pairs 2-3, ready after the first block) is summed after it, in order.
    const std::vector<std::uint32_t> span = {0, 1, 1, 5, 2, 3, 6, 7};
    const Trace t = run(span, {0, 4}, {0, 8}, 4);
    EXPECT_EQ(t.steps, (std::vector<std::string>{"c 0 4", "s 0 1", "c 4 8", "s 1 4"}));
    EXPECT_TRUE(t.waited.empty());
}

TEST(SumSchedule, StaplesWithAnotherMembersPairsWaitAndStaplesWithoutPairsDoNot) {
    // The second of two members: pairs [8, 16), staples [4, 8). Staple 4 has pair 6 of the
    // first member, staple 6 has no pairs (lowest above highest).
    const std::vector<std::uint32_t> span = {0, 0, 0, 0, 0, 0, 0, 0, 6, 9, 8, 11, ~0u, 0, 12, 15};
    const Trace t = run(span, {4, 8}, {8, 16}, 4);
    EXPECT_EQ(t.steps, (std::vector<std::string>{"c 8 12", "s 5 7", "c 12 16", "s 7 8"}));
    EXPECT_EQ(t.waited, (std::vector<std::uint32_t>{4}));
}

TEST(SumSchedule, AMemberWithoutPairsSumsItsStaplesWithoutComputing) {
    const std::vector<std::uint32_t> span = {~0u, 0, ~0u, 0};
    const Trace t = run(span, {0, 2}, {0, 0}, 4);
    EXPECT_EQ(t.steps, (std::vector<std::string>{"s 0 2"}));
    EXPECT_TRUE(t.waited.empty());
}

TEST(SumSchedule, WithARingAStapleWhosePairsSpreadWiderThanTheRingWaits) {
    // A ring of 4 records, blocks of 2. Staple 1's pairs run from 1 to 5: once pair 5 is
    // computed the ring holds pairs 2-5 only, so it waits (its pairs are computed again)
    // and staple 2 (pairs 4-5) is summed without it. Every record kept, it is summed
    // with staple 2.
    const std::vector<std::uint32_t> span = {0, 3, 1, 5, 4, 5, 6, 7};
    const Trace ring = run(span, {0, 4}, {0, 8}, 2, 4);
    EXPECT_EQ(ring.steps, (std::vector<std::string>{"c 0 2", "c 2 4", "s 0 1", "c 4 6", "s 2 3", "c 6 8", "s 3 4"}));
    EXPECT_EQ(ring.waited, (std::vector<std::uint32_t>{1}));
    const Trace all = run(span, {0, 4}, {0, 8}, 2);
    EXPECT_EQ(all.steps, (std::vector<std::string>{"c 0 2", "c 2 4", "s 0 1", "c 4 6", "s 1 3", "c 6 8", "s 3 4"}));
    EXPECT_TRUE(all.waited.empty());
}

TEST(SumSchedule, WithARingAStapleWaitsWhenTheBlockBeforeItsLastPushesItsFirstOut) {
    // Ring of 8, blocks of 4: staple 1 (pairs 2-7) is not ready after the first block and
    // would be after the second, whose ring then holds pairs 0-7: it is summed there. Staple
    // 2 (pairs 3-11) would be ready only after the third, when the ring holds 4-11: it
    // waits at once rather than holding staple 3 (8-11) behind it.
    const std::vector<std::uint32_t> span = {0, 1, 2, 7, 3, 11, 8, 11};
    const Trace t = run(span, {0, 4}, {0, 12}, 4, 8);
    EXPECT_EQ(t.steps, (std::vector<std::string>{"c 0 4", "s 0 1", "c 4 8", "s 1 2", "c 8 12", "s 3 4"}));
    EXPECT_EQ(t.waited, (std::vector<std::uint32_t>{2}));
}

}  // namespace
}  // namespace staples
