#include "mesh/readers/mesh_reader.hpp"

#include "core/error.hpp"

#include <fstream>
#include <sstream>

namespace spinflex {

std::string read_whole_file(const std::string& path) {
    std::ifstream file(path, std::ios::binary);
    if (!file) throw Error(path + ": cannot open file for reading");
    std::ostringstream content;
    content << file.rdbuf();
    return std::move(content).str();
}

MeshInput read_gmsh(const std::string& path) {
    return parse_gmsh(read_whole_file(path), path);
}
MeshInput read_su2(const std::string& path) {
    return parse_su2(read_whole_file(path), path);
}

namespace {
struct Reader {
    const char* extension;
    MeshInput (*read)(const std::string&);
};
constexpr Reader readers[] = {{".msh", read_gmsh}, {".su2", read_su2}};
} // namespace

MeshInput read_mesh_input(const std::string& path) {
    for (const Reader& reader : readers) {
        const std::string extension = reader.extension;
        if (path.size() >= extension.size() &&
            path.compare(path.size() - extension.size(), extension.size(), extension) == 0)
            return reader.read(path);
    }
    throw Error(path + ": unknown mesh format (expected a file ending in .msh or .su2)");
}

Mesh read_mesh(const std::string& path) {
    return build_mesh(read_mesh_input(path), path);
}

} // namespace spinflex
