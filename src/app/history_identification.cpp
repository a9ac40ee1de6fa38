#include "app/history_identification.hpp"

#include "core/error.hpp"
#include "io/hdf5_file.hpp"
#include "io/time_history.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace spinflex::app {

HistoryIdentification identify_history(const std::string& path, double from_s,
                                       const std::vector<int>& modes,
                                       const PencilSettings& settings, double to_s) {
    const Hdf5File file(path, Hdf5Mode::read);
    if (!file.exists("/modal/displacement"))
        throw Error(path + ": no /modal/displacement (the history of a coupled run is needed)");
    std::size_t columns = 0, modal_columns = 0;
    const std::vector<double> history = read_history(file, "/history", columns);
    const std::vector<double> eta = read_history(file, "/modal/displacement", modal_columns);
    std::stringstream names(file.read_string_attribute("/history", "columns"));
    std::vector<std::string> column_names;
    for (std::string name; std::getline(names, name, ',');)
        column_names.push_back(name);
    const auto time_column = std::find(column_names.begin(), column_names.end(), "time");
    if (time_column == column_names.end()) throw Error(path + ": /history has no time column");
    const std::size_t t_index = std::size_t(time_column - column_names.begin());
    const std::size_t rows = history.size() / columns;
    const std::vector<double> numbers = file.read_double_attributes("/modal", "mode_numbers");

    HistoryIdentification result;
    std::vector<std::size_t> channels;
    for (std::size_t j = 0; j < numbers.size(); ++j)
        if (modes.empty() ||
            std::find(modes.begin(), modes.end(), int(numbers[j])) != modes.end()) {
            channels.push_back(j);
            result.modes.push_back(int(numbers[j]));
        }
    for (int mode : modes)
        if (std::find(result.modes.begin(), result.modes.end(), mode) == result.modes.end())
            throw Error(path + ": the run has no mode " + std::to_string(mode));
    std::size_t first = 0;
    while (first < rows && history[first * columns + t_index] < from_s - 1e-12)
        ++first;
    std::size_t end = first; // one past the last sample used
    while (end < rows && history[end * columns + t_index] <= to_s + 1e-12)
        ++end;
    const std::size_t count = end - first;
    if (count < 16) {
        std::ostringstream window;
        window << count << " samples from t = " << from_s << " s";
        if (std::isfinite(to_s)) window << " to " << to_s << " s";
        throw Error(path + ": " + window.str() + "; at least 16 are needed");
    }
    const double dt =
        (history[(end - 1) * columns + t_index] - history[first * columns + t_index]) /
        double(count - 1);
    Eigen::MatrixXd samples(Eigen::Index(channels.size()), Eigen::Index(count));
    for (std::size_t c = 0; c < channels.size(); ++c)
        for (std::size_t k = 0; k < count; ++k)
            samples(Eigen::Index(c), Eigen::Index(k)) =
                eta[(first + k) * modal_columns + channels[c]];
    result.fit = matrix_pencil(samples, dt, settings);
    result.from_s = history[first * columns + t_index];
    result.to_s = history[(end - 1) * columns + t_index];
    result.samples = int(count);
    return result;
}

} // namespace spinflex::app
