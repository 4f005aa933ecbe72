// Quasistatic jamming (src/quasistatic.hpp) of a small packing of staples: the bisection
// brackets phi_J to the tolerance asked for, in a plausible range, and the minimised
// energy per staple jumps there from below the threshold to far above it.
#include "forces.hpp"
#include "minimize.hpp"
#include "placement.hpp"
#include "quasistatic.hpp"
#include "rattlers.hpp"
#include "shape.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace staples {
namespace {

// The quasistatic search from random sequential addition at phi0 with the validation
// scenes' FIRE settings (at most 1e5 steps a minimisation) and the shape's own dof.
QuasistaticResult jam_from_rsa(const StapleShape& shape, int N, double phi0, unsigned seed, double phi_step,
                               double phi_tolerance, FireSettings* fire_out = nullptr) {
    const State start = random_sequential_addition(shape, N, phi0, seed);
    ForceField forces(start.shape, 0.5);
    FireSettings fire;
    fire.max_iterations = 100000;
    QuasistaticSettings qs;
    qs.phi_step = phi_step;
    qs.phi_tolerance = phi_tolerance;
    qs.dof = degrees_of_freedom(shape);  // what a scene takes from its shape
    if (fire_out) *fire_out = fire;
    return quasistatic_jamming(start, forces, fire, qs);
}

TEST(Quasistatic, SmallStaplePackingJamsAtAPlausiblePhiWithAnEnergyJump) {
    const int N = 48;
    const State start = random_sequential_addition(StapleShape::make(4.0, DragModel::thin_rod), N, 0.2, 7);
    ForceField forces(start.shape, 0.5);
    FireSettings fire;
    fire.max_iterations = 100000;
    QuasistaticSettings qs;
    qs.phi_step = 0.02;
    qs.phi_tolerance = 1e-3;
    const QuasistaticResult q = quasistatic_jamming(start, forces, fire, qs);
    ASSERT_TRUE(q.found) << q.message;
    const double phi_J = q.phi_jamming();
    // The paper's compressions of N = 1024 jam near 0.49; random close packing of any
    // 2D shape lies below 0.9; a small quasistatic packing of staples within 0.35-0.6.
    EXPECT_GT(phi_J, 0.35);
    EXPECT_LT(phi_J, 0.60);
    // The bracket: unjammed below, jammed above, at most phi_tolerance apart.
    const double phi_lo = q.below_jamming->phi;
    EXPECT_LT(phi_lo, phi_J);
    EXPECT_LE(phi_J - phi_lo, qs.phi_tolerance * (1 + 1e-9));
    EXPECT_LT(q.below_jamming->energy, fire.energy_tolerance);
    EXPECT_GE(q.at_jamming->energy, fire.energy_tolerance);
    for (const QuasistaticTrial& t : q.trials) EXPECT_EQ(t.jammed, t.energy >= fire.energy_tolerance) << t.index;
    // The trials before the first jammed one step by phi_step; after it, each halves the
    // bracket.
    EXPECT_NEAR(q.trials.at(1).phi - q.trials.at(0).phi, qs.phi_step, 1e-12);
    // The jump: the unjammed state at phi_lo has no energy left to speak of, and the
    // jammed state squeezed by a further 0.01 keeps orders of magnitude above the
    // threshold.
    State s = *q.jammed;
    scale_to_packing_fraction(s, phi_J + 0.01);
    const QuasistaticTrial above = minimise_and_measure(s, forces, fire, 3);
    EXPECT_TRUE(above.jammed);
    EXPECT_GT(above.energy, 1e6 * fire.energy_tolerance);
    EXPECT_GT(above.pressure, 0.0);
    // Rattler removal leaves only staples with >= 4 contacts among themselves.
    const RattlerAnalysis& r = q.at_jamming->rattlers;
    EXPECT_GE(r.mean_contact_number(), r.remaining() > 0 ? 4.0 : 0.0);
}

// Bidisperse disks, the reference system of O'Hern, Silbert, Liu & Nagel (PRE 68, 011306,
// 2003): 50:50, diameters 1 and 1.4. They find phi_J -> 0.842 in 2D as N grows (smaller
// systems jam a little lower), and isostatic packings at jamming: z = 2 d_f = 4 once the
// rattlers (fewer than d_f + 1 = 3 contacts) are removed.
TEST(Quasistatic, BidisperseDisksJamNearOHernsPhiAndAreIsostatic) {
    const int N = 256;
    const StapleShape disks = make_disk_shape({1.0, 1.4}, {0.5, 0.5}, DragModel::thin_rod);
    EXPECT_EQ(degrees_of_freedom(disks), 2);
    const QuasistaticResult q = jam_from_rsa(disks, N, 0.3, 1, 0.01, 1e-4);
    ASSERT_TRUE(q.found) << q.message;
    EXPECT_GT(q.phi_jamming(), 0.82);
    EXPECT_LT(q.phi_jamming(), 0.86);
    const RattlerAnalysis& r = q.at_jamming->rattlers;
    ASSERT_GT(r.remaining(), N / 2);
    EXPECT_LT(r.remaining(), N);  // a random packing of disks has rattlers
    EXPECT_NEAR(r.mean_contact_number(), 4.0, 0.15);
}

// Bidisperse spherocylinders (Marschall & Teitel, PRE 97, 012905, 2018: 50:50, diameters
// 1 and 1.4, one aspect ratio) at alpha = 1, N = 64: they find phi_J rising from the
// disks' ~0.84 to a peak near alpha = 1 and packings hypostatic at jamming, z_J below
// 2 d_f = 6 (here z counts every particle; the N = 256 runs of docs/validation.md give
// phi_J = 0.887 and z = 5.0 at alpha = 1).
TEST(Quasistatic, BidisperseRodsAtAlphaOneJamAboveDisksAndHypostatic) {
    const int N = 64;
    const StapleShape rods = make_rod_shape(1.0, DragModel::thin_rod, {1.0, 1.4}, {0.5, 0.5});
    EXPECT_EQ(degrees_of_freedom(rods), 3);
    const QuasistaticResult q = jam_from_rsa(rods, N, 0.3, 2, 0.01, 1e-3);
    ASSERT_TRUE(q.found) << q.message;
    EXPECT_GT(q.phi_jamming(), 0.85);  // above bidisperse disks (0.84)
    EXPECT_LT(q.phi_jamming(), 0.92);
    const double z = 2.0 * static_cast<double>(q.at_jamming->contacts) / N;
    EXPECT_GT(z, 4.0);
    EXPECT_LT(z, 5.8);  // hypostatic: below 2 d_f = 6
}

// The bracket's jammed end is a compression of its unjammed end. On this start (64
// bidisperse disks, seed 9) the first jammed state comes from the coarse step at
// phi = 0.83 and every bisection trial, each compressed from a later unjammed state,
// stays unjammed: without the re-test the bracket closed onto 0.83 with a jammed state
// that the final unjammed state does not reach (docs/physics.md, "Quasistatic jamming",
// step 4). Checked here independently of the search's bookkeeping: the unjammed end,
// compressed to phi_J and minimised, is jammed.
TEST(Quasistatic, JammedEndIsReachedFromTheUnjammedEnd) {
    const StapleShape disks = make_disk_shape({1.0, 1.4}, {0.5, 0.5}, DragModel::thin_rod);
    FireSettings fire;
    const QuasistaticResult q = jam_from_rsa(disks, 64, 0.3, 9, 0.01, 1e-5, &fire);
    ASSERT_TRUE(q.found) << q.message;
    EXPECT_EQ(q.at_jamming->from, q.below_jamming->index);
    EXPECT_LE(q.phi_jamming() - q.below_jamming->phi, 1e-5 * (1 + 1e-9));
    ForceField forces(q.unjammed->shape, 0.5);
    State s = *q.unjammed;
    scale_to_packing_fraction(s, q.phi_jamming());
    const QuasistaticTrial again = minimise_and_measure(s, forces, fire, degrees_of_freedom(disks));
    EXPECT_TRUE(again.jammed) << "E/N " << again.energy << " at phi " << again.phi;
    // Every trial after the first starts from an earlier minimised state.
    for (const QuasistaticTrial& t : q.trials) {
        if (t.index == 0)
            EXPECT_EQ(t.from, -1);
        else
            EXPECT_TRUE(t.from >= 0 && t.from < t.index) << t.index;
    }
}

}  // namespace
}  // namespace staples
