// Linear cell and boundary-face types of the hybrid mesh, with their local face
// lists. Node ordering follows Gmsh (and VTK for tet, pyramid, hex): the local faces
// below are listed so that the right-hand rule gives the outward normal.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

namespace spinflex {

enum class CellType : std::uint8_t { tetrahedron = 0, pyramid = 1, prism = 2, hexahedron = 3 };
inline constexpr int cell_type_count = 4;

struct LocalFace {
    std::uint8_t node_count;
    std::array<std::uint8_t, 4> nodes;
};

int node_count(CellType type);
std::span<const LocalFace> local_faces(CellType type);
std::string_view name(CellType type);
// XDMF "Mixed" topology codes (Tetrahedron 6, Pyramid 7, Wedge 8, Hexahedron 9).
int xdmf_code(CellType type);

} // namespace spinflex
