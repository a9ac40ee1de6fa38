// FNV-1a, 64 bits: the hash of the project's fingerprints (the mesh's, the modal morph's).
// Not cryptographic: it tells a changed input from an unchanged one, bit for bit.
#pragma once

#include "core/vec3.hpp"

#include <bit>
#include <cstdint>

namespace spinflex {

struct Fnv {
    std::uint64_t h = 14695981039346656037ull;
    void add(std::uint64_t value) {
        for (int k = 0; k < 8; ++k) {
            h ^= (value >> (8 * k)) & 0xff;
            h *= 1099511628211ull;
        }
    }
    void add(double value) { add(std::bit_cast<std::uint64_t>(value)); }
    void add(const Vec3& x) { add(x.x), add(x.y), add(x.z); }
};

} // namespace spinflex
