// spinflex damping HISTORY.h5: frequencies and damping ratios of the dominant components
// of a coupled run's modal histories (matrix pencil), with the fit quality.
#include "app/commands.hpp"
#include "app/history_identification.hpp"
#include "core/error.hpp"
#include "io/hdf5_file.hpp"
#include "parallel/communicator.hpp"

#include <cstdio>
#include <limits>
#include <memory>

namespace spinflex::app {
namespace {

struct DampingOptions {
    std::string history, output;
    double from_s = 0.0, to_s = std::numeric_limits<double>::infinity();
    std::vector<int> modes;
    PencilSettings pencil;
};

int run_damping(const DampingOptions& options) {
    if (!Communicator::world().is_root()) return 0;
    if (options.to_s <= options.from_s)
        throw Error("damping: --to " + std::to_string(options.to_s) + " s is not after --from " +
                    std::to_string(options.from_s) + " s");
    const HistoryIdentification id = identify_history(options.history, options.from_s,
                                                      options.modes, options.pencil, options.to_s);
    const PencilFit& fit = id.fit;
    std::printf("%s: modes", options.history.c_str());
    for (int mode : id.modes)
        std::printf(" %d", mode);
    std::printf(", t = %.6g to %.6g s (%d samples, fitted every %.4g s), %d exponentials\n",
                id.from_s, id.to_s, id.samples, fit.time_step_s, fit.order);
    std::printf("  %-4s %14s %14s   amplitude per mode\n", "", "frequency Hz", "damping ratio");
    for (std::size_t i = 0; i < fit.components.size(); ++i) {
        const DampedComponent& c = fit.components[i];
        std::printf("  %-4zu %14.6f %14.6f  ", i + 1, c.frequency_hz, c.damping_ratio);
        for (double a : c.amplitudes)
            std::printf(" %11.4e", a);
        std::printf("\n");
    }
    std::printf("fit quality: RMS(fit - signal) / RMS(signal) = %.3e; singular values / largest:",
                fit.relative_residual);
    for (std::size_t k = 0; k < fit.singular_values.size() && k < 12; ++k)
        std::printf(" %.1e", fit.singular_values[k] / fit.singular_values[0]);
    std::printf("\n");
    if (!options.output.empty()) {
        const Hdf5File file(options.output, Hdf5Mode::create);
        std::vector<double> table;
        for (const DampedComponent& c : fit.components) {
            table.insert(table.end(), {c.frequency_hz, c.damping_ratio});
            table.insert(table.end(), c.amplitudes.begin(), c.amplitudes.end());
        }
        file.write<double>("/components", table, 2 + id.modes.size());
        file.write_attribute("/components", "columns",
                             std::string("frequency_hz,damping_ratio,amplitude of each mode"));
        file.write_attribute("/", "modes", std::vector<double>(id.modes.begin(), id.modes.end()));
        file.write_attribute("/", "from_s", id.from_s);
        file.write_attribute("/", "to_s", id.to_s);
        file.write_attribute("/", "relative_residual", fit.relative_residual);
        file.write_attribute("/", "history", options.history);
        std::printf("wrote %s\n", options.output.c_str());
    }
    return 0;
}

} // namespace

Runner add_damping_command(CLI::App& app) {
    auto options = std::make_shared<DampingOptions>();
    auto* command = app.add_subcommand(
        "damping",
        "Frequencies and damping ratios of a coupled run's modal history (matrix pencil)");
    command
        ->add_option("history", options->history, "History file of a coupled run (CASE_history.h5)")
        ->required()
        ->check(CLI::ExistingFile);
    command
        ->add_option("--from", options->from_s, "Use the samples from this time on, s (default 0)")
        ->check(CLI::NonNegativeNumber);
    command
        ->add_option("--to", options->to_s,
                     "Use the samples up to this time, s (default: the end of the run)")
        ->check(CLI::NonNegativeNumber);
    command->add_option("-o,--output", options->output, "Write the components to this HDF5 file");
    command->add_option("--modes", options->modes, "Mode numbers to use (default: all)")
        ->delimiter(',');
    command
        ->add_option("--order", options->pencil.order,
                     "Exponentials to fit (twice the components; default: from the singular "
                     "values)")
        ->check(CLI::NonNegativeNumber);
    command
        ->add_option("--threshold", options->pencil.threshold,
                     "Without --order: keep singular values above this fraction of the largest "
                     "(default 1e-3)")
        ->check(CLI::Range(1e-14, 1.0));
    return [options]() { return run_damping(*options); };
}

} // namespace spinflex::app
