// Mesh readers, registered by file extension: Gmsh MSH 4.1 (".msh", ASCII or binary)
// and SU2 native (".su2"). read_mesh_input returns the file's content; read_mesh also
// builds faces and geometry and checks the mesh.
#pragma once

#include "mesh/mesh.hpp"

#include <string>

namespace spinflex {

MeshInput read_gmsh(const std::string& path);
MeshInput read_su2(const std::string& path);

// Parsers on a file already in memory (used by the readers and the fuzz targets).
MeshInput parse_gmsh(std::string content, const std::string& name);
MeshInput parse_su2(std::string content, const std::string& name);

MeshInput read_mesh_input(const std::string& path); // chooses the reader by extension
Mesh read_mesh(const std::string& path);

std::string read_whole_file(const std::string& path);

} // namespace spinflex
