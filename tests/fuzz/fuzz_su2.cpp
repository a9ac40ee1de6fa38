// libFuzzer target: the SU2 reader and the mesh build must reject any input
// with an Error, never crash or read out of bounds (run with ASan/UBSan: scripts/fuzz.sh).
#include "core/error.hpp"
#include "mesh/readers/mesh_reader.hpp"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        spinflex::build_mesh(
            spinflex::parse_su2(std::string(reinterpret_cast<const char*>(data), size), "fuzz.su2"),
            "fuzz.su2");
    } catch (const spinflex::Error&) {
    }
    return 0;
}
