#include "capsule_instances.hpp"

#include "periodic_images.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace staples::render {
namespace {

using Eigen::Vector2d;

// Outlines are a darker shade of the fill, so a staple keeps its hue even when it is
// only a few pixels wide and the outline takes most of it.
constexpr float outline_shade = 0.42f;

void set_axis(float (&axis)[4], const Vector2d& from, const Vector2d& to) {
    axis[0] = float(from.x());
    axis[1] = float(from.y());
    axis[2] = float(to.x());
    axis[3] = float(to.y());
}

// A lone capsule (a contact branch, a box side): one quad, one colour.
void add_capsule(std::vector<CapsuleInstance>& out, const Vector2d& from, const Vector2d& to, double radius,
                 const Rgba& color) {
    CapsuleInstance capsule{};
    for (auto& axis : capsule.axes) set_axis(axis, from, to);
    capsule.own = 0.0f;
    capsule.radius = capsule.fill_radius = float(radius);
    capsule.fill = capsule.edge = color;
    out.push_back(capsule);
}

// A body of up to three rods (a staple; a rod or a disk repeats its axis): one quad per
// rod, each knowing all three axes, shaded as one body in one pass.
void add_body(std::vector<CapsuleInstance>& out, const BodyRods& rods, const Vector2d& offset, double radius,
              double fill_radius, const Rgba& fill, const Rgba& edge) {
    if (rods.size() == 0) return;
    if (rods.size() > 3) {
        // More rods than an instance holds: the body in two passes of lone capsules, first
        // every rod's capsule in the edge colour, then every rod's inner capsule (out to
        // the fill radius) in the fill colour. The union of the inner capsules covers the
        // points nearer than the fill radius to some axis, which is where the one-pass
        // shading fills too, so the edge shows only along the body's outline and never
        // where one rod meets another.
        for (const RodAxis& rod : rods) add_capsule(out, rod.from + offset, rod.to + offset, radius, edge);
        for (const RodAxis& rod : rods) add_capsule(out, rod.from + offset, rod.to + offset, fill_radius, fill);
        return;
    }
    CapsuleInstance capsule{};
    const int last = static_cast<int>(rods.size()) - 1;
    for (int k = 0; k < 3; ++k) {
        const RodAxis& rod = rods[static_cast<std::size_t>(std::min(k, last))];
        set_axis(capsule.axes[k], rod.from + offset, rod.to + offset);
    }
    capsule.radius = float(radius);
    capsule.fill_radius = float(fill_radius);
    capsule.fill = fill;
    capsule.edge = edge;
    for (int k = 0; k < 3; ++k) {
        capsule.own = float(k);
        out.push_back(capsule);
    }
}

PlaneRect bounds_of(const BodyRods& rods, double radius) {
    PlaneRect rect{rods[0].from.x(), rods[0].from.y(), rods[0].from.x(), rods[0].from.y()};
    for (const auto& rod : rods)
        for (const Vector2d& end : {rod.from, rod.to}) {
            rect.x_min = std::min(rect.x_min, end.x());
            rect.y_min = std::min(rect.y_min, end.y());
            rect.x_max = std::max(rect.x_max, end.x());
            rect.y_max = std::max(rect.y_max, end.y());
        }
    return {rect.x_min - radius, rect.y_min - radius, rect.x_max + radius, rect.y_max + radius};
}

PlaneRect bounds_of_segment(const Vector2d& a, const Vector2d& b, double radius) {
    return {std::min(a.x(), b.x()) - radius, std::min(a.y(), b.y()) - radius, std::max(a.x(), b.x()) + radius,
            std::max(a.y(), b.y()) + radius};
}

std::vector<Vector2d> image_offsets(const PlaneRect& bounds, const Snapshot& snapshot, const SceneStyle& style,
                                    const ViewTransform& view) {
    if (style.periodic_images) return periodic_image_offsets(bounds, view.visible, snapshot.L, snapshot.strain);
    return {Vector2d::Zero()};
}

void add_staples(std::vector<CapsuleInstance>& out, const Snapshot& snapshot, const SceneStyle& style,
                 const ViewTransform& view, const std::vector<Rgba>& fill) {
    const double pixel = 1.0 / view.pixels_per_unit;
    const bool sized = snapshot.diameter.size() == snapshot.rods.size();
    for (std::size_t i = 0; i < snapshot.rods.size(); ++i) {
        // Disks of several sizes: each its own radius.
        const double D = sized ? snapshot.diameter[i] : snapshot.D;
        const double radius = 0.5 * D;
        const double outline = std::clamp(0.75 * pixel, 0.08 * D, 0.2 * D);
        const auto& rods = snapshot.rods[i];
        const Rgba dark = darkened(fill[i], outline_shade);
        for (const Vector2d& offset : image_offsets(bounds_of(rods, radius), snapshot, style, view))
            add_body(out, rods, offset, radius, radius - outline, fill[i], dark);
    }
}

// The image of staple j's reference point closest to `point` (the contact point), so the
// branch from the contact to j's centre is short.
Vector2d nearest_image(const Vector2d& position, const Vector2d& point, const Snapshot& snapshot) {
    const double shift = lees_edwards_shift(snapshot.L, snapshot.strain);
    Vector2d best = position;
    for (int row = -1; row <= 1; ++row)
        for (int column = -2; column <= 2; ++column) {
            const Vector2d image = position + Vector2d(column * snapshot.L + row * shift, row * snapshot.L);
            if ((image - point).squaredNorm() < (best - point).squaredNorm()) best = image;
        }
    return best;
}

double distance_to_segment(const Vector2d& point, const Vector2d& from, const Vector2d& to) {
    const Vector2d along = to - from;
    const double t = std::clamp((point - from).dot(along) / std::max(along.squaredNorm(), 1e-24), 0.0, 1.0);
    return (point - (from + t * along)).norm();
}

// The centre of the rod of `staple` that touches `point` (the rod nearest to it), at the
// periodic image next to `point`: a staple's centre of mass lies in the empty opening of
// its U, so the network runs through the rods instead.
Vector2d touching_rod_center(std::uint32_t staple, const Vector2d& point, const Snapshot& snapshot) {
    Vector2d best_center = nearest_image(snapshot.position[staple], point, snapshot);
    double best = std::numeric_limits<double>::infinity();
    for (const RodAxis& rod : snapshot.rods[staple]) {
        const Vector2d center = 0.5 * (rod.from + rod.to);
        const Vector2d shift = nearest_image(center, point, snapshot) - center;
        const double distance = distance_to_segment(point, rod.from + shift, rod.to + shift);
        if (distance < best) best = distance, best_center = center + shift;
    }
    return best_center;
}

// Each contact as two branches: centre of i's touching rod to the contact point, and the
// contact point to the centre of j's touching rod; width proportional to |F|.
void add_contact_network(std::vector<CapsuleInstance>& out, const Snapshot& snapshot, const SceneStyle& style,
                         const ViewTransform& view) {
    double largest_force = 0.0;
    for (const auto& contact : snapshot.contacts) largest_force = std::max(largest_force, contact.force);
    if (largest_force <= 0.0) return;
    const double pixel = 1.0 / view.pixels_per_unit;
    const Rgba branch_color{0.08f, 0.08f, 0.1f, 0.85f};
    for (const auto& contact : snapshot.contacts) {
        if (contact.i >= snapshot.rods.size() || contact.j >= snapshot.rods.size()) continue;
        const double radius = std::max(0.6 * pixel, 0.3 * snapshot.D * contact.force / largest_force);
        const Vector2d point = 0.5 * (contact.p + contact.q);
        const Vector2d center_i = touching_rod_center(contact.i, contact.p, snapshot);
        const Vector2d center_j = touching_rod_center(contact.j, contact.q, snapshot);
        for (const auto& [a, b] : {std::pair{center_i, point}, std::pair{point, center_j}})
            for (const Vector2d& offset : image_offsets(bounds_of_segment(a, b, radius), snapshot, style, view))
                add_capsule(out, a + offset, b + offset, radius, branch_color);
    }
}

void add_box_outline(std::vector<CapsuleInstance>& out, const Snapshot& snapshot, const ViewTransform& view) {
    const double half = 0.5 * snapshot.L;
    const double radius = 0.8 / view.pixels_per_unit;
    const Rgba line{0.15f, 0.15f, 0.18f, 1.0f};
    const Vector2d corners[] = {{-half, -half}, {half, -half}, {half, half}, {-half, half}};
    for (int side = 0; side < 4; ++side) add_capsule(out, corners[side], corners[(side + 1) % 4], radius, line);
}

}  // namespace

std::vector<CapsuleInstance> build_capsule_instances(const Snapshot& snapshot, const SceneStyle& style,
                                                     const ViewTransform& view, const std::vector<Rgba>& fill) {
    std::vector<CapsuleInstance> capsules;
    const std::size_t per_body =
        snapshot.rods.empty() || snapshot.rods.front().size() <= 3 ? 3 : 2 * snapshot.rods.front().size();
    capsules.reserve(snapshot.rods.size() * per_body * (style.periodic_images ? 2 : 1) + 4);
    add_staples(capsules, snapshot, style, view, fill);
    if (style.contact_network) add_contact_network(capsules, snapshot, style, view);
    add_box_outline(capsules, snapshot, view);
    return capsules;
}

}  // namespace staples::render
