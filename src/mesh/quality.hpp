// Mesh statistics and checks for `spinflex info` and the tests: counts, marker areas,
// volumes, cell closure (sum of outward face area vectors), non-orthogonality and
// aspect ratio.
#pragma once

#include "mesh/mesh.hpp"

#include <array>
#include <string>
#include <vector>

namespace spinflex {

struct MarkerSummary {
    std::string name;
    Index face_count = 0;
    double area = 0.0; // m^2
};

struct MeshQuality {
    std::array<Index, cell_type_count> cells_by_type{};
    Index nodes = 0, interior_faces = 0, boundary_faces = 0;
    std::vector<MarkerSummary> markers;
    double total_volume = 0.0, min_volume = 0.0, max_volume = 0.0; // m^3
    Index min_volume_cell = 0;
    Index non_positive_cells = 0;
    // max over cells of |sum of outward area vectors| / sum of face areas
    double max_closure_error = 0.0;
    // angle (rad) between a face normal and the line joining the two cell centroids
    double max_non_orthogonality = 0.0, mean_non_orthogonality = 0.0;
    // face skewness: distance from the face centroid to where the line joining the two
    // cell centroids crosses the face plane, over the centroid distance
    double max_skewness = 0.0, mean_skewness = 0.0;
    // longest over shortest edge of a cell
    double max_aspect_ratio = 0.0, mean_aspect_ratio = 0.0;
};

// Owned cells only (on a distributed mesh the caller reduces over ranks).
MeshQuality assess(const Mesh& mesh);
std::string format_quality(const MeshQuality& quality);

// Relative closure error of one cell: |sum of outward area vectors| / sum of areas.
double closure_error(const Mesh& mesh, Index cell);
// Total area of the boundary faces whose marker is `name` or starts with `name_`
// (so "wall" covers "wall_body" and "wall_fins").
double marker_area(const Mesh& mesh, const std::string& name);
bool marker_matches(const std::string& marker, const std::string& name);

} // namespace spinflex
