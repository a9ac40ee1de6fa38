// The pseudo-time CFL number of a steady run: a linear ramp from cfl_start to cfl over
// cfl_ramp_iterations (the classic start) and, optionally, in the Newton-Krylov
// iterations, an adaptive CFL driven by the nonlinear residual from the value the ramp
// has reached at the first of them: pseudo-transient
// continuation in the manner of switched evolution relaxation (Mulder & van Leer 1985).
// The CFL number grows by a fixed factor after every iteration whose density residual
// fell, is cut after one whose residual rose, and stays within [cfl_min, cfl_max]; with
// cfl_stall_iterations N it is also cut after N iterations in a row whose residual did not
// fall but rose by less than the rise tolerance (a slow creep that one comparison calls
// level: at CFL 100 on the coarse missile the defect correction's residual grew 0.8 % per
// iteration from 5.8 orders for a thousand iterations, docs/performance.md session 23);
// with an implicit solve per iteration the iterations then approach Newton's method as the
// residual falls. LU-SGS iterations keep the ramp's CFL (one sweep pair is stable only
// up to a few tens).
#pragma once

namespace spinflex {

struct CflSettings {
    double start = 1.0;     // CFL of the first iteration
    double ramp_end = 10.0; // reached after ramp_iterations, kept by LU-SGS
    int ramp_iterations = 100;
    bool adaptive = false; // Newton-Krylov iterations adapt the CFL
    double minimum = 1.0;  // adaptive: bounds
    double maximum = 1000.0;
    double growth = 2.0; // adaptive: factor after a falling residual
    double cut = 0.5;    // adaptive: factor after a rising residual
    // adaptive: a residual that rose by less than this factor counts as level (the CFL
    // is kept): round-off and a frozen limiter's last moves change it by a few per cent.
    double rise_tolerance = 1.1;
    // adaptive: cut after this many iterations in a row counted level (0: never).
    int stall_iterations = 0;
};

class CflControl {
  public:
    explicit CflControl(const CflSettings& settings) : settings_(settings) {}
    // The CFL number of the coming iteration (iteration counted from the run's start;
    // newton: it is a Newton-Krylov step).
    double current(long long iteration, bool newton) const;
    // Told, after each iteration, the density residual (RMS, kg/(m^3 s)) of the state it
    // started from, which order it was of and whether the iteration was a Newton step.
    void observe(long long iteration, double residual, bool second_order, bool newton);
    // For restarts: the adaptive CFL number (0: not adapting yet), the last residual seen,
    // its order and the iterations counted level since the last change.
    double adaptive_value() const { return adapting_ ? cfl_ : 0.0; }
    double last_residual() const { return last_residual_; }
    bool last_second_order() const { return last_second_order_; }
    int level_iterations() const { return level_iterations_; }
    void restore(double cfl, double last_residual, bool last_second_order,
                 int level_iterations = 0);

  private:
    double ramp(long long iteration) const;
    bool adapts(bool newton) const { return settings_.adaptive && newton; }

    CflSettings settings_;
    bool adapting_ = false;
    double cfl_ = 0.0;
    double last_residual_ = 0.0;
    bool last_second_order_ = false;
    int level_iterations_ = 0; // in a row, since the last growth or cut
};

} // namespace spinflex
