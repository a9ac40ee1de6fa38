// Malformed mesh files: each gives an Error naming the file and the line (or byte
// offset) and what was expected, never a crash.
#include "core/error.hpp"
#include "mesh/readers/mesh_reader.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <vector>

using namespace spinflex;

namespace {

std::vector<std::string> lines_of(const std::string& path) {
    std::istringstream in(read_whole_file(path));
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);)
        lines.push_back(line);
    return lines;
}

std::string write_lines(const std::string& name, const std::vector<std::string>& lines) {
    const std::string path = testing::TempDir() + name;
    std::ofstream out(path);
    for (const std::string& line : lines)
        out << line << '\n';
    return path;
}

// Index of the first line after `section` whose first token count is `tokens`.
std::size_t find_line(const std::vector<std::string>& lines, const std::string& section, int tokens,
                      const std::string& first_token = "") {
    bool inside = false;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        if (lines[i] == section) inside = true;
        if (!inside) continue;
        std::istringstream words(lines[i]);
        std::vector<std::string> all;
        for (std::string w; words >> w;)
            all.push_back(w);
        if (int(all.size()) == tokens && (first_token.empty() || all[0] == first_token)) return i;
    }
    ADD_FAILURE() << "no line with " << tokens << " tokens after " << section;
    return 0;
}

// Index of the first element line of the first block of Gmsh element type `type`.
std::size_t first_element_of_type(const std::vector<std::string>& lines, int type) {
    bool inside = false;
    for (std::size_t i = 0; i + 1 < lines.size(); ++i) {
        if (lines[i] == "$Elements") inside = true;
        if (!inside) continue;
        std::istringstream words(lines[i]);
        std::vector<std::string> all;
        for (std::string w; words >> w;)
            all.push_back(w);
        if (all.size() == 4 && all[0] == "3" && all[2] == std::to_string(type)) return i + 1;
    }
    ADD_FAILURE() << "no element block of type " << type;
    return 0;
}

// The error message of reading `path` (and that there is one).
std::string error_of(const std::string& path) {
    try {
        read_mesh(path);
    } catch (const Error& error) {
        return error.what();
    }
    ADD_FAILURE() << path << " was read without error";
    return "";
}

std::string at_line(const std::string& path, std::size_t index) {
    return path + ":" + std::to_string(index + 1) + ":";
}

} // namespace

TEST(GmshErrors, TruncatedFile) {
    auto lines = lines_of(test::mesh("mixed_box.msh"));
    lines.resize(lines.size() / 2);
    const std::string path = write_lines("truncated.msh", lines);
    const std::string message = error_of(path);
    EXPECT_NE(message.find(path + ":"), std::string::npos) << message;
    EXPECT_NE(message.find("end of file"), std::string::npos) << message;
}

TEST(GmshErrors, UnknownElementType) {
    auto lines = lines_of(test::mesh("mixed_box.msh"));
    // First block header of tetrahedra: "3 <entity> 4 <count>"; make it 10-node tetrahedra (11).
    std::size_t i = find_line(lines, "$Elements", 4, "3");
    std::istringstream words(lines[i]);
    std::string dim, entity, type, count;
    words >> dim >> entity >> type >> count;
    lines[i] = dim + " " + entity + " 11 " + count;
    const std::string path = write_lines("unknown_type.msh", lines);
    const std::string message = error_of(path);
    EXPECT_NE(message.find(at_line(path, i)), std::string::npos) << message;
    EXPECT_NE(message.find("unsupported element type 11"), std::string::npos) << message;
}

TEST(GmshErrors, NodeIndexOutOfRange) {
    auto lines = lines_of(test::mesh("mixed_box.msh"));
    const std::size_t i = first_element_of_type(lines, 4); // first tetrahedron: tag + 4 nodes
    std::istringstream words(lines[i]);
    std::string tag;
    words >> tag;
    lines[i] = tag + " 1 2 3 99999999";
    const std::string path = write_lines("node_range.msh", lines);
    const std::string message = error_of(path);
    EXPECT_NE(message.find(at_line(path, i)), std::string::npos) << message;
    EXPECT_NE(message.find("node tag 99999999 is not defined"), std::string::npos) << message;
}

TEST(GmshErrors, MissingMarkerNames) {
    // Without $PhysicalNames the surfaces are still boundary faces, named "surface_N".
    auto lines = lines_of(test::mesh("mixed_box.msh"));
    std::vector<std::string> kept;
    bool in_physical = false;
    for (const std::string& line : lines) {
        if (line == "$PhysicalNames") in_physical = true;
        if (!in_physical) kept.push_back(line);
        if (line == "$EndPhysicalNames") in_physical = false;
    }
    const Mesh mesh = read_mesh(write_lines("no_names.msh", kept));
    EXPECT_EQ(mesh.marker_names.size(), 3u);
    EXPECT_EQ(mesh.marker_names[0].rfind("surface_", 0), 0u);
}

