#include "mesh/cell_type.hpp"

namespace spinflex {
namespace {

constexpr LocalFace tri(int a, int b, int c) {
    return {3, {std::uint8_t(a), std::uint8_t(b), std::uint8_t(c), 0}};
}
constexpr LocalFace quad(int a, int b, int c, int d) {
    return {4, {std::uint8_t(a), std::uint8_t(b), std::uint8_t(c), std::uint8_t(d)}};
}

// Node 3 of a tetrahedron lies on the side of (0,1,2) that the right-hand normal of
// (0,1,2) points to; likewise the top faces of pyramid, prism and hexahedron.
constexpr LocalFace tetrahedron_faces[] = {tri(0, 2, 1), tri(0, 1, 3), tri(1, 2, 3), tri(0, 3, 2)};
constexpr LocalFace pyramid_faces[] = {quad(0, 3, 2, 1), tri(0, 1, 4), tri(1, 2, 4), tri(2, 3, 4),
                                       tri(3, 0, 4)};
constexpr LocalFace prism_faces[] = {tri(0, 2, 1), tri(3, 4, 5), quad(0, 1, 4, 3), quad(1, 2, 5, 4),
                                     quad(2, 0, 3, 5)};
constexpr LocalFace hexahedron_faces[] = {quad(0, 3, 2, 1), quad(4, 5, 6, 7), quad(0, 1, 5, 4),
                                          quad(1, 2, 6, 5), quad(2, 3, 7, 6), quad(3, 0, 4, 7)};

} // namespace

int node_count(CellType type) {
    constexpr int counts[] = {4, 5, 6, 8};
    return counts[int(type)];
}

std::span<const LocalFace> local_faces(CellType type) {
    switch (type) {
    case CellType::tetrahedron:
        return tetrahedron_faces;
    case CellType::pyramid:
        return pyramid_faces;
    case CellType::prism:
        return prism_faces;
    case CellType::hexahedron:
        return hexahedron_faces;
    }
    return {};
}

std::string_view name(CellType type) {
    constexpr std::string_view names[] = {"tetrahedron", "pyramid", "prism", "hexahedron"};
    return names[int(type)];
}

int xdmf_code(CellType type) {
    constexpr int codes[] = {6, 7, 8, 9};
    return codes[int(type)];
}

} // namespace spinflex
