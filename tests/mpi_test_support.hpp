// Helpers of the MPI tests: the world communicator and the folder where a 1-rank run
// leaves the files that the 2-rank run compares with.
#pragma once

#include "parallel/communicator.hpp"

#include <cstdlib>
#include <filesystem>
#include <string>

namespace spinflex::test {

inline const Communicator& world() {
    static const Communicator communicator = Communicator::world();
    return communicator;
}

inline std::string output_dir() {
    const char* dir = std::getenv("SPINFLEX_TEST_OUTPUT");
    const std::string path = dir ? dir : "test-output";
    std::filesystem::create_directories(path);
    return path;
}

} // namespace spinflex::test
