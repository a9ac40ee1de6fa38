// Gmsh MSH 4.1 reader, ASCII and binary. Physical groups of surfaces become boundary
// markers (named by $PhysicalNames); volume elements become cells. Only linear
// elements are accepted. Points and lines in the file are skipped.
#include "core/error.hpp"
#include "mesh/readers/mesh_reader.hpp"
#include "mesh/text_cursor.hpp"

#include <algorithm>
#include <map>
#include <unordered_map>

namespace spinflex {
namespace {

struct ElementKind {
    int dimension; // 2 boundary face, 3 cell, -1 skipped
    int nodes;
    CellType cell;
};

bool element_kind(int gmsh_type, ElementKind& kind) {
    switch (gmsh_type) {
    case 15:
        kind = {-1, 1, CellType::tetrahedron};
        return true; // point
    case 1:
        kind = {-1, 2, CellType::tetrahedron};
        return true; // line
    case 2:
        kind = {2, 3, CellType::tetrahedron};
        return true; // triangle
    case 3:
        kind = {2, 4, CellType::tetrahedron};
        return true; // quadrangle
    case 4:
        kind = {3, 4, CellType::tetrahedron};
        return true;
    case 5:
        kind = {3, 8, CellType::hexahedron};
        return true;
    case 6:
        kind = {3, 6, CellType::prism};
        return true;
    case 7:
        kind = {3, 5, CellType::pyramid};
        return true;
    default:
        return false;
    }
}

class GmshParser {
  public:
    GmshParser(std::string content, const std::string& name) : in_(std::move(content), name) {}
    MeshInput parse();

  private:
    // Reads a count/size field: text integer or binary size_t.
    long long size_value(const char* what);
    int int_value(const char* what);
    double real_value(const char* what);
    void check_count(long long count, const char* what);
    void section_end(std::string_view name);
    void read_format();
    void read_physical_names();
    void read_entities();
    void read_nodes();
    void read_elements();
    Index node_index(long long tag);
    void skip_section(std::string_view name);
    [[noreturn]] void fail(const std::string& message) const {
        if (binary_) in_.fail_binary(message);
        in_.fail(message);
    }

