#include "mesh/quality.hpp"

#include "core/constants.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace spinflex {

bool marker_matches(const std::string& marker, const std::string& name) {
    return marker == name ||
           (marker.size() > name.size() && marker.compare(0, name.size(), name) == 0 &&
            marker[name.size()] == '_');
}

double marker_area(const Mesh& mesh, const std::string& name) {
    double area = 0.0;
    for (Index f = mesh.interior_face_count; f < mesh.face_count(); ++f)
        if (mesh.face_owner[f] < mesh.owned_cell_count &&
            marker_matches(mesh.marker_names[mesh.face_marker[f]], name))
            area += norm(mesh.face_area_vector[f]);
    return area;
}

double closure_error(const Mesh& mesh, Index cell) {
    Vec3 sum;
    double total = 0.0;
    for (Index f : mesh.faces_of_cell(cell)) {
        const Vec3& s = mesh.face_area_vector[f];
        sum += mesh.face_owner[f] == cell ? s : -s;
        total += norm(s);
    }
    return norm(sum) / total;
}

namespace {

double aspect_ratio(const Mesh& mesh, Index cell) {
    double shortest = std::numeric_limits<double>::max(), longest = 0.0;
    const auto type = mesh.cell_types[cell];
    const auto nodes = mesh.nodes_of_cell(cell);
    for (const LocalFace& face : local_faces(type))
        for (int i = 0; i < face.node_count; ++i) {
            const double length = norm(mesh.nodes[nodes[face.nodes[i]]] -
                                       mesh.nodes[nodes[face.nodes[(i + 1) % face.node_count]]]);
            shortest = std::min(shortest, length);
            longest = std::max(longest, length);
        }
    return shortest > 0.0 ? longest / shortest : std::numeric_limits<double>::infinity();
}

} // namespace

MeshQuality assess(const Mesh& mesh) {
    MeshQuality q;
    const Index cells = mesh.owned_cell_count;
    q.nodes = mesh.node_count();
    q.min_volume = std::numeric_limits<double>::max();
    q.max_volume = -std::numeric_limits<double>::max();
    double aspect_sum = 0.0;
    for (Index c = 0; c < cells; ++c) {
        ++q.cells_by_type[int(mesh.cell_types[c])];
        const double v = mesh.cell_volume[c];
        q.total_volume += v;
        if (v < q.min_volume) q.min_volume = v, q.min_volume_cell = c;
        q.max_volume = std::max(q.max_volume, v);
        if (v <= 0.0) ++q.non_positive_cells;
        q.max_closure_error = std::max(q.max_closure_error, closure_error(mesh, c));
        const double aspect = aspect_ratio(mesh, c);
        q.max_aspect_ratio = std::max(q.max_aspect_ratio, aspect);
        aspect_sum += aspect;
    }
    q.mean_aspect_ratio = cells > 0 ? aspect_sum / cells : 0.0;
    double angle_sum = 0.0, skew_sum = 0.0;
    for (Index f = 0; f < mesh.interior_face_count; ++f) {
        ++q.interior_faces;
        const Vec3 d =
            mesh.cell_centroid[mesh.face_neighbour[f]] - mesh.cell_centroid[mesh.face_owner[f]];
        const Vec3& s = mesh.face_area_vector[f];
        const double cosine = std::clamp(dot(d, s) / (norm(d) * norm(s)), -1.0, 1.0);
        const double angle = std::acos(cosine);
        q.max_non_orthogonality = std::max(q.max_non_orthogonality, angle);
        angle_sum += angle;
        const Vec3& owner = mesh.cell_centroid[mesh.face_owner[f]];
        const double along = dot(s, mesh.face_centroid[f] - owner) / dot(s, d);
        const double skewness = norm(mesh.face_centroid[f] - (owner + d * along)) / norm(d);
        q.max_skewness = std::max(q.max_skewness, skewness);
        skew_sum += skewness;
    }
    q.mean_non_orthogonality = q.interior_faces > 0 ? angle_sum / q.interior_faces : 0.0;
    q.mean_skewness = q.interior_faces > 0 ? skew_sum / q.interior_faces : 0.0;
    q.markers.resize(mesh.marker_names.size());
    for (std::size_t m = 0; m < mesh.marker_names.size(); ++m)
        q.markers[m].name = mesh.marker_names[m];
    for (Index f = mesh.interior_face_count; f < mesh.face_count(); ++f) {
        if (mesh.face_owner[f] >= cells) continue;
        ++q.boundary_faces;
        MarkerSummary& marker = q.markers[mesh.face_marker[f]];
        ++marker.face_count;
        marker.area += norm(mesh.face_area_vector[f]);
    }
    return q;
}

std::string format_quality(const MeshQuality& q) {
    std::string out;
    char line[256];
    auto add = [&](const char* format, auto... values) {
        std::snprintf(line, sizeof line, format, values...);
        out += line;
    };
    Index total = 0;
    for (Index count : q.cells_by_type)
        total += count;
    add("cells            %d\n", total);
    for (int t = 0; t < cell_type_count; ++t)
        if (q.cells_by_type[t] > 0)
            add("  %-14s %d\n", std::string(name(CellType(t))).c_str(), q.cells_by_type[t]);
    add("nodes            %d\n", q.nodes);
    add("faces            %d interior, %d boundary\n", q.interior_faces, q.boundary_faces);
    add("markers          %zu\n", q.markers.size());
    for (const MarkerSummary& marker : q.markers)
        add("  %-20s %8d faces  area %.6e m^2\n", marker.name.c_str(), marker.face_count,
            marker.area);
    add("volume           total %.9e m^3, min %.3e (cell %d), max %.3e\n", q.total_volume,
        q.min_volume, q.min_volume_cell + 1, q.max_volume);
    add("non-positive     %d cells %s\n", q.non_positive_cells,
        q.non_positive_cells ? "FAILED" : "ok");
    add("closure          max |sum S|/sum|S| = %.2e %s\n", q.max_closure_error,
        q.max_closure_error < 1e-12 ? "ok" : "FAILED");
    add("non-orthogonality max %.1f deg, mean %.1f deg\n",
        q.max_non_orthogonality * 180.0 / constants::pi,
        q.mean_non_orthogonality * 180.0 / constants::pi);
    add("face skewness    max %.2f, mean %.3f\n", q.max_skewness, q.mean_skewness);
    add("aspect ratio     max %.1f, mean %.2f\n", q.max_aspect_ratio, q.mean_aspect_ratio);
    return out;
}

} // namespace spinflex
