// What steady and unsteady runs write and print alike: force and moment coefficients
// (inertial frame, and the body frame of a moving body), the solution file (HDF5 + XDMF
// with the cell fields and Cp on the boundary) and the output paths of a case.
#pragma once

#include "core/yaml_config.hpp"
#include "flow/flow_config.hpp"
#include "io/collective_write.hpp"
#include "io/provenance.hpp"

#include <Eigen/Dense>

#include <chrono>
#include <cstdio>

#include <string>

namespace spinflex::app {

struct FlowRunPaths {
    std::string name, output_directory, restart_file;
    int progress_every = 10, checkpoint_every = 200;
    int fields_every = 0; // unsteady: surface snapshots every this many steps (0: none)
    Provenance provenance;
    std::chrono::steady_clock::time_point job_start = std::chrono::steady_clock::now();
    double max_wall_time_s = 0.0;     // stop with a checkpoint before this (0: no limit)
    bool require_convergence = false; // a steady run short of its target exits 3 (else 0)
    std::string path(const std::string& suffix) const; // output_directory/name + suffix
};

// The progress lines of a run: printed by rank 0 (flushed at once), "[seconds since the
// job started] ...".
class RunLog {
  public:
    RunLog(const Communicator& world, std::chrono::steady_clock::time_point start)
        : world_(world), start_(start) {}
    template <class... Values> void operator()(const char* format, Values... values) const {
        if (!world_.is_root()) return;
        std::printf(format, values...);
        std::fflush(stdout);
    }
    double elapsed() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    }

  private:
    const Communicator& world_;
    std::chrono::steady_clock::time_point start_;
};

struct Coefficients {
    double cx = 0, cy = 0, cz = 0, cmx = 0, cmy = 0, cmz = 0;
};

// Lift and drag coefficients (wind axes) of inertial-frame force coefficients: drag along
// the free stream's velocity, lift along the part of the inertial z axis normal to it (for
// angle of attack alpha and sideslip beta: CD = (cos a cos b, sin b, sin a cos b) . C).
struct WindCoefficients {
    double cl = 0, cd = 0;
};
WindCoefficients wind_axes(const Coefficients& inertial, const Vec3& freestream_velocity);
struct FrameCoefficients {
    Coefficients inertial, body;
};

// From the wall-face pressure (collective). body_to_inertial: T_BI of the body now; the
// reference point is given in the body frame and moves with the rigid motion
// (reference_now: where it is now, inertial).
FrameCoefficients coefficients(FlowSolver& solver, const ForceSettings& forces,
                               const Eigen::Matrix3d& body_to_inertial, const Vec3& reference_now,
                               FlowSolver::Surface which = FlowSolver::Surface::current);
// A fixed body.
Coefficients coefficients(FlowSolver& solver, const ForceSettings& forces,
                          FlowSolver::Surface which = FlowSolver::Surface::current);

// The free stream as a checkpoint records it (rho, velocity, p).
std::vector<double> freestream_record(const FlowCase& flow_case);
// Fits a restart's flow state to this case's free stream: the same, or (allow_rescale: a
// steady flow starting another run) the same Mach number and direction rescaled; else a
// CollectiveError naming both. A checkpoint without a recorded free stream is taken as it
// is. Returns true when the state was rescaled.
bool fit_to_freestream(std::vector<double>& state, const std::vector<double>& recorded,
                       const FlowCase& flow_case, bool allow_rescale, const std::string& path);

// The case's name (`case`, else the file's stem): it names the output files, so it must
// be a file name, not a path: letters, digits, '_', '-', '.', not starting with '.'. Throws
// Error (file:line) otherwise.
std::string case_name(const ConfigSection& root, const std::string& config_path);

// A restart's flow state must be physical (FlowSolver::check_state): else a
// CollectiveError naming the file and the first bad cell. Collective.
void check_restart_state(const FlowSolver& solver, const std::string& path);

FileWriteReport write_fields(const Communicator& world, const DistributedMesh& mesh,
                             FlowSolver& solver, const std::string& path, double time,
                             const Provenance& provenance);

// Logs the run's memory so far (collective): the largest rank's peak resident set, per
// owned cell of that rank, and the sum over ranks, e.g. "[ 10.26 s] peak memory 1313 MB on
// the largest rank (2.33 KB per owned cell), 2.62 GB in all".
void log_peak_memory(const RunLog& log, const Communicator& world, const Mesh& mesh);

// "the largest density residual 3.2e+04 kg/(m^3 s) (40 times the RMS) is in cell 11748 at
// (4.7480, -0.0330, -0.0540) m: density 0.003 kg/m^3, pressure 0.036 Pa, Mach 140" (cells
// 1-based, as in the divergence message): where an unconverged run's residual sits.
std::string describe(const ResidualPeak& peak);

} // namespace spinflex::app
