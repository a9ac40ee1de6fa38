#include "app/run_outputs.hpp"

#include "core/collective_error.hpp"
#include "core/process_memory.hpp"
#include "flow/freestream_similarity.hpp"
#include "io/field_writer.hpp"

#include <cctype>
#include <cmath>
#include <filesystem>

namespace spinflex::app {

std::string FlowRunPaths::path(const std::string& suffix) const {
    return (std::filesystem::path(output_directory) / (name + suffix)).string();
}

namespace {
Coefficients scaled(const Eigen::Vector3d& force, const Eigen::Vector3d& moment, double qs,
                    double length) {
    return {force.x() / qs,
            force.y() / qs,
            force.z() / qs,
            moment.x() / (qs * length),
            moment.y() / (qs * length),
            moment.z() / (qs * length)};
}
} // namespace

WindCoefficients wind_axes(const Coefficients& c, const Vec3& velocity) {
    const double speed = norm(velocity);
    if (!(speed > 0.0)) return {};
    const Vec3 drag = velocity * (1.0 / speed);
    Vec3 lift = Vec3{0.0, 0.0, 1.0} - drag * drag.z;
    const double size = norm(lift);
    if (size > 0.0) lift = lift * (1.0 / size);
    const Vec3 force{c.cx, c.cy, c.cz};
    return {dot(force, lift), dot(force, drag)};
}

FrameCoefficients coefficients(FlowSolver& solver, const ForceSettings& forces,
                               const Eigen::Matrix3d& T, const Vec3& reference_now,
                               FlowSolver::Surface which) {
    const ForceReport f = solver.forces(forces.marker, reference_now, which);
    const double qs = solver.dynamic_pressure() * forces.reference_area_m2;
    const Eigen::Vector3d force(f.force_N.x, f.force_N.y, f.force_N.z);
    const Eigen::Vector3d moment(f.moment_Nm.x, f.moment_Nm.y, f.moment_Nm.z);
    const double length = forces.reference_length_m;
    return {scaled(force, moment, qs, length),
            scaled(T.transpose() * force, T.transpose() * moment, qs, length)};
}

Coefficients coefficients(FlowSolver& solver, const ForceSettings& forces,
                          FlowSolver::Surface which) {
    return coefficients(solver, forces, Eigen::Matrix3d::Identity(), forces.reference_point_m,
                        which)
        .inertial;
}

std::vector<double> freestream_record(const FlowCase& flow_case) {
    const Primitive& q = flow_case.flow.freestream;
    return {q.density, q.velocity.x, q.velocity.y, q.velocity.z, q.pressure};
}

bool fit_to_freestream(std::vector<double>& state, const std::vector<double>& recorded,
                       const FlowCase& flow_case, bool allow_rescale, const std::string& path) {
    if (recorded.size() != 5) return false;
    const Primitive from{recorded[0], {recorded[1], recorded[2], recorded[3]}, recorded[4]};
    const Primitive& to = flow_case.flow.freestream;
    const std::vector<double> now = freestream_record(flow_case);
    bool same = true;
    for (int k = 0; k < 5; ++k)
        same = same && std::abs(now[k] - recorded[k]) <=
                           1e-12 * (std::abs(recorded[k]) + std::abs(recorded[0]) + 1e-300);
    if (same) return false;
    const GasModel& gas = flow_case.flow.gas;
    std::string why = similarity_mismatch(from, to, gas);
    if (why.empty() && !allow_rescale)
        why = "an unsteady run continues with its own free stream (rho " +
              std::to_string(recorded[0]) + " kg/m^3, p " + std::to_string(recorded[4]) +
              " Pa), not a rescaled one";
    if (!why.empty()) throw CollectiveError(path + ": " + why);
    rescale_to_freestream(state, from, to, gas);
    return true;
}

std::string case_name(const ConfigSection& root, const std::string& config_path) {
    const std::string name = root.text("case", std::filesystem::path(config_path).stem().string());
    bool valid = !name.empty() && name.front() != '.';
    for (const char c : name)
        valid = valid &&
                (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.');
    if (!valid)
        root.fail("case", "'" + name +
                              "' is not a case name (it names the output files: letters, digits, "
                              "'_', '-', '.', not starting with '.')");
    return name;
}

void check_restart_state(const FlowSolver& solver, const std::string& path) {
    try {
        solver.check_state();
    } catch (const FlowDivergence& error) {
        std::string what = error.what();
        const std::string diverged = "the flow diverged: ";
        if (what.rfind(diverged, 0) == 0) what = what.substr(diverged.size());
        what = what.substr(0, what.find(" (limits")); // (the advice is for a running solver)
        throw CollectiveError(path + ": the restart state is not a physical flow: " + what);
    }
}

FileWriteReport write_fields(const Communicator& world, const DistributedMesh& mesh,
                             FlowSolver& solver, const std::string& path, double time,
                             const Provenance& provenance) {
    const Mesh& m = mesh.mesh;
    const std::vector<double>& state = std::as_const(solver).state();
    std::vector<double> density(m.cell_count()), velocity(std::size_t(m.cell_count()) * 3),
        pressure(m.cell_count()), mach(m.cell_count());
    for (Index c = 0; c < m.cell_count(); ++c) {
        const Primitive q = primitive(&state[std::size_t(c) * 5], solver.settings().gas);
        density[c] = q.density, pressure[c] = q.pressure;
        velocity[3 * c] = q.velocity.x, velocity[3 * c + 1] = q.velocity.y,
                     velocity[3 * c + 2] = q.velocity.z;
        mach[c] = norm(q.velocity) / sound_speed(q, solver.settings().gas);
    }
    const std::vector<double> cp = solver.pressure_coefficients();
    return write_solution(world, mesh, path,
                          {{"density", density, 1},
                           {"velocity", velocity, 3},
                           {"pressure", pressure, 1},
                           {"mach", mach, 1}},
                          {{"pressure_coefficient", cp, 1}}, time, &provenance);
}

void log_peak_memory(const RunLog& log, const Communicator& world, const Mesh& mesh) {
    const long long peak = (long long)peak_resident_bytes();
    const long long largest = world.max(peak);
    // The owned cells of the rank with that peak (of several, the one with the most cells).
    const long long cells = world.max(peak == largest ? (long long)mesh.owned_cell_count : 0LL);
    const double all = double(world.sum(peak));
    log("[%8.2f s] peak memory %.0f MB on the largest rank (%.2f KB per owned cell), %.2f GB in "
        "all\n",
        log.elapsed(), double(largest) / 1e6,
        cells > 0 ? double(largest) / double(cells) / 1e3 : 0.0, all / 1e9);
}

std::string describe(const ResidualPeak& peak) {
    char text[320];
    std::snprintf(text, sizeof text,
                  "the largest density residual %.3g kg/(m^3 s) (%.3g times the RMS) is in cell "
                  "%lld at (%.4f, %.4f, %.4f) m: density %.4g kg/m^3, pressure %.4g Pa, Mach %.4g",
                  peak.density_residual,
                  peak.density_rms > 0 ? peak.density_residual / peak.density_rms : 0.0,
                  (long long)peak.cell + 1, peak.location.x, peak.location.y, peak.location.z,
                  peak.density, peak.pressure, peak.mach);
    return text;
}

} // namespace spinflex::app
