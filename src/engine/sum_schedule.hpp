#pragma once
/// \file sum_schedule.hpp
/// When a member of the team sums its staples' pair records (ForceField's pair pass):
/// the member computes its pairs in blocks, and after each block it sums every staple
/// whose pairs all lie in its pairs computed so far, while their records are still in the
/// cache. A staple's pairs lie within about two rows of cells of the list, so most
/// staples are ready just after their own block. The others wait for the team's barrier:
/// staples with pairs of another member, and staples with pairs far ahead (the first row
/// of cells has pairs found from the last row, across the box's edge). Were such a staple
/// to hold the staples behind it, all of them would be summed after the last block, with
/// their records long out of the cache. In a large list the records live in a ring of a
/// few blocks (ForceField's pair pass), which never leaves the cache either: a staple
/// whose pairs spread over more than the ring waits too, and has its pairs computed again.

#include "team.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace staples {

/// Runs `compute(IndexRange)` over the member's pairs `pairs` in blocks of `block` and
/// `sum(begin, end)` over its staples `own` in order as they become ready; `span` holds
/// each staple's lowest and highest pair (2 k, 2 k + 1; a staple without pairs has the
/// lowest above the highest). With a `window`, only the records of the last `window`
/// pairs computed are kept (a ring of records): a staple is ready when its pairs all
/// lie among them. The staples that are never ready go to `waiting`, in order; returns
/// how many.
template <class Compute, class Sum>
std::size_t sum_in_blocks(const std::uint32_t* span, IndexRange own, IndexRange pairs, std::size_t block,
                          std::size_t window, std::uint32_t* waiting, Compute&& compute, Sum&& sum) {
    std::size_t waits = 0, k = own.begin;
    // The pairs whose records are kept once the pairs before `to` are computed.
    auto kept_from = [&](std::size_t to) { return to - std::min(to - pairs.begin, window); };
    for (std::size_t at = pairs.begin; at < pairs.end || k < own.end;) {
        const std::size_t to = std::min(at + block, pairs.end);
        if (at < to) compute(IndexRange{at, to});
        at = to;
        // Staple q's pairs are all computed and kept (or it has none).
        const std::size_t from = kept_from(to);
        auto done = [&](std::size_t q) {
            return span[2 * q] > span[2 * q + 1] || (span[2 * q] >= from && span[2 * q + 1] < to);
        };
        while (k < own.end) {
            std::size_t ready = k;
            while (ready < own.end && done(ready)) ++ready;
            if (ready > k) sum(k, ready);
            k = ready;
            if (k == own.end) break;
            // Its pairs come with the next block; or it waits.
            const std::size_t next = std::min(to + block, pairs.end);
            if (span[2 * k] >= kept_from(next) && span[2 * k + 1] < next) break;
            waiting[waits++] = static_cast<std::uint32_t>(k++);
        }
    }
    return waits;
}

}  // namespace staples
