// Helpers of the flow tests: a structured box of hexahedra written as an SU2 file (the
// shock tube), and the exact solution of the Riemann problem (Toro, ch. 4).
#pragma once

#include <cmath>
#include <fstream>
#include <string>

namespace spinflex::test {

// Box [0, lx] x [0, ly] x [0, lz] with nx x ny x nz hexahedra; markers xmin, xmax, sides.
inline void write_box_su2(const std::string& path, int nx, int ny, int nz, double lx, double ly,
                          double lz) {
    std::ofstream out(path);
    auto node = [&](int i, int j, int k) { return (k * (ny + 1) + j) * (nx + 1) + i; };
    out << "NDIME= 3\nNELEM= " << nx * ny * nz << "\n";
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i)
                out << "12 " << node(i, j, k) << ' ' << node(i + 1, j, k) << ' '
                    << node(i + 1, j + 1, k) << ' ' << node(i, j + 1, k) << ' ' << node(i, j, k + 1)
                    << ' ' << node(i + 1, j, k + 1) << ' ' << node(i + 1, j + 1, k + 1) << ' '
                    << node(i, j + 1, k + 1) << "\n";
    out.precision(17);
    out << "NPOIN= " << (nx + 1) * (ny + 1) * (nz + 1) << "\n";
    for (int k = 0; k <= nz; ++k)
        for (int j = 0; j <= ny; ++j)
            for (int i = 0; i <= nx; ++i)
                out << lx * i / nx << ' ' << ly * j / ny << ' ' << lz * k / nz << "\n";
    out << "NMARK= 3\nMARKER_TAG= xmin\nMARKER_ELEMS= " << ny * nz << "\n";
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            out << "9 " << node(0, j, k) << ' ' << node(0, j + 1, k) << ' ' << node(0, j + 1, k + 1)
                << ' ' << node(0, j, k + 1) << "\n";
    out << "MARKER_TAG= xmax\nMARKER_ELEMS= " << ny * nz << "\n";
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            out << "9 " << node(nx, j, k) << ' ' << node(nx, j + 1, k) << ' '
                << node(nx, j + 1, k + 1) << ' ' << node(nx, j, k + 1) << "\n";
    out << "MARKER_TAG= sides\nMARKER_ELEMS= " << 2 * nx * (ny + nz) << "\n";
    for (int i = 0; i < nx; ++i) {
        for (int k = 0; k < nz; ++k) {
            out << "9 " << node(i, 0, k) << ' ' << node(i + 1, 0, k) << ' ' << node(i + 1, 0, k + 1)
                << ' ' << node(i, 0, k + 1) << "\n";
            out << "9 " << node(i, ny, k) << ' ' << node(i + 1, ny, k) << ' '
                << node(i + 1, ny, k + 1) << ' ' << node(i, ny, k + 1) << "\n";
        }
        for (int j = 0; j < ny; ++j) {
            out << "9 " << node(i, j, 0) << ' ' << node(i + 1, j, 0) << ' ' << node(i + 1, j + 1, 0)
                << ' ' << node(i, j + 1, 0) << "\n";
            out << "9 " << node(i, j, nz) << ' ' << node(i + 1, j, nz) << ' '
                << node(i + 1, j + 1, nz) << ' ' << node(i, j + 1, nz) << "\n";
        }
    }
}

struct RiemannState {
    double density, velocity, pressure;
};

