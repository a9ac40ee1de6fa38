#include "io/xdmf_writer.hpp"

#include "core/error.hpp"

#include <fstream>

namespace spinflex {

void write_xdmf(const std::string& path, const std::string& h5, double time,
                const std::vector<XdmfGrid>& grids) {
    std::ofstream out(path);
    if (!out) throw Error(path + ": cannot write XDMF file");
    out.precision(17);
    out << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n";
    auto item = [&](long long rows, int columns, const char* type, const std::string& dataset) {
        out << "  <DataItem Dimensions=\"" << rows;
        if (columns > 1) out << ' ' << columns;
        out << "\" NumberType=\"" << type << "\" Precision=\"8\" Format=\"HDF\">" << h5 << ':'
            << dataset << "</DataItem>\n";
    };
    for (const XdmfGrid& grid : grids) {
        out << "<Grid Name=\"" << grid.name << "\" GridType=\"Uniform\">\n<Time Value=\"" << time
            << "\"/>\n";
        out << "<Topology TopologyType=\"Mixed\" NumberOfElements=\"" << grid.elements << "\">\n";
        item(grid.topology_length, 1, "Int", grid.topology_dataset);
        out << "</Topology>\n<Geometry GeometryType=\"XYZ\">\n";
        item(grid.nodes, 3, "Float", grid.nodes_dataset);
        out << "</Geometry>\n";
        for (const XdmfAttribute& attribute : grid.attributes) {
            out << "<Attribute Name=\"" << attribute.name << "\" AttributeType=\""
                << (attribute.components == 3 ? "Vector" : "Scalar") << "\" Center=\"Cell\">\n";
            item(grid.elements, attribute.components, "Float", attribute.dataset);
            out << "</Attribute>\n";
        }
        out << "</Grid>\n";
    }
    out << "</Domain>\n</Xdmf>\n";
    if (!out) throw Error(path + ": write failed");
}

} // namespace spinflex
