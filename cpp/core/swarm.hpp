// Neighbour search for many dragonflies (docs/steering.md, "Many
// dragonflies"; the paper's section 6): a uniform grid of cells one avoidance
// radius wide, rebuilt from a snapshot of positions between blocks of steps.
// A query looks at the 27 cells around a point (fewer when its radius is
// smaller than a cell), so a swarm costs O(N log N) per rebuild instead of
// N^2 pairs every step. The occupied cells are a cell list: the points
// sorted by (cell, index), and an open-addressing table from a column of
// cells (one x and y) to its run of points, so a query finds each of its
// nine columns in one probe or two rather than by a binary search (83 ns per
// dragonfly-step at 1,000 dragonflies, 134 at 10,000, went to the searches).
// Neighbours are visited in the same order as before: cell by cell (x, y,
// z), each cell's points by index.
#pragma once

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "math.hpp"

namespace dragonfly {

class NeighbourGrid {
public:
    // cell > 0; the grid keeps its storage between builds (no allocation
    // once it has seen the swarm's size).
    void build(const std::vector<Vec3>& positions, double cell);

    // fn(index) for every point within `radius` (<= cell) of `at`, `at`'s own
    // index included if it is one of the points.
    template <typename Fn>
    void for_each_near(const Vec3& at, double radius, Fn&& fn) const {
        if (entries_.empty()) return;
        // The cells the sphere reaches of the 27 round the point's (all three
        // a side when the radius is the cell, fewer for a smaller one), in
        // the order x, y, z, each cell's points by index. A column of cells
        // (one x and y) is one look-up: its cells are one run of the sorted
        // points, z in the low bits of the key, so a query costs nine
        // look-ups and short scans instead of 27 look-ups.
        const double r2 = radius * radius, reach = radius * (1.0 + 1e-9);
        long lo[3], hi[3];
        for (int a = 0; a < 3; ++a) {
            const long c = coordinate(at[a]);
            lo[a] = std::max(c - 1, coordinate(at[a] - reach));
            hi[a] = std::min(c + 1, coordinate(at[a] + reach));
        }
        for (long x = lo[0]; x <= hi[0]; ++x)
            for (long y = lo[1]; y <= hi[1]; ++y) {
                const Run column = find(key(x, y, 0) >> kAxisBits);
                if (column.begin == column.end) continue;
                for (long z = lo[2]; z <= hi[2]; ++z) {
                    const std::uint64_t cell = key(x, y, z);
                    for (std::uint32_t e = column.begin; e < column.end; ++e) {
                        if (entries_[e].first != cell) continue;
                        const int i = entries_[e].second;
                        const Vec3 d = (*positions_)[i] - at;
                        if (glm::dot(d, d) < r2) fn(i);
                    }
                }
            }
    }

private:
    // The cell of a coordinate; clamped before the cast (a coordinate of
    // 1e19 or NaN would overflow it), the key keeps 21 bits of it anyway.
    long coordinate(double x) const {
        const double c = std::floor(x / cell_);
        constexpr double kLimit = 1073741824.0;  // 2^30 cells
        return c >= -kLimit && c <= kLimit ? static_cast<long>(c) : (c > 0.0 ? 1073741824L : -1073741824L);
    }
    static constexpr int kAxisBits = 21;  // per axis: cells of 0.5 m cover +-500 km
    static std::uint64_t key(long x, long y, long z) {
        const std::uint64_t m = (1u << kAxisBits) - 1;
        return ((static_cast<std::uint64_t>(x) & m) << (2 * kAxisBits)) |
               ((static_cast<std::uint64_t>(y) & m) << kAxisBits) | (static_cast<std::uint64_t>(z) & m);
    }
    // The points of one column of cells: entries_[begin, end).
    struct Run {
        std::uint32_t begin = 0, end = 0;
    };
    struct Slot {
        std::uint64_t key = kEmpty;
        Run run;
    };
    static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // no cell key has all 64 bits set
    // splitmix64's finaliser: every bit of the key reaches the low bits the
    // table uses. (A product's bits 20 and up, as before, never saw x, the top
    // of the key: a swarm spread along x filled long probe chains, and a
    // thousand dragonflies' look-ups took a tenth of their step.)
    static std::size_t hash(std::uint64_t k) {
        k = (k ^ (k >> 30)) * 0xBF58476D1CE4E5B9ull;
        k = (k ^ (k >> 27)) * 0x94D049BB133111EBull;
        return static_cast<std::size_t>(k ^ (k >> 31));
    }
    Run find(std::uint64_t k) const {
        for (std::size_t s = hash(k) & mask_;; s = (s + 1) & mask_) {
            const Slot& slot = table_[s];
            if (slot.key == k) return slot.run;
            if (slot.key == kEmpty) return {};
        }
    }

    double cell_ = 1.0;
    const std::vector<Vec3>* positions_ = nullptr;
    std::vector<std::pair<std::uint64_t, int>> entries_;
    std::vector<Slot> table_;  // a power of two, at most half full
    std::size_t mask_ = 0;
};

}  // namespace dragonfly
