// SU2 native mesh reader (NDIME= 3). Element types are VTK's: 10 tetrahedron,
// 12 hexahedron, 13 prism, 14 pyramid; 5 triangle and 9 quadrilateral on markers.
// Node indices are 0-based. Lines starting with '%' are comments.
#include "core/error.hpp"
#include "mesh/readers/mesh_reader.hpp"
#include "mesh/text_cursor.hpp"

#include <algorithm>

namespace spinflex {
namespace {

// SU2 keeps VTK's prism (wedge) order, whose first triangle's right-hand normal points
// away from the second triangle; Gmsh's (used inside spinflex) points towards it.
void to_internal_prism(Index* nodes) {
    std::swap(nodes[1], nodes[2]);
    std::swap(nodes[4], nodes[5]);
}

class Su2Parser {
  public:
    Su2Parser(std::string content, const std::string& name)
        : in_(strip_comments(std::move(content)), name) {}
    MeshInput parse();

  private:
    static std::string strip_comments(std::string text);
    // Reads "KEY=" (also "KEY =" or "KEY= value") and returns the key.
    std::string key();
    long long count_after(const std::string& expected);
    void read_elements(long long count);
    void read_points(long long count);
    void read_markers(long long count);
    Index node(long long value);
    // A count larger than the bytes left cannot be right: refuse it before allocating.
    void check_count(long long count, const char* what) {
        if (count <= 0) in_.fail(std::string("invalid ") + what + " " + std::to_string(count));
        if (static_cast<unsigned long long>(count) > in_.remaining())
            in_.fail(std::string(what) + "= " + std::to_string(count) + " needs more than the " +
                     std::to_string(in_.remaining()) +
                     " bytes left: unexpected end of file (truncated?)");
    }

