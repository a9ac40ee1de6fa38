#include "app/stop_check.hpp"

#include "core/error.hpp"
#include "core/stop_signal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace spinflex::app {

namespace {
constexpr long long kWallLimitCode = 1000; // above every signal number
}

double parse_wall_time(const std::string& text) {
    double seconds = 0.0;
    std::size_t begin = 0;
    int fields = 0;
    while (true) {
        const std::size_t end = text.find(':', begin);
        const std::string field = text.substr(begin, end - begin);
        std::size_t used = 0;
        double value = -1.0;
        try {
            value = std::stod(field, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (field.empty() || used != field.size() || !(value >= 0.0) || ++fields > 3)
            throw Error("--max-wall-time '" + text +
                        "': expected seconds (3600) or [H:]M:S (1:00:00)");
        seconds = seconds * 60.0 + value;
        if (end == std::string::npos) break;
        begin = end + 1;
    }
    if (!(seconds > 0.0) || !std::isfinite(seconds))
        throw Error("--max-wall-time '" + text + "': must be a positive time");
    return seconds;
}

StopCheck::StopCheck(const Communicator& world, double max_wall_time_s,
                     std::chrono::steady_clock::time_point job_start)
    : world_(world), max_wall_time_s_(max_wall_time_s), job_start_(job_start),
      last_call_(std::chrono::steady_clock::now()) {}

double StopCheck::reserve_s() const {
    // For the checkpoint and solution still to be written: 5 % of the limit, at least 0.5
    // s (a loaded machine's scheduling and a small write took 0.16 s after a 3 s limit's
    // decision), at most 60 s.
    return std::min(60.0, std::max(0.5, 0.05 * max_wall_time_s_));
}

std::string StopCheck::should_stop() {
    const auto now = std::chrono::steady_clock::now();
    const double interval = std::chrono::duration<double>(now - last_call_).count();
    longest_interval_s_ = std::max(longest_interval_s_, interval);
    last_call_ = now;
    long long code = received_stop_signal();
    if (max_wall_time_s_ > 0.0) {
        const double elapsed = std::chrono::duration<double>(now - job_start_).count();
        if (elapsed + 2.0 * longest_interval_s_ + reserve_s() > max_wall_time_s_)
            code = kWallLimitCode;
    }
    // The ranks' clocks and signals differ: the largest code decides for all.
    return reason(world_.max(code));
}

std::string StopCheck::should_stop_within_step() const {
    long long code = received_stop_signal();
    if (max_wall_time_s_ > 0.0) {
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - job_start_).count();
        if (elapsed + reserve_s() > max_wall_time_s_) code = kWallLimitCode;
    }
    return reason(world_.max(code));
}

std::string StopCheck::reason(long long code) const {
    if (code == 0) return "";
    if (code == kWallLimitCode) {
        char text[96];
        std::snprintf(text, sizeof text, "the wall-time limit (--max-wall-time %.0f s) is near",
                      max_wall_time_s_);
        return text;
    }
    return std::string(stop_signal_name(int(code))) + " received";
}

} // namespace spinflex::app