// Exact solution of the 1-D Riemann problem at x / t = s (ideal gas gamma).
class ExactRiemann {
  public:
    ExactRiemann(RiemannState left, RiemannState right, double gamma)
        : l_(left), r_(right), g_(gamma) {
        cl_ = std::sqrt(g_ * l_.pressure / l_.density);
        cr_ = std::sqrt(g_ * r_.pressure / r_.density);
        double p = 0.5 * (l_.pressure + r_.pressure);
        for (int it = 0; it < 100; ++it) {
            double fl, dl, fr, dr;
            wave(p, l_, cl_, fl, dl);
            wave(p, r_, cr_, fr, dr);
            const double step = (fl + fr + r_.velocity - l_.velocity) / (dl + dr);
            p = std::max(1e-12, p - step);
            if (std::abs(step) < 1e-14 * p) break;
        }
        p_star_ = p;
        double fl, dl, fr, dr;
        wave(p, l_, cl_, fl, dl);
        wave(p, r_, cr_, fr, dr);
        u_star_ = 0.5 * (l_.velocity + r_.velocity) + 0.5 * (fr - fl);
    }

    RiemannState sample(double s) const {
        const double g = g_;
        if (s <= u_star_) { // left of the contact
            const RiemannState& q = l_;
            const double c = cl_;
            if (p_star_ > q.pressure) { // shock
                const double ratio = p_star_ / q.pressure;
                const double speed =
                    q.velocity - c * std::sqrt((g + 1) / (2 * g) * ratio + (g - 1) / (2 * g));
                if (s < speed) return q;
                const double rho =
                    q.density * (ratio + (g - 1) / (g + 1)) / ((g - 1) / (g + 1) * ratio + 1);
                return {rho, u_star_, p_star_};
            }
            const double c_star = c * std::pow(p_star_ / q.pressure, (g - 1) / (2 * g));
            if (s < q.velocity - c) return q;
            if (s > u_star_ - c_star)
                return {q.density * std::pow(p_star_ / q.pressure, 1 / g), u_star_, p_star_};
            const double u = 2 / (g + 1) * (c + (g - 1) / 2 * q.velocity + s);
            const double cf = 2 / (g + 1) * (c + (g - 1) / 2 * (q.velocity - s));
            const double rho = q.density * std::pow(cf / c, 2 / (g - 1));
            return {rho, u, q.pressure * std::pow(cf / c, 2 * g / (g - 1))};
        }
        const RiemannState& q = r_;
        const double c = cr_;
        if (p_star_ > q.pressure) {
            const double ratio = p_star_ / q.pressure;
            const double speed =
                q.velocity + c * std::sqrt((g + 1) / (2 * g) * ratio + (g - 1) / (2 * g));
            if (s > speed) return q;
            const double rho =
                q.density * (ratio + (g - 1) / (g + 1)) / ((g - 1) / (g + 1) * ratio + 1);
            return {rho, u_star_, p_star_};
        }
        const double c_star = c * std::pow(p_star_ / q.pressure, (g - 1) / (2 * g));
        if (s > q.velocity + c) return q;
        if (s < u_star_ + c_star)
            return {q.density * std::pow(p_star_ / q.pressure, 1 / g), u_star_, p_star_};
        const double u = 2 / (g + 1) * (-c + (g - 1) / 2 * q.velocity + s);
        const double cf = 2 / (g + 1) * (c - (g - 1) / 2 * (q.velocity - s));
        const double rho = q.density * std::pow(cf / c, 2 / (g - 1));
        return {rho, u, q.pressure * std::pow(cf / c, 2 * g / (g - 1))};
    }
    double star_pressure() const { return p_star_; }

  private:
    void wave(double p, const RiemannState& q, double c, double& f, double& df) const {
        const double g = g_;
        if (p > q.pressure) {
            const double A = 2 / ((g + 1) * q.density), B = (g - 1) / (g + 1) * q.pressure;
            const double root = std::sqrt(A / (p + B));
            f = (p - q.pressure) * root;
            df = root * (1 - 0.5 * (p - q.pressure) / (B + p));
        } else {
            f = 2 * c / (g - 1) * (std::pow(p / q.pressure, (g - 1) / (2 * g)) - 1);
            df = 1 / (q.density * c) * std::pow(p / q.pressure, -(g + 1) / (2 * g));
        }
    }
    RiemannState l_, r_;
    double g_, cl_, cr_, p_star_ = 0, u_star_ = 0;
};

} // namespace spinflex::test