    TextCursor in_;
    MeshInput mesh_;
    std::vector<std::pair<long long, std::vector<long long>>> pending_cells_;
    long long point_count_ = -1;
};

std::string Su2Parser::strip_comments(std::string text) {
    // Blank out comments (keeping the newlines, so line numbers stay right).
    bool line_start = true, in_comment = false;
    for (char& c : text) {
        if (c == '\n') {
            line_start = true;
            in_comment = false;
            continue;
        }
        if (line_start && c == '%') in_comment = true;
        if (c != ' ' && c != '\t') line_start = false;
        if (in_comment) c = ' ';
    }
    return text;
}

std::string Su2Parser::key() {
    std::string word(in_.token());
    const auto equals = word.find('=');
    if (equals == std::string::npos) {
        if (in_.peek_token() == "=")
            in_.token();
        else
            in_.fail("expected 'KEY=' , found '" + word + "'");
        return word;
    }
    if (equals + 1 != word.size()) in_.fail("expected a space after '=' in '" + word + "'");
    word.resize(equals);
    return word;
}

long long Su2Parser::count_after(const std::string& expected) {
    const std::string found = key();
    if (found != expected) in_.fail("expected '" + expected + "=', found '" + found + "='");
    const long long count = in_.integer(expected.c_str());
    check_count(count, expected.c_str());
    return count;
}

Index Su2Parser::node(long long value) {
    if (value < 0 || (point_count_ >= 0 && value >= point_count_))
        in_.fail("node index " + std::to_string(value) + " out of range (the mesh has " +
                 std::to_string(point_count_) + " points, numbered from 0)");
    return Index(value);
}

void Su2Parser::read_elements(long long count) {
    for (long long e = 0; e < count; ++e) {
        const long long line = in_.next_line();
        const long long type = in_.integer("element type");
        int nodes = 0;
        CellType cell{};
        switch (type) {
        case 10:
            nodes = 4, cell = CellType::tetrahedron;
            break;
        case 12:
            nodes = 8, cell = CellType::hexahedron;
            break;
        case 13:
            nodes = 6, cell = CellType::prism;
            break;
        case 14:
            nodes = 5, cell = CellType::pyramid;
            break;
        default:
            in_.fail("unsupported volume element type " + std::to_string(type) +
                     " (expected 10 tetrahedron, 12 hexahedron, 13 prism or 14 pyramid)");
        }
        Index ids[8];
        for (int k = 0; k < nodes; ++k) {
            const long long value = in_.integer("element node");
            if (value < 0 || value > 2147483647LL)
                in_.fail("node index " + std::to_string(value) + " out of range");
            ids[k] = Index(value);
        }
        if (cell == CellType::prism) to_internal_prism(ids);
        // An optional element index may end the line.
        const std::string_view rest = in_.rest_of_line();
        if (rest.find_first_not_of(" \t0123456789") != std::string_view::npos)
            in_.fail("unexpected text after element: '" + std::string(rest) + "'");
        mesh_.cell_types.push_back(cell);
        mesh_.cell_nodes.insert(mesh_.cell_nodes.end(), ids, ids + nodes);
        mesh_.cell_node_offsets.push_back(Index(mesh_.cell_nodes.size()));
        mesh_.cell_source_location.push_back(line);
    }
}

void Su2Parser::read_points(long long count) {
    mesh_.nodes.resize(std::size_t(count));
    for (long long p = 0; p < count; ++p) {
        Vec3& x = mesh_.nodes[std::size_t(p)];
        x.x = in_.real("point x");
        x.y = in_.real("point y");
        x.z = in_.real("point z");
        const std::string_view rest = in_.rest_of_line();
        if (rest.find_first_not_of(" \t0123456789") != std::string_view::npos)
            in_.fail("unexpected text after point coordinates: '" + std::string(rest) + "'");
    }
}

void Su2Parser::read_markers(long long count) {
    for (long long m = 0; m < count; ++m) {
        if (key() != "MARKER_TAG") in_.fail("expected 'MARKER_TAG='");
        std::string name(in_.token());
        const long long faces = count_after("MARKER_ELEMS");
        const Index marker = Index(mesh_.marker_names.size());
        mesh_.marker_names.push_back(name);
        for (long long f = 0; f < faces; ++f) {
            const long long type = in_.integer("marker element type");
            int nodes = 0;
            if (type == 5)
                nodes = 3;
            else if (type == 9)
                nodes = 4;
            else
                in_.fail("unsupported marker element type " + std::to_string(type) +
                         " (expected 5 triangle or 9 quadrilateral)");
            for (int k = 0; k < nodes; ++k)
                mesh_.boundary_face_nodes.push_back(node(in_.integer("face node")));
            mesh_.boundary_face_markers.push_back(marker);
            mesh_.boundary_face_node_offsets.push_back(Index(mesh_.boundary_face_nodes.size()));
        }
    }
}

MeshInput Su2Parser::parse() {
    if (in_.at_end()) in_.fail("empty file");
    long long dimension = -1;
    bool have_elements = false, have_markers = false;
    while (!in_.at_end()) {
        const std::string name = key();
        if (name == "NDIME") {
            dimension = in_.integer("NDIME");
            if (dimension != 3)
                in_.fail("NDIME= " + std::to_string(dimension) + ": spinflex reads 3D meshes only");
        } else if (name == "NELEM") {
            if (dimension != 3) in_.fail("NELEM before NDIME= 3");
            const long long count = in_.integer("NELEM");
            check_count(count, "NELEM");
            read_elements(count);
            have_elements = true;
        } else if (name == "NPOIN") {
            const long long count = in_.integer("NPOIN");
            check_count(count, "NPOIN");
            in_.rest_of_line(); // older files give the number of interior points too
            point_count_ = count;
            read_points(count);
        } else if (name == "NMARK") {
            const long long count = in_.integer("NMARK");
            if (count < 0 || count > 100000) in_.fail("invalid NMARK " + std::to_string(count));
            read_markers(count);
            have_markers = count > 0;
        } else {
            in_.fail("unknown keyword '" + name + "=' (expected NDIME, NELEM, NPOIN or NMARK)");
        }
    }
    if (!have_elements) in_.fail("no NELEM section");
    if (point_count_ < 0) in_.fail("no NPOIN section");
    if (!have_markers) in_.fail("no NMARK section with markers: the mesh has no boundary");
    for (Index c = 0; c < mesh_.cell_count(); ++c)
        for (Index k = mesh_.cell_node_offsets[c]; k < mesh_.cell_node_offsets[c + 1]; ++k)
            if (mesh_.cell_nodes[k] >= point_count_)
                throw input_error(in_.file(), mesh_.cell_source_location[c],
                                  "node index " + std::to_string(mesh_.cell_nodes[k]) +
                                      " out of range (NPOIN= " + std::to_string(point_count_) +
                                      ", numbered from 0)");
    return std::move(mesh_);
}

} // namespace

MeshInput parse_su2(std::string content, const std::string& name) {
    return Su2Parser(std::move(content), name).parse();
}

} // namespace spinflex
