// The steady CFL control: the ramp, and the residual-driven adaptation of the Newton
// iterations after it (growth on a falling residual, cut on a rising one, bounds, the
// order switch, restarts).
#include "flow/cfl_control.hpp"

#include <gtest/gtest.h>

namespace spinflex {
namespace {

CflSettings adaptive_settings() {
    CflSettings s;
    s.start = 1.0;
    s.ramp_end = 10.0;
    s.ramp_iterations = 10;
    s.adaptive = true;
    s.minimum = 2.0;
    s.maximum = 100.0;
    s.growth = 2.0;
    s.cut = 0.25;
    return s;
}

TEST(CflControl, RampsLinearlyThenKeepsItsEnd) {
    CflSettings s = adaptive_settings();
    s.adaptive = false;
    CflControl cfl(s);
    EXPECT_DOUBLE_EQ(cfl.current(0, false), 1.0);
    EXPECT_DOUBLE_EQ(cfl.current(5, false), 5.5);
    EXPECT_DOUBLE_EQ(cfl.current(10, false), 10.0);
    for (long long k = 10; k < 20; ++k)
        cfl.observe(k, 1.0 / double(k), true, true); // not adaptive: nothing changes
    EXPECT_DOUBLE_EQ(cfl.current(20, true), 10.0);
    EXPECT_DOUBLE_EQ(cfl.adaptive_value(), 0.0);
}

TEST(CflControl, NewtonIterationsGrowOnAFallingResidualAndCutOnARisingOne) {
    CflControl cfl(adaptive_settings());
    for (long long k = 0; k < 10; ++k) // LU-SGS iterations: the ramp, no adaptation
        cfl.observe(k, 1.0 / double(k + 1), false, false);
    EXPECT_DOUBLE_EQ(cfl.current(10, true), 10.0);
    cfl.observe(10, 1.0, false, true); // the first Newton iteration ran at the ramp's value
    EXPECT_DOUBLE_EQ(cfl.current(11, true), 10.0);
    cfl.observe(11, 0.5, false, true);
    EXPECT_DOUBLE_EQ(cfl.current(12, true), 20.0);
    cfl.observe(12, 0.52, false, true); // within the rise tolerance (x1.1): kept
    EXPECT_DOUBLE_EQ(cfl.current(13, true), 20.0);
    cfl.observe(13, 0.7, false, true); // rose: cut
    EXPECT_DOUBLE_EQ(cfl.current(14, true), 5.0);
    cfl.observe(14, 7.0, false, true); // cut again, held at the minimum
    EXPECT_DOUBLE_EQ(cfl.current(15, true), 2.0);
    for (long long k = 15; k < 30; ++k)
        cfl.observe(k, 1.0 / double(k), false, true);
    EXPECT_DOUBLE_EQ(cfl.current(30, true), 100.0); // held at the maximum
    EXPECT_DOUBLE_EQ(cfl.current(30, false), 10.0); // an LU-SGS iteration keeps the ramp's
}

TEST(CflControl, NewtonIterationsWithinTheRampAdaptFromItsValue) {
    CflControl cfl(adaptive_settings());
    EXPECT_DOUBLE_EQ(cfl.current(4, true), 4.6); // the ramp's value at iteration 4
    cfl.observe(4, 1.0, false, true);
    cfl.observe(5, 0.5, false, true);
    EXPECT_DOUBLE_EQ(cfl.current(6, true), 9.2); // from there, not from the ramp
}

TEST(CflControl, TheSwitchToSecondOrderIsNotARise) {
    CflControl cfl(adaptive_settings());
    cfl.observe(10, 1.0, false, true);
    cfl.observe(11, 0.5, false, true);
    ASSERT_DOUBLE_EQ(cfl.current(12, true), 20.0);
    cfl.observe(12, 50.0, true, true); // the second-order residual is another measure
    EXPECT_DOUBLE_EQ(cfl.current(13, true), 20.0);
    cfl.observe(13, 60.0, true, true); // but a rise within second order is one
    EXPECT_DOUBLE_EQ(cfl.current(14, true), 5.0);
}

TEST(CflControl, AResidualThatCreepsUpForStallIterationsInARowCutsTheCfl) {
    CflSettings s = adaptive_settings();
    s.stall_iterations = 3;
    CflControl cfl(s);
    cfl.observe(10, 1.0, true, true);
    cfl.observe(11, 0.5, true, true);
    ASSERT_DOUBLE_EQ(cfl.current(12, true), 20.0);
    cfl.observe(12, 0.505, true, true); // level (within x1.1): kept, counted
    cfl.observe(13, 0.51, true, true);
    EXPECT_DOUBLE_EQ(cfl.current(14, true), 20.0);
    EXPECT_EQ(cfl.level_iterations(), 2);
    cfl.observe(14, 0.515, true, true); // the third in a row: cut
    EXPECT_DOUBLE_EQ(cfl.current(15, true), 5.0);
    EXPECT_EQ(cfl.level_iterations(), 0);
    cfl.observe(15, 0.52, true, true); // counting again from there
    cfl.observe(16, 0.4, true, true);  // a fall resets the count
    EXPECT_DOUBLE_EQ(cfl.current(17, true), 10.0);
    EXPECT_EQ(cfl.level_iterations(), 0);
    cfl.observe(17, 0.41, true, true);
    cfl.observe(18, 0.42, true, true);
    EXPECT_DOUBLE_EQ(cfl.current(19, true), 10.0);
    // Without stall_iterations the same creep never cuts.
    CflControl plain(adaptive_settings());
    plain.observe(10, 1.0, true, true);
    plain.observe(11, 0.5, true, true);
    for (long long k = 12; k < 40; ++k)
        plain.observe(k, 0.5 * (1.0 + 0.005 * double(k - 11)), true, true);
    EXPECT_DOUBLE_EQ(plain.current(40, true), 20.0);
}

TEST(CflControl, ARestoredControlContinuesAsTheOriginal) {
    CflSettings s = adaptive_settings();
    s.stall_iterations = 3;
    CflControl original(s);
    // Restored after two level iterations: the third, after the restart, cuts.
    const double residuals[] = {1.0, 0.5, 0.4, 0.41, 0.42, 0.43, 0.3, 0.2, 0.25, 0.1};
    long long k = 10;
    for (int i = 0; i < 5; ++i)
        original.observe(k++, residuals[i], true, true);
    ASSERT_EQ(original.level_iterations(), 2);
    CflControl restored(s);
    restored.restore(original.adaptive_value(), original.last_residual(),
                     original.last_second_order(), original.level_iterations());
    for (int i = 5; i < 10; ++i, ++k) {
        original.observe(k, residuals[i], true, true);
        restored.observe(k, residuals[i], true, true);
        EXPECT_DOUBLE_EQ(restored.current(k + 1, true), original.current(k + 1, true)) << k;
    }
}

} // namespace
} // namespace spinflex
