// When a run stops early, and every rank agrees: on a stop signal (core/stop_signal) or
// before the wall-time limit (--max-wall-time) would cut the next iteration or step. The
// run loops call should_stop() between iterations or steps (collective: one small
// all-reduce), then write a checkpoint and end with exit code 4 (kStoppedExitCode).
#pragma once

#include "parallel/communicator.hpp"

#include <chrono>
#include <string>

namespace spinflex::app {

inline constexpr int kStoppedExitCode = 4; // stopped early with a checkpoint: restart it

// "--max-wall-time" text: seconds ("3600") or a scheduler's [H:]M:S ("1:00:00", "59:30");
// throws Error on anything else (or a time <= 0).
double parse_wall_time(const std::string& text);

class StopCheck {
  public:
    // max_wall_time_s <= 0: no limit. job_start: the limit counts from there.
    StopCheck(const Communicator& world, double max_wall_time_s,
              std::chrono::steady_clock::time_point job_start);

    // Collective. Empty to go on, else why the run stops ("SIGTERM received", "the wall-time
    // limit of 3600 s is near"). The limit stops a run when the time left is less than twice
    // the longest interval between calls seen so far (an iteration or step and its outputs)
    // plus a reserve for the final checkpoint and solution: 5 % of the limit, at least 0.5
    // s, at most 60 s.
    std::string should_stop();
    // Collective, for the sub-iterations of a step: a stop signal, or the limit closer than
    // the reserve (a step that took far longer than the ones before it).
    std::string should_stop_within_step() const;

  private:
    double reserve_s() const;
    std::string reason(long long code) const;
    const Communicator& world_;
    double max_wall_time_s_;
    std::chrono::steady_clock::time_point job_start_, last_call_;
    double longest_interval_s_ = 0.0;
};

} // namespace spinflex::app
