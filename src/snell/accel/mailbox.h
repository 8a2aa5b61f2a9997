// Mailboxing (slide 52): a primitive referenced from several voxels is tested once per
// ray. Each thread keeps, per accelerator and primitive, the id of the last ray that
// tested it; ray ids are a per-thread, per-accelerator 16-bit counter (half the memory
// of 32 bits; when it wraps, every 65,535 rays, the stamps are cleared). Accelerators are
// told apart by a process-wide serial number (never by address, which a later one could
// reuse), and nested traversals (an instance's grid inside the scene's grid) each keep
// their own mailbox.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

namespace snell {

class Mailbox {
  public:
    // A fresh serial number for each accelerator that uses mailboxes.
    static uint64_t new_owner() {
        static std::atomic<uint64_t> next{1};
        return next++;
    }

    // True the first time this ray asks about primitive i.
    bool first_visit(uint32_t i) {
        if (stamp_[i] == ray_) return false;
        stamp_[i] = ray_;
        return true;
    }

    // The mailbox of `owner` (with `n` primitives) for one ray, on this thread.
    class Scope {
      public:
        Scope(uint64_t owner, size_t n) : box_(acquire(owner, n)) {
            ++box_.active_;
            if (++box_.ray_ == 0) {  // the counter wrapped: forget every stamp
                std::fill(box_.stamp_.begin(), box_.stamp_.end(), 0);
                box_.ray_ = 1;
            }
        }
        ~Scope() { --box_.active_; }
        Scope(const Scope&) = delete;
        Scope& operator=(const Scope&) = delete;
        Mailbox& operator*() const { return box_; }
        Mailbox* operator->() const { return &box_; }

      private:
        Mailbox& box_;
    };

  private:
    static Mailbox& acquire(uint64_t owner, size_t n) {
        // The last mailbox used on this thread answers most rays without a look-up.
        thread_local uint64_t last_owner = 0;
        thread_local Mailbox* last = nullptr;
        if (owner == last_owner && last->stamp_.size() == n) return *last;
        thread_local std::unordered_map<uint64_t, std::unique_ptr<Mailbox>> boxes;
        auto it = boxes.find(owner);
        if (it == boxes.end()) {
            // Forget accelerators no traversal on this thread is inside.
            if (boxes.size() >= 64) {
                for (auto i = boxes.begin(); i != boxes.end();)
                    i = i->second->active_ ? std::next(i) : boxes.erase(i);
                last_owner = 0;
            }
            it = boxes.emplace(owner, std::make_unique<Mailbox>()).first;
        }
        Mailbox& box = *it->second;
        if (box.stamp_.size() != n) box.stamp_.assign(n, 0), box.ray_ = 0;
        last_owner = owner;
        last = &box;
        return box;
    }

    uint16_t ray_ = 0;
    int active_ = 0;
    std::vector<uint16_t> stamp_;
};

}  // namespace snell
