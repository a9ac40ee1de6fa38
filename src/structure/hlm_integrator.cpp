#include "structure/hlm_integrator.hpp"

#include "core/error.hpp"

namespace spinflex {

HlmIntegrator::HlmIntegrator(AeroelasticEquations equations, double dt, const Eigen::VectorXd& x0,
                             const Eigen::VectorXd& Q0, double t0, MotionOfTime motion)
    : equations_(std::move(equations)), dt_(dt), motion_(std::move(motion)), x_(x0), Q_(Q0),
      t_(t0) {
    if (!(dt > 0)) throw Error("HLM integrator: time step must be positive");
    if (x0.size() != equations_.states() || Q0.size() != equations_.modes())
        throw Error("HLM integrator: state or force of wrong size");
    update_motion(t_);
    f_ = equations_.rate(x_, Q_);
}

void HlmIntegrator::update_motion(double time) {
    if (motion_) equations_.set_motion(motion_(time));
}

const Eigen::VectorXd& HlmIntegrator::predict() {
    const Eigen::VectorXd& previous = has_previous_ ? f_previous_ : f_;
    predicted_ = x_ + 0.5 * dt_ * (3.0 * f_ - previous);
    predicted_ready_ = true;
    return predicted_;
}

void HlmIntegrator::correct(const Eigen::VectorXd& Q_next) {
    if (!predicted_ready_) throw Error("HLM integrator: correct() without predict()");
    if (Q_next.size() != equations_.modes()) throw Error("HLM integrator: force of wrong size");
    const double t_next = t_ + dt_;
    update_motion(t_next);
    const int n = equations_.states();
    const Eigen::MatrixXd left = Eigen::MatrixXd::Identity(n, n) - 0.5 * dt_ * equations_.A();
    const Eigen::VectorXd right =
        x_ + 0.5 * dt_ * f_ +
        0.5 * dt_ * equations_.B() * (Q_next + equations_.centrifugal_force());
    x_ = left.partialPivLu().solve(right);
    f_previous_ = f_;
    has_previous_ = true;
    Q_ = Q_next;
    f_ = equations_.rate(x_, Q_);
    t_ = t_next;
    ++step_;
    predicted_ready_ = false;
}

HlmIntegrator::Checkpoint HlmIntegrator::checkpoint() const {
    return {x_, f_, has_previous_ ? f_previous_ : f_, Q_, t_, step_, has_previous_};
}

void HlmIntegrator::restore(const Checkpoint& c) {
    x_ = c.state;
    f_ = c.rate;
    f_previous_ = c.previous_rate;
    Q_ = c.force;
    t_ = c.time_s;
    step_ = c.step;
    has_previous_ = c.has_previous;
    predicted_ready_ = false;
    update_motion(t_);
}

} // namespace spinflex
