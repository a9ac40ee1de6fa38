// Second-order hybrid linear multistep (HLM) integration of x' = A x + B Q~, loosely
// coupled: one aerodynamic evaluation per physical step.
//   predictor  x^p_{n+1} = x_n + dt/2 (3 f_n - f_{n-1})        (Adams-Bashforth 2)
//   (the flow solver evaluates Q_{n+1} on the predicted shape)
//   corrector  (I - dt/2 A_{n+1}) x_{n+1} = x_n + dt/2 f_n + dt/2 B (Q_{n+1} + q_c)
//                                                              (trapezoidal rule)
// with f_n = A_n x_n + B (Q_n + q_c). On the first step f_{-1} = f_0 (an Euler
// predictor): its O(dt^2) error enters the corrector only through dt/2 B Q_{n+1}, so the
// step is still second-order accurate. The corrector alone is the trapezoidal rule, which
// keeps the quadratic energy (Jacobi integral) of the free gyroscopic system exactly.
// A_n follows the prescribed angular motion omega(t) (re-assembled when it changes).
#pragma once

#include "structure/state_space.hpp"

#include <functional>

namespace spinflex {

class HlmIntegrator {
  public:
    using MotionOfTime = std::function<AngularMotion(double time_s)>;

    struct Checkpoint {
        Eigen::VectorXd state, rate, previous_rate, force;
        double time_s = 0.0;
        long long step = 0;
        bool has_previous = false;
    };

    // x0 = [eta; eta'], Q0 the aerodynamic generalized force at t0.
    HlmIntegrator(AeroelasticEquations equations, double time_step_s, const Eigen::VectorXd& x0,
                  const Eigen::VectorXd& Q0, double t0 = 0.0, MotionOfTime motion = {});

    // x^p_{n+1}; call once per step, then correct() with Q evaluated on it.
    const Eigen::VectorXd& predict();
    void correct(const Eigen::VectorXd& Q_next);

    const Eigen::VectorXd& state() const { return x_; }
    Eigen::VectorXd displacements() const { return x_.head(equations_.modes()); }
    Eigen::VectorXd velocities() const { return x_.tail(equations_.modes()); }
    double time() const { return t_; }
    long long step() const { return step_; }
    double time_step() const { return dt_; }
    const AeroelasticEquations& equations() const { return equations_; }

    Checkpoint checkpoint() const;
    void restore(const Checkpoint& checkpoint);

  private:
    void update_motion(double time);
    AeroelasticEquations equations_;
    double dt_;
    MotionOfTime motion_;
    Eigen::VectorXd x_, f_, f_previous_, Q_, predicted_;
    double t_;
    long long step_ = 0;
    bool has_previous_ = false, predicted_ready_ = false;
};

} // namespace spinflex
