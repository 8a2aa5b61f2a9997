// Mailboxes: a primitive is reported new exactly once per ray, for every ray, across the
// wrap of the 16-bit ray counter, and nested traversals keep their own mailboxes.
#include "snell/accel/mailbox.h"

#include <gtest/gtest.h>

namespace snell {
namespace {

TEST(Mailbox, FirstVisitOncePerRayAcrossCounterWrap) {
    const uint64_t owner = Mailbox::new_owner();
    constexpr int kRays = 70000;  // past 65,535: the counter wraps once
    int failures = 0;
    for (int ray = 0; ray < kRays; ++ray) {
        Mailbox::Scope mail(owner, 8);
        // Primitive ray % 7 twice, another one once: new, old, new.
        uint32_t a = ray % 7, b = (ray + 3) % 7;
        failures += !mail->first_visit(a);
        failures += mail->first_visit(a);
        failures += !mail->first_visit(b);
        // Primitive 7 only on the first ray and on the one whose id, after the wrap, is
        // the first ray's again: it is new to that ray too.
        if (ray == 0 || ray == 65535) failures += !mail->first_visit(7);
    }
    EXPECT_EQ(failures, 0);
}

TEST(Mailbox, NestedOwnersAreIndependent) {
    const uint64_t outer = Mailbox::new_owner(), inner = Mailbox::new_owner();
    Mailbox::Scope a(outer, 4);
    EXPECT_TRUE(a->first_visit(2));
    {
        // An instance's structure inside: its primitive 2 is another primitive.
        Mailbox::Scope b(inner, 4);
        EXPECT_TRUE(b->first_visit(2));
        EXPECT_FALSE(b->first_visit(2));
    }
    EXPECT_FALSE(a->first_visit(2));
    EXPECT_TRUE(a->first_visit(3));
}

}  // namespace
}  // namespace snell