TEST(GmshErrors, InvertedElement) {
    auto lines = lines_of(test::mesh("mixed_box.msh"));
    const std::size_t i = first_element_of_type(lines, 4);
    std::istringstream words(lines[i]);
    std::string tag, a, b, c, d;
    words >> tag >> a >> b >> c >> d;
    lines[i] = tag + " " + b + " " + a + " " + c + " " + d;
    const std::string path = write_lines("inverted.msh", lines);
    const std::string message = error_of(path);
    EXPECT_NE(message.find(at_line(path, i)), std::string::npos) << message;
    EXPECT_NE(message.find("inverted"), std::string::npos) << message;
}

TEST(GmshErrors, EmptyAndGarbageFiles) {
    EXPECT_NE(error_of(write_lines("empty.msh", {})).find("empty file"), std::string::npos);
    EXPECT_NE(error_of(write_lines("garbage.msh", {"hello"})).find("expected '$MeshFormat'"),
              std::string::npos);
    EXPECT_NE(error_of(write_lines("version.msh", {"$MeshFormat", "2.2 0 8", "$EndMeshFormat"}))
                  .find("version"),
              std::string::npos);
}

TEST(Su2Errors, TruncatedUnknownTypeRangeMarkersInverted) {
    const auto lines = lines_of(test::mesh("mixed_box.su2"));
    std::size_t elements = 0, points = 0, markers = 0;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        // "elements" is the line before the first tetrahedron.
        if (elements == 0 && lines[i].rfind("10 ", 0) == 0 && i > 0) elements = i - 1;
        if (lines[i].rfind("NPOIN", 0) == 0) points = i;
        if (lines[i].rfind("NMARK", 0) == 0) markers = i;
    }
    ASSERT_GT(points, elements);
    {
        auto bad = lines;
        bad.resize(points + 3);
        const std::string path = write_lines("truncated.su2", bad);
        const std::string message = error_of(path);
        EXPECT_NE(message.find(path + ":"), std::string::npos) << message;
        EXPECT_NE(message.find("end of file"), std::string::npos) << message;
    }
    {
        auto bad = lines;
        bad[elements + 1] = "24 0 1 2 3 4 5 6 7 8 9";
        const std::string path = write_lines("unknown.su2", bad);
        const std::string message = error_of(path);
        EXPECT_NE(message.find(at_line(path, elements + 1)), std::string::npos) << message;
        EXPECT_NE(message.find("unsupported volume element type 24"), std::string::npos) << message;
    }
    {
        auto bad = lines;
        std::istringstream words(bad[elements + 1]);
        std::string type;
        words >> type;
        ASSERT_EQ(type, "10");
        bad[elements + 1] = "10 0 1 2 777777";
        const std::string path = write_lines("range.su2", bad);
        const std::string message = error_of(path);
        EXPECT_NE(message.find(at_line(path, elements + 1)), std::string::npos) << message;
        EXPECT_NE(message.find("out of range"), std::string::npos) << message;
    }
    {
        auto bad = lines;
        bad.resize(markers);
        const std::string path = write_lines("nomark.su2", bad);
        const std::string message = error_of(path);
        EXPECT_NE(message.find("no NMARK section"), std::string::npos) << message;
    }
    {
        auto bad = lines;
        std::istringstream words(bad[elements + 1]);
        std::string type, a, b, c, d;
        words >> type >> a >> b >> c >> d;
        bad[elements + 1] = type + " " + b + " " + a + " " + c + " " + d;
        const std::string path = write_lines("inverted.su2", bad);
        const std::string message = error_of(path);
        EXPECT_NE(message.find(at_line(path, elements + 1)), std::string::npos) << message;
        EXPECT_NE(message.find("inverted"), std::string::npos) << message;
    }
}

TEST(GmshErrors, BinaryTruncatedGivesByteOffset) {
    std::string content = read_whole_file(test::mesh("mixed_box.bin.msh"));
    content.resize(content.size() * 2 / 3);
    const std::string path = testing::TempDir() + "truncated.bin.msh";
    std::ofstream(path, std::ios::binary) << content;
    const std::string message = error_of(path);
    EXPECT_NE(message.find(path + ": byte offset"), std::string::npos) << message;
}
