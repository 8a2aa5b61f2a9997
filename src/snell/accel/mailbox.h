// Mailboxing (slide 52): a primitive referenced from several voxels is tested once per
// ray. Each thread keeps, per primitive, the id of the last ray that tested it; a ray id
// is a per-thread counter, and the mailbox is tied to one accelerator by a process-wide
// serial number (never by address, which a later accelerator could reuse).
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

namespace snell {

class Mailbox {
  public:
    // A fresh serial number for each accelerator that uses mailboxes.
    static uint64_t new_owner() {
        static std::atomic<uint64_t> next{1};
        return next++;
    }

    // Starts a ray on `owner`, whose primitives number `n`.
    static Mailbox& begin_ray(uint64_t owner, size_t n) {
        thread_local Mailbox box;
        if (box.owner_ != owner || box.stamp_.size() != n) {
            box.owner_ = owner;
            box.stamp_.assign(n, 0);
            box.ray_ = 0;
        }
        if (++box.ray_ == 0) {  // the counter wrapped: forget every stamp
            std::fill(box.stamp_.begin(), box.stamp_.end(), 0);
            box.ray_ = 1;
        }
        return box;
    }

    // True the first time this ray asks about primitive i.
    bool first_visit(uint32_t i) {
        if (stamp_[i] == ray_) return false;
        stamp_[i] = ray_;
        return true;
    }

  private:
    uint64_t owner_ = 0;
    uint32_t ray_ = 0;
    std::vector<uint32_t> stamp_;
};

}  // namespace snell
