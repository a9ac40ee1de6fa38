// GoogleTest main for tests that use the parallel module (run on 1 or 2 ranks). Only
// rank 0 prints; a failure on any rank fails the job (exit code).
#include "parallel/communicator.hpp"

#include <gtest/gtest.h>

int main(int argc, char** argv) {
    spinflex::MpiSession mpi(argc, argv);
    ::testing::InitGoogleTest(&argc, argv);
    const auto world = spinflex::Communicator::world();
    if (!world.is_root()) {
        auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
        delete listeners.Release(listeners.default_result_printer());
    }
    const int result = RUN_ALL_TESTS();
    const bool failed = world.any(result != 0);
    return failed ? 1 : 0;
}
