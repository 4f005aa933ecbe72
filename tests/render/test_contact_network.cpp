// The contact network runs between the rods in contact: rod centre -> contact point ->
// rod centre, never through a staple's centre of mass (in the empty opening of its U).
#include "capsule_instances.hpp"
#include "staple_fixture.hpp"

#include <gtest/gtest.h>

namespace staples::render {
namespace {

using Eigen::Vector2d;

bool is_branch(const CapsuleInstance& capsule) {
    // Branches are lone capsules in the network's near-black colour.
    return capsule.fill.r < 0.1f && capsule.fill.a > 0.8f && capsule.fill.a < 0.9f;
}

Vector2d from_of(const CapsuleInstance& c) { return {c.axes[0][0], c.axes[0][1]}; }
Vector2d to_of(const CapsuleInstance& c) { return {c.axes[0][2], c.axes[0][3]}; }
Vector2d center_of(const RodAxis& rod) { return 0.5 * (rod.from + rod.to); }

TEST(ContactNetwork, BranchesRunFromTheTouchingRodsCentresThroughTheContact) {
    Snapshot s;
    s.L = 30.0;
    testing::add_staple(s, 0.0, 0.0, 0.0);
    // The second staple's spine touches the first's right barb from the right.
    testing::add_staple(s, 5.2, -1.0, 1.5707963267948966);
    s.has_contacts = true;
    const RodAxis& barb = s.rods[0][2];
    const RodAxis& spine = s.rods[1][0];
    // Closest points: on the first staple's right barb and on the second's spine.
    const Vector2d p(barb.from.x(), -1.0), q(spine.from.x(), -1.0);
    s.contacts.push_back({p, q, 0.3, 0, 1});

    SceneStyle style;
    style.contact_network = true;
    style.periodic_images = false;
    const ViewTransform view = make_view_transform(s.L, 300, 300, std::nullopt);
    const std::vector<Rgba> fill(2, Rgba{0.5f, 0.6f, 0.7f, 1.0f});
    std::vector<CapsuleInstance> branches;
    for (const CapsuleInstance& capsule : build_capsule_instances(s, style, view, fill))
        if (is_branch(capsule)) branches.push_back(capsule);
    ASSERT_EQ(branches.size(), 2u);
    const Vector2d point = 0.5 * (p + q);
    EXPECT_LT((from_of(branches[0]) - center_of(barb)).norm(), 1e-5);
    EXPECT_LT((to_of(branches[0]) - point).norm(), 1e-5);
    EXPECT_LT((from_of(branches[1]) - point).norm(), 1e-5);
    EXPECT_LT((to_of(branches[1]) - center_of(spine)).norm(), 1e-5);
    // Not from the staples' reference points, which lie in the opening of the U.
    EXPECT_GT((from_of(branches[0]) - s.position[0]).norm(), 1.0);
    EXPECT_GT((to_of(branches[1]) - s.position[1]).norm(), 1.0);
}

// Across the box edge the branch goes to the image of the rod next to the contact.
TEST(ContactNetwork, BranchesAcrossTheBoxEdgeEndAtTheNearImageOfTheRod) {
    Snapshot s;
    s.L = 20.0;
    testing::add_staple(s, 7.5, 0.0, 0.0);
    testing::add_staple(s, -5.5, 0.0, 0.0);  // its left barb at x = -8.5, i.e. 11.5 across the edge
    s.has_contacts = true;
    const RodAxis& barb = s.rods[0][2];  // right barb of the first, near x = 10.5
    const Vector2d p(barb.from.x(), -1.5);
    // The second staple's left barb, its image next to p.
    const RodAxis& other = s.rods[1][1];
    const Vector2d q(other.from.x() + s.L, -1.5);
    s.contacts.push_back({p, q, 0.2, 0, 1});
    SceneStyle style;
    style.contact_network = true;
    style.periodic_images = false;
    const ViewTransform view = make_view_transform(s.L, 200, 200, std::nullopt);
    std::vector<CapsuleInstance> branches;
    for (const CapsuleInstance& capsule : build_capsule_instances(s, style, view, std::vector<Rgba>(2)))
        if (is_branch(capsule)) branches.push_back(capsule);
    ASSERT_EQ(branches.size(), 2u);
    const Vector2d other_center = center_of(other) + Vector2d(s.L, 0.0);
    EXPECT_LT((to_of(branches[1]) - other_center).norm(), 1e-5);
    EXPECT_LT((to_of(branches[1]) - q).norm(), 3.0);
}

}  // namespace
}  // namespace staples::render
