// spinflex run CONFIG: the main job. Reads and distributes the mesh (or reads a
// pre-partitioned file) and runs the case: a steady or unsteady flow, the coupled
// aeroelastic run (flow sections plus `structure` and `aeroelastic`), or, for a case with
// a mesh only, a parallel check of the mesh (partition, halo exchange, HDF5 + XDMF of the
// partition id and cell volume).
#include "app/commands.hpp"
#include "app/flow_run.hpp"
#include "app/stop_check.hpp"
#include "core/collective_error.hpp"
#include "core/yaml_config.hpp"
#include "flow/flow_config.hpp"
#include "io/field_writer.hpp"
#include "mesh/quality.hpp"
#include "parallel/communicator.hpp"
#include "partition/file_digest.hpp"
#include "partition/mesh_fingerprint.hpp"
#include "partition/partition_file.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace spinflex::app {
namespace {

struct RunConfig {
    std::string mesh, partition_file, output_directory, name, restart;
    int progress_every = 10, checkpoint_every = 200, fields_every = 0;
    bool flow = false;
    YAML::Node document; // the whole file, for the flow sections
};

RunConfig read_run_config(const std::string& path) {
    const ConfigSection root = ConfigSection::load(path);
    root.allow_only({"case", "mesh", "output", "restart", "gas", "freestream", "flutter",
                     "numerics", "boundaries", "time", "motion", "forces", "structure",
                     "aeroelastic"});
    RunConfig config;
    config.document = root.node();
    config.name = case_name(root, path);
    const ConfigSection mesh = root.section("mesh");
    mesh.allow_only({"file", "partition_file"});
    config.mesh = mesh.file_path("file");
    if (mesh.has("partition_file")) config.partition_file = mesh.file_path("partition_file");
    const ConfigSection output = root.section("output");
    output.allow_only({"directory", "progress_every", "checkpoint_every", "fields_every"});
    config.output_directory = output.file_path("directory");
    config.progress_every = output.count("progress_every", 10, 1);
    config.checkpoint_every = output.count("checkpoint_every", 200, 0);
    config.fields_every = output.count("fields_every", 0, 0);
    if (root.has("restart")) {
        const ConfigSection restart = root.section("restart");
        restart.allow_only({"file"});
        config.restart = restart.file_path("file");
    }
    config.flow = has_flow_sections(root);
    return config;
}

// A partition file replaces the mesh file: it must have been made from this case's
// mesh.file (its recorded digest of the file's bytes), else the run would use another mesh.
void check_partition_source(const Communicator& world, const RunConfig& config) {
    std::string problem;
    if (world.is_root()) {
        try {
            const std::string recorded = partition_file_source_digest(config.partition_file);
            const std::string actual = file_digest(config.mesh);
            if (!recorded.empty() && recorded != actual)
                problem = config.partition_file + " was made from another mesh than mesh.file " +
                          config.mesh + " (digest " + recorded + "; the file has " + actual +
                          "): partition this mesh again (spinflex partition)";
        } catch (const Error& error) {
            problem = error.what();
        }
    }
    world.broadcast(problem);
    if (!problem.empty()) throw CollectiveError(problem);
}

void log(const Communicator& world, const char* format, auto... values) {
    if (!world.is_root()) return;
    std::printf(format, values...);
    std::fflush(stdout);
}

// restart_override: a checkpoint given on the command line (--restart) replaces the case's
// `restart.file`, so a stopped run is continued without editing its case file.
struct RunOptions {
    std::string config, restart, max_wall_time;
    bool require_convergence = false;
};

int run(const RunOptions& options) {
    const std::string& config_path = options.config;
    const std::string& restart_override = options.restart;
    const Communicator world = Communicator::world();
    const auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    RunConfig config;
    double max_wall_time_s = 0.0;
    try {
        config = read_run_config(config_path);
        if (!restart_override.empty()) {
            if (!std::filesystem::is_regular_file(restart_override))
                throw Error("--restart " + restart_override + ": no such file");
            config.restart = restart_override;
        }
        if (!options.max_wall_time.empty())
            max_wall_time_s = parse_wall_time(options.max_wall_time);
    } catch (const Error& error) {
        throw CollectiveError(error.what()); // every rank reads the same file
    }
    log(world, "[%8.2f s] case %s on %d rank(s)\n", elapsed(), config.name.c_str(), world.size());
    if (!config.partition_file.empty()) check_partition_source(world, config);
    PartitionReport report;
    DistributionTimes times;
    DistributedMesh distributed = config.partition_file.empty()
                                      ? distribute_mesh(world, config.mesh, &report, &times)
                                      : read_partition_file(world, config.partition_file, &times);
    const Mesh& mesh = distributed.mesh;
    if (config.flow) {
        const std::string fingerprint = mesh_fingerprint(world, distributed);
        if (config.partition_file.empty())
            log(world,
                "[%8.2f s] read %s (%lld cells, fingerprint %s), partitioned: edge cut %lld, "
                "imbalance %.3f (read %.2f s, METIS %.2f s, split %.2f s, send %.2f s, local "
                "meshes %.2f s)\n",
                elapsed(), config.mesh.c_str(), (long long)distributed.global_cell_count,
                fingerprint.c_str(), report.edge_cut, report.load_imbalance, times.read,
                times.partition, times.split, times.send, times.build);
        else
            log(world,
                "[%8.2f s] read partition file %s (%lld cells, fingerprint %s; read %.2f s, local "
                "meshes %.2f s)\n",
                elapsed(), config.partition_file.c_str(), (long long)distributed.global_cell_count,
                fingerprint.c_str(), times.read, times.build);
        FlowRunPaths paths{config.name,
                           config.output_directory,
                           config.restart,
                           config.progress_every,
                           config.checkpoint_every,
                           config.fields_every,
                           make_provenance(config_path, fingerprint),
                           start,
                           max_wall_time_s,
                           options.require_convergence};
        return run_flow(world, distributed, ConfigSection(config.document, config_path, ""), paths);
    }
    if (config.partition_file.empty())
        log(world, "[%8.2f s] read %s, partitioned: edge cut %lld, imbalance %.3f\n", elapsed(),
            config.mesh.c_str(), report.edge_cut, report.load_imbalance);
    else
        log(world, "[%8.2f s] read partition file %s\n", elapsed(), config.partition_file.c_str());

    const MeshQuality quality = assess(mesh);
    const long long owned = world.sum((long long)mesh.owned_cell_count);
    const double volume = world.sum(quality.total_volume);
    const double min_volume = world.min(quality.min_volume);
    const double closure = world.max(quality.max_closure_error);
    log(world,
        "[%8.2f s] mesh check: %lld cells (%lld in file), volume %.9e m^3, min cell %.3e m^3, "
        "closure %.1e\n",
        elapsed(), owned, (long long)distributed.global_cell_count, volume, min_volume, closure);
    if (owned != distributed.global_cell_count || min_volume <= 0.0 || closure > 1e-12)
        throw CollectiveError("mesh check failed (cells owned twice or not at all, non-positive "
                              "volume or open cell)");

    // Halo check: each ghost must receive its owner's value (the global id).
    std::vector<double> ids(mesh.cell_count(), -1.0);
    for (Index c = 0; c < mesh.owned_cell_count; ++c)
        ids[c] = double(mesh.cell_global_ids[c]);
    distributed.cell_halo.exchange(ids, 1);
    long long wrong = 0;
    for (Index c = 0; c < mesh.cell_count(); ++c)
        wrong += ids[c] != double(mesh.cell_global_ids[c]);
    wrong = world.sum(wrong);
    const long long ghosts = world.sum((long long)distributed.cell_halo.ghost_count());
    log(world, "[%8.2f s] halo exchange: %lld ghost cells, %lld wrong\n", elapsed(), ghosts, wrong);
    if (wrong != 0) throw CollectiveError("halo exchange delivered wrong values");

    std::filesystem::create_directories(config.output_directory);
    const std::string output =
        (std::filesystem::path(config.output_directory) / (config.name + ".h5")).string();
    std::vector<double> rank(mesh.cell_count(), double(world.rank()));
    write_solution(
        world, distributed, output,
        {{"partition", rank, 1}, {"volume", mesh.cell_volume, 1}, {"global_id", ids, 1}});
    log(world, "[%8.2f s] wrote %s and %s\n", elapsed(), output.c_str(),
        xdmf_path_for(output).c_str());
    return 0;
}

} // namespace

Runner add_run_command(CLI::App& app) {
    auto options = std::make_shared<RunOptions>();
    auto* command = app.add_subcommand(
        "run", "Run a case from its YAML configuration (use under mpirun). Exit codes: 0 done, 1 "
               "error, 2 bad command line, 3 not converged (with --require-convergence), 4 "
               "stopped early by SIGTERM/SIGINT/SIGUSR1 or --max-wall-time with a checkpoint");
    command->add_option("config", options->config, "Case configuration file (.yaml)")->required();
    command->add_option("--restart", options->restart,
                        "Continue from this checkpoint (replaces the case's restart.file); e.g. "
                        "OUTPUT/CASE_checkpoint.h5 to resume a stopped run");
    command->add_option("--max-wall-time", options->max_wall_time,
                        "Stop with a checkpoint (exit 4) before this much time has passed since "
                        "the start: seconds or [H:]M:S; give the allocation's limit");
    command->add_flag("--require-convergence", options->require_convergence,
                      "A steady run that ends at time.max_iterations short of "
                      "time.residual_drop_orders exits 3 (else 0, with a NOT converged line)");
    return [options]() { return run(*options); };
}

} // namespace spinflex::app