    TextCursor in_;
    bool binary_ = false;
    bool have_nodes_ = false;
    std::map<int, std::string> physical_names_; // surface physical tag -> name
    std::map<int, int> surface_physical_;       // surface entity tag -> physical tag
    std::map<int, int> volume_physical_;
    std::unordered_map<long long, Index> node_of_tag_;
    std::map<int, Index> marker_of_physical_;
    MeshInput mesh_;
};

long long GmshParser::size_value(const char* what) {
    if (!binary_) return in_.integer(what);
    const std::uint64_t value = in_.binary<std::uint64_t>(what);
    if (value > (std::uint64_t(1) << 40)) in_.fail_binary(std::string("implausible ") + what);
    return static_cast<long long>(value);
}

int GmshParser::int_value(const char* what) {
    if (binary_) return in_.binary<std::int32_t>(what);
    const long long value = in_.integer(what);
    if (value < -2147483647LL || value > 2147483647LL) fail(std::string(what) + " out of range");
    return int(value);
}

double GmshParser::real_value(const char* what) {
    return binary_ ? in_.binary<double>(what) : in_.real(what);
}

// A count larger than the bytes left cannot be right: refuse it before allocating.
void GmshParser::check_count(long long count, const char* what) {
    if (count < 0) fail(std::string("invalid ") + what + " " + std::to_string(count));
    if (static_cast<unsigned long long>(count) > in_.remaining())
        fail(std::string(what) + " " + std::to_string(count) + " needs more than the " +
             std::to_string(in_.remaining()) + " bytes left: unexpected end of file (truncated?)");
}

void GmshParser::section_end(std::string_view name) {
    if (binary_) in_.skip_one_newline();
    in_.expect(std::string("$End") + std::string(name));
}

void GmshParser::read_format() {
    const std::string version(in_.token());
    if (version != "4.1") fail("unsupported MSH version " + version + " (expected 4.1)");
    const long long file_type = in_.integer("file type");
    const long long data_size = in_.integer("data size");
    if (file_type != 0 && file_type != 1) fail("file type must be 0 (ASCII) or 1 (binary)");
    if (data_size != 8) fail("data size must be 8 (size_t of 64 bits)");
    binary_ = file_type == 1;
    if (binary_) {
        in_.skip_one_newline();
        if (in_.binary<std::int32_t>("endianness check") != 1)
            in_.fail_binary("binary file of other endianness is not supported");
    }
    section_end("MeshFormat");
}

void GmshParser::read_physical_names() {
    const long long count = in_.integer("number of physical names");
    check_count(count, "number of physical names");
    for (long long i = 0; i < count; ++i) {
        const long long dimension = in_.integer("physical dimension");
        const long long tag = in_.integer("physical tag");
        std::string name(in_.rest_of_line());
        const auto first = name.find('"'), last = name.rfind('"');
        if (first == std::string::npos || last == first) fail("expected a quoted physical name");
        if (dimension == 2) physical_names_[int(tag)] = name.substr(first + 1, last - first - 1);
    }
    in_.expect("$EndPhysicalNames");
}

void GmshParser::read_entities() {
    if (binary_) in_.skip_one_newline();
    long long counts[4];
    for (long long& count : counts) {
        count = size_value("number of entities");
        check_count(count, "number of entities");
    }
    for (int dimension = 0; dimension < 4; ++dimension) {
        for (long long e = 0; e < counts[dimension]; ++e) {
            const int tag = int_value("entity tag");
            const int coordinates = dimension == 0 ? 3 : 6;
            for (int k = 0; k < coordinates; ++k)
                real_value("entity bounding box");
            const long long physicals = size_value("number of physical tags");
            check_count(physicals, "number of physical tags");
            for (long long p = 0; p < physicals; ++p) {
                const int physical = int_value("physical tag");
                // A surface in several groups belongs to the first one listed.
                if (dimension == 2 && p == 0) surface_physical_[tag] = std::abs(physical);
                if (dimension == 3 && p == 0) volume_physical_[tag] = std::abs(physical);
            }
            if (dimension == 0) continue;
            const long long bounding = size_value("number of bounding entities");
            check_count(bounding, "number of bounding entities");
            for (long long b = 0; b < bounding; ++b)
                int_value("bounding entity tag");
        }
    }
    section_end("Entities");
}

void GmshParser::read_nodes() {
    if (binary_) in_.skip_one_newline();
    const long long blocks = size_value("number of node blocks");
    const long long count = size_value("number of nodes");
    size_value("minimum node tag");
    size_value("maximum node tag");
    check_count(blocks, "number of node blocks");
    check_count(count, "number of nodes");
    mesh_.nodes.reserve(std::size_t(count));
    node_of_tag_.reserve(std::size_t(count));
    std::vector<long long> tags;
    for (long long b = 0; b < blocks; ++b) {
        int_value("entity dimension");
        int_value("entity tag");
        const int parametric = int_value("parametric flag");
        if (parametric != 0) fail("parametric node coordinates are not supported");
        const long long in_block = size_value("number of nodes in block");
        check_count(in_block, "number of nodes in block");
        tags.resize(std::size_t(in_block));
        for (long long& tag : tags)
            tag = size_value("node tag");
        for (long long tag : tags) {
            Vec3 x;
            x.x = real_value("node x");
            x.y = real_value("node y");
            x.z = real_value("node z");
            if (!node_of_tag_.emplace(tag, Index(mesh_.nodes.size())).second)
                fail("node tag " + std::to_string(tag) + " is given twice");
            mesh_.nodes.push_back(x);
        }
    }
    if (Index(mesh_.nodes.size()) != count)
        fail("the node blocks hold " + std::to_string(mesh_.nodes.size()) +
             " nodes, the header says " + std::to_string(count));
    have_nodes_ = true;
    section_end("Nodes");
}

Index GmshParser::node_index(long long tag) {
    const auto it = node_of_tag_.find(tag);
    if (it == node_of_tag_.end()) {
        const std::string message = "node tag " + std::to_string(tag) + " is not defined in $Nodes";
        fail(message);
    }
    return it->second;
}

void GmshParser::read_elements() {
    if (binary_) in_.skip_one_newline();
    if (!have_nodes_) fail("$Elements before $Nodes");
    const long long blocks = size_value("number of element blocks");
    const long long count = size_value("number of elements");
    size_value("minimum element tag");
    size_value("maximum element tag");
    check_count(blocks, "number of element blocks");
    check_count(count, "number of elements");
    Index nodes[8];
    for (long long b = 0; b < blocks; ++b) {
        const int dimension = int_value("entity dimension");
        const int entity = int_value("entity tag");
        const int type = int_value("element type");
        const long long in_block = size_value("number of elements in block");
        check_count(in_block, "number of elements in block");
        ElementKind kind;
        if (!element_kind(type, kind)) {
            const std::string message = "unsupported element type " + std::to_string(type) +
                                        " (spinflex reads linear triangles, quadrangles, "
                                        "tetrahedra, hexahedra, prisms and pyramids)";
            fail(message);
        }
        if (kind.dimension > 0 && kind.dimension != dimension)
            fail("element type " + std::to_string(type) + " in an entity of dimension " +
                 std::to_string(dimension));
        Index marker = -1;
        if (kind.dimension == 2) {
            const auto physical = surface_physical_.find(entity);
            const int physical_tag = physical == surface_physical_.end() ? 0 : physical->second;
            auto [it, inserted] =
                marker_of_physical_.emplace(physical_tag, Index(mesh_.marker_names.size()));
            if (inserted) {
                const auto named = physical_names_.find(physical_tag);
                mesh_.marker_names.push_back(named != physical_names_.end()
                                                 ? named->second
                                                 : "surface_" + std::to_string(physical_tag));
            }
            marker = it->second;
        }
        for (long long e = 0; e < in_block; ++e) {
            const long long location = binary_ ? in_.offset() : in_.next_line();
            size_value("element tag");
            for (int k = 0; k < kind.nodes; ++k) {
                const long long tag = size_value("element node tag");
                nodes[k] = kind.dimension > 0 ? node_index(tag) : 0;
            }
            if (kind.dimension == 3) {
                mesh_.cell_types.push_back(kind.cell);
                mesh_.cell_nodes.insert(mesh_.cell_nodes.end(), nodes, nodes + kind.nodes);
                mesh_.cell_node_offsets.push_back(Index(mesh_.cell_nodes.size()));
                mesh_.cell_source_location.push_back(location);
            } else if (kind.dimension == 2) {
                mesh_.boundary_face_markers.push_back(marker);
                mesh_.boundary_face_nodes.insert(mesh_.boundary_face_nodes.end(), nodes,
                                                 nodes + kind.nodes);
                mesh_.boundary_face_node_offsets.push_back(Index(mesh_.boundary_face_nodes.size()));
            }
        }
    }
    section_end("Elements");
}

void GmshParser::skip_section(std::string_view name) {
    const std::string end = "$End" + std::string(name.substr(1));
    if (binary_)
        in_.fail_binary("section " + std::string(name) + " is not supported in binary files");
    while (in_.token() != end) {
    }
}

MeshInput GmshParser::parse() {
    if (in_.at_end()) fail("empty file");
    in_.expect("$MeshFormat");
    read_format();
    bool have_elements = false;
    while (!in_.at_end()) {
        const std::string section(in_.token());
        if (section == "$PhysicalNames")
            read_physical_names();
        else if (section == "$Entities")
            read_entities();
        else if (section == "$Nodes")
            read_nodes();
        else if (section == "$Elements") {
            read_elements();
            have_elements = true;
        } else if (section == "$PartitionedEntities")
            fail("partitioned MSH files are not supported");
        else if (!section.empty() && section[0] == '$')
            skip_section(section);
        else
            fail("expected a section name starting with '$', found '" + section + "'");
    }
    if (!have_elements) fail("no $Elements section");
    if (mesh_.cell_types.empty()) fail("no volume elements (define a Physical Volume in Gmsh)");
    if (mesh_.boundary_face_markers.empty())
        fail("no boundary faces (define Physical Surface groups in Gmsh)");
    mesh_.source_is_binary = binary_;
    return std::move(mesh_);
}

} // namespace

MeshInput parse_gmsh(std::string content, const std::string& name) {
    return GmshParser(std::move(content), name).parse();
}

} // namespace spinflex
