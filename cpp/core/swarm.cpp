#include "swarm.hpp"

#include <algorithm>

namespace dragonfly {

void NeighbourGrid::build(const std::vector<Vec3>& positions, double cell) {
    cell_ = cell;
    positions_ = &positions;
    entries_.clear();
    for (int i = 0; i < static_cast<int>(positions.size()); ++i) {
        const Vec3& p = positions[i];
        entries_.emplace_back(key(coordinate(p.x), coordinate(p.y), coordinate(p.z)), i);
    }
    std::sort(entries_.begin(), entries_.end());
    std::size_t size = 16;
    while (size < 2 * entries_.size()) size *= 2;
    table_.assign(size, Slot{});
    mask_ = size - 1;
    for (std::size_t e = 0; e < entries_.size();) {  // a run per column (x, y): the key without its z
        const std::uint64_t k = entries_[e].first >> kAxisBits;
        std::size_t end = e + 1;
        while (end < entries_.size() && (entries_[end].first >> kAxisBits) == k) ++end;
        std::size_t s = hash(k) & mask_;
        while (table_[s].key != kEmpty) s = (s + 1) & mask_;
        table_[s] = Slot{k, Run{static_cast<std::uint32_t>(e), static_cast<std::uint32_t>(end)}};
        e = end;
    }
}

}  // namespace dragonfly
