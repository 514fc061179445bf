#pragma once
// Gmsh node and element tags: positive integers, unique, possibly sparse. A dense table while the tags stay
// within a few times their count (the usual 1..n), a hash map once one is far beyond.
#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace ugvr::io {

class TagMap {
public:
    // Records tag -> index; false when the tag was already recorded.
    bool insert(std::uint64_t tag, std::int64_t index) {
        if (map_.empty() && (tag < dense_.size() || tag < denseLimit())) {
            if (tag >= dense_.size()) dense_.resize(std::max<std::size_t>(tag + 1, dense_.size() * 2), kNone);
            if (dense_[tag] != kNone) return false;
            dense_[tag] = index;
            ++count_;
            return true;
        }
        if (map_.empty() && count_ > 0) toMap();
        const bool inserted = map_.emplace(tag, index).second;
        count_ += inserted;
        return inserted;
    }
    // The index of a tag, or kNone.
    [[nodiscard]] std::int64_t find(std::uint64_t tag) const {
        if (map_.empty()) return tag < dense_.size() ? dense_[tag] : kNone;
        const auto it = map_.find(tag);
        return it == map_.end() ? kNone : it->second;
    }
    static constexpr std::int64_t kNone = INT64_MIN;
    // Sizes the table for tags up to maxTag at once when `expected` tags make it dense (a header's largest tag
    // and count: the table then never grows); else nothing.
    void reserveDense(std::uint64_t maxTag, std::uint64_t expected) {
        if (!map_.empty() || maxTag >= 4 * expected + 4096 || maxTag < dense_.size()) return;
        dense_.resize(static_cast<std::size_t>(maxTag) + 1, kNone);
    }

private:
    [[nodiscard]] std::uint64_t denseLimit() const { return 4 * static_cast<std::uint64_t>(count_) + 4096; }
    void toMap() {
        map_.reserve(count_ * 2);
        for (std::size_t t = 0; t < dense_.size(); ++t) {
            if (dense_[t] != kNone) map_.emplace(t, dense_[t]);
        }
        dense_.clear();
        dense_.shrink_to_fit();
    }

    std::vector<std::int64_t> dense_;
    std::unordered_map<std::uint64_t, std::int64_t> map_;
    std::size_t count_ = 0;
};

} // namespace ugvr::io
