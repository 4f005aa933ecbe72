#include "forces.hpp"

#include <algorithm>

namespace staples {

double ContactReport::mean_contact_number() const {
    const std::size_t n = forces.force.size();
    return n ? 2.0 * static_cast<double>(contacts.size()) / static_cast<double>(n) : 0.0;
}

ForceField::ForceField(const StapleShape& shape, double skin) : shape_(shape), list_(skin) {}

void ForceField::prepare(const std::vector<Eigen::Vector2d>& position,
                         const std::vector<double>& theta, const Box& box) {
    rods_.place(shape_, position, theta);
    if (list_.needs_rebuild(shape_, position, theta, box)) {
        list_.build(shape_, position, theta, rods_, box);
        origin_.built = true;
        origin_.position = position;
        origin_.theta = theta;
        origin_.box = box;
    }
}

void ForceField::restore_list(const ListOrigin& origin, long rebuilds, long evaluations) {
    evaluations_ = evaluations;
    list_.invalidate();
    origin_ = ListOrigin{};
    if (origin.built) prepare(origin.position, origin.theta, origin.box);
    list_.set_rebuilds(rebuilds);
}

ForceField::PairFrame::PairFrame(const Box& b, const StapleShape& shape)
    : box(b), inv_L(1.0 / b.L), shift(b.shift()), D(shape.D) {
    cutoff = shape.A + shape.D;  // centres of touching rods are closer
    cutoff2 = cutoff * cutoff;
    nearest_only = b.L > 2.0 * cutoff;
}

template <class OnContact>
void ForceField::pair_contacts(std::size_t k, const PairFrame& frame, OnContact&& on_contact) const {
    const std::uint32_t a = list_.rod_a()[k], b = list_.rod_b()[k];
    const Eigen::Vector2d& a0 = rods_.from[a];
    const Eigen::Vector2d& a1 = rods_.to[a];
    const Eigen::Vector2d& b0 = rods_.from[b];
    const Eigen::Vector2d& b1 = rods_.to[b];
    const Eigen::Vector2d d = 0.5 * (b0 + b1 - a0 - a1);
    const double D = frame.D;
    auto try_image = [&](const Eigen::Vector2d& offset) {
        // Rods whose bounding boxes are D apart cannot touch.
        const Eigen::Vector2d c0 = b0 + offset, c1 = b1 + offset;
        if (std::min(c0.x(), c1.x()) >= std::max(a0.x(), a1.x()) + D ||
            std::min(a0.x(), a1.x()) >= std::max(c0.x(), c1.x()) + D ||
            std::min(c0.y(), c1.y()) >= std::max(a0.y(), a1.y()) + D ||
            std::min(a0.y(), a1.y()) >= std::max(c0.y(), c1.y()) + D)
            return;
        if ((d + offset).squaredNorm() >= frame.cutoff2) return;
        RodContact c;
        if (rod_contact(a0, a1, c0, c1, D, c)) on_contact(a, b, offset, c);
    };
    if (frame.nearest_only) {
        try_image(frame.box.nearest_image(d, frame.inv_L, frame.shift) - d);
    } else {
        frame.box.for_each_image(d, frame.cutoff, try_image);
    }
}

void ForceField::evaluate(const std::vector<Eigen::Vector2d>& position,
                          const std::vector<double>& theta, const Box& box, Forces& out) {
    prepare(position, theta, box);
    ++evaluations_;
    const int n = static_cast<int>(position.size());
    const long npairs = static_cast<long>(list_.size());
    pair_sum_.resize(npairs);
    const PairFrame frame(box, shape_);
#pragma omp parallel for schedule(static) if (n >= parallel_min_staples)
    for (long k = 0; k < npairs; ++k) {
        Eigen::Vector4d sum = Eigen::Vector4d::Zero();
        pair_contacts(k, frame, [&](std::uint32_t a, std::uint32_t b, const Eigen::Vector2d& offset, const RodContact& c) {
            const Eigen::Vector2d& ri = position[a / 3];
            const Eigen::Vector2d rj = position[b / 3] + offset;
            sum[0] += c.force_on_a.x();
            sum[1] += c.force_on_a.y();
            sum[2] += cross2(c.point - ri, c.force_on_a);
            sum[3] -= cross2(c.point - rj, c.force_on_a);
        });
        pair_sum_[k] = sum;
    }
    out.force.resize(n);
    out.torque.resize(n);
    const auto& start = list_.entry_start();
    const auto& index = list_.pair_index();
    const auto& rod_a = list_.rod_a();
#pragma omp parallel for schedule(static) if (n >= parallel_min_staples)
    for (int i = 0; i < n; ++i) {
        Eigen::Vector2d f = Eigen::Vector2d::Zero();
        double t = 0.0;
        for (std::uint32_t e = start[i]; e < start[i + 1]; ++e) {
            const std::uint32_t k = index[e];
            const Eigen::Vector4d& s = pair_sum_[k];
            if (rod_a[k] / 3 == static_cast<std::uint32_t>(i)) {
                f += s.head<2>();
                t += s[2];
            } else {
                f -= s.head<2>();
                t += s[3];
            }
        }
        out.force[i] = f;
        out.torque[i] = t;
    }
}

ContactReport ForceField::report(const std::vector<Eigen::Vector2d>& position,
                                 const std::vector<double>& theta, const Box& box) {
    prepare(position, theta, box);
    ++reports_;
    const int n = static_cast<int>(position.size());
    ContactReport rep;
    rep.forces.force.assign(n, Eigen::Vector2d::Zero());
    rep.forces.torque.assign(n, 0.0);
    rep.contact_number.assign(n, 0);
    rep.staple_energy.assign(n, 0.0);
    const PairFrame frame(box, shape_);
    for (std::size_t k = 0; k < list_.size(); ++k) {
        pair_contacts(k, frame, [&](std::uint32_t a, std::uint32_t b, const Eigen::Vector2d& offset, const RodContact& c) {
            ContactRecord r;
            r.i = a / 3;
            r.j = b / 3;
            r.rod_i = static_cast<std::uint8_t>(a % 3);
            r.rod_j = static_cast<std::uint8_t>(b % 3);
            r.p = c.p;
            r.q = c.q;
            r.point = c.point;
            r.force = c.force_on_a;
            const Eigen::Vector2d rj = position[r.j] + offset;
            r.separation = rj - position[r.i];
            r.arm_i = c.point - position[r.i];
            r.arm_j = c.point - rj;
            r.energy = c.energy;
            r.overlap = c.overlap;
            r.crossing = c.crossing;
            rep.contacts.push_back(r);
        });
    }
    const double area = box.L * box.L;
    for (const ContactRecord& r : rep.contacts) {
        rep.forces.force[r.i] += r.force;
        rep.forces.force[r.j] -= r.force;
        rep.forces.torque[r.i] += cross2(r.arm_i, r.force);
        rep.forces.torque[r.j] -= cross2(r.arm_j, r.force);
        rep.energy += r.energy;
        rep.stress -= r.separation * r.force.transpose() / area;
        rep.max_overlap = std::max(rep.max_overlap, r.overlap);
        rep.crossings += r.crossing ? 1 : 0;
        ++rep.contact_number[r.i];
        ++rep.contact_number[r.j];
        rep.staple_energy[r.i] += 0.5 * r.energy;
        rep.staple_energy[r.j] += 0.5 * r.energy;
    }
    return rep;
}

}  // namespace staples
