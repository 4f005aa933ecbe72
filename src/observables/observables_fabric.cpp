#include "observables_fabric.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <numbers>

namespace staples {

FabricTensors fabric_tensors(const ContactReport& report, int N) {
    FabricTensors t;
    if (N <= 0) return t;
    auto add = [&](const Eigen::Vector2d& arm) {
        t.literal += arm * arm.transpose();
        const double len = arm.norm();
        if (len > 0) {
            const Eigen::Vector2d u = arm / len;
            t.unit += u * u.transpose();
        }
    };
    for (const ContactRecord& c : report.contacts) {
        add(c.arm_i);
        add(c.arm_j);
    }
    t.unit /= N;
    t.literal /= N;
    return t;
}

FabricAnisotropy fabric_anisotropy(const Eigen::Matrix2d& R) {
    const Eigen::Matrix2d sym = 0.5 * (R + R.transpose());
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(sym);
    FabricAnisotropy a;
    // Eigen sorts the eigenvalues in increasing order.
    a.lambda1 = solver.eigenvalues()(1);
    a.lambda2 = solver.eigenvalues()(0);
    a.delta = a.lambda1 - a.lambda2;
    const Eigen::Vector2d v = solver.eigenvectors().col(1);
    double angle = std::atan2(v.y(), v.x());
    if (angle > std::numbers::pi / 2) angle -= std::numbers::pi;
    if (angle <= -std::numbers::pi / 2) angle += std::numbers::pi;
    a.angle = angle;
    return a;
}

FabricSplit fabric_split(const ContactReport& report, const std::vector<double>& theta) {
    FabricSplit s;
    const std::size_t n = theta.size();
    if (n == 0) return s;
    auto add = [&](const Eigen::Vector2d& arm, double angle) {
        if (!(arm.norm() > 0)) return;
        const std::complex<double> e = std::polar(1.0, 2 * std::atan2(arm.y(), arm.x()));
        s.total += e;
        s.body += e * std::polar(1.0, -2 * angle);
    };
    for (const ContactRecord& c : report.contacts) {
        add(c.arm_i, theta[c.i]);
        add(c.arm_j, theta[c.j]);
    }
    for (double t : theta) s.order2 += std::polar(1.0, 2 * t);
    const double N = static_cast<double>(n);
    s.total /= N;
    s.body /= N;
    s.order2 /= N;
    s.shape = s.body * s.order2;
    s.rest = s.total - s.shape;
    return s;
}

FabricAnisotropy amplitude_anisotropy(std::complex<double> D) {
    FabricAnisotropy a;
    a.delta = std::abs(D);
    double angle = 0.5 * std::arg(D);  // in (-pi/2, pi/2]
    if (angle <= -std::numbers::pi / 2) angle += std::numbers::pi;
    a.angle = angle;
    return a;
}

}  // namespace staples
