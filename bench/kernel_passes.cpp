// Runs the pair kernel a fixed number of times on one packing, for instruction counts
// under callgrind (README, "Speed"): with
//   valgrind --tool=callgrind --toggle-collect='staples::pair_forces*'
//     ./build-sse2/bench/kernel_passes bench/scenes/packing_1024_0.55.xyz vector 20
// (one command line), Ir / (passes x pairs) is the instructions per listed pair. A fourth
// argument B rebuilds the list B more times first: with --toggle-collect='staples::NeighbourList::build*',
// the difference of the counts for B and 0 over B is the instructions of one rebuild in the steady
// state (buffers grown, as in a run). valgrind 3.19 runs
// neither AVX-512 nor every AVX2 instruction GCC emits, so count on a STAPLES_SIMD=SSE2
// (or NONE) build.
#include "staples/io.hpp"
#include "staples/neighbours.hpp"
#include "staples/pair_kernel.hpp"
#include "staples/rods.hpp"
#include "staples/spatial_order.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>

using namespace staples;

int main(int argc, char** argv) {
    if (argc != 4 && argc != 5) {
        std::fprintf(stderr, "usage: kernel_passes STATE.xyz scalar|vector PASSES [REBUILDS]\n");
        return 1;
    }
    const State s = read_state(argv[1]);
    const PairKernel kernel = std::string(argv[2]) == "scalar" ? PairKernel::scalar : PairKernel::vector;
    const int passes = std::atoi(argv[3]);
    const std::size_t n = static_cast<std::size_t>(s.size());
    // The force field's internal order and layout.
    std::vector<std::uint32_t> order;
    SpatialOrder sorter;
    const double skin = 0.5, list_cutoff = s.shape.D + skin, centre_cutoff = s.shape.A + list_cutoff;
    sorter.sort(s.position, s.box(), centre_cutoff, order);
    std::vector<double> x(n), y(n), theta(n), sines(n), cosines(n);
    for (std::size_t k = 0; k < n; ++k) {
        x[k] = s.position[order[k]].x();
        y[k] = s.position[order[k]].y();
        theta[k] = s.theta[order[k]];
    }
    RodArrays rods;
    rods.resize(n, s.shape);
    std::vector<std::uint32_t> user_rod(rods.size());
    for (std::size_t k = 0; k < n; ++k)
        for (std::size_t m = 0; m < rods_per_staple; ++m)
            user_rod[rods.index(k, m)] = static_cast<std::uint32_t>(rods_per_staple * order[k] + m);
    place_rods(s.shape, x.data(), y.data(), theta.data(), IndexRange{0, n}, rods, sines.data(), cosines.data());
    NeighbourList list;
    list.build(Team(), rods, user_rod, s.box(), list_cutoff, centre_cutoff);
    const int rebuilds = argc == 5 ? std::atoi(argv[4]) : 0;
    for (int b = 0; b < rebuilds; ++b) list.build(Team(), rods, user_rod, s.box(), list_cutoff, centre_cutoff);
    PairForces out;
    out.resize(list.size());
    const PairFrame frame(s.box(), s.shape);
    for (int p = 0; p < passes; ++p) pair_forces(kernel, rods, list, frame, IndexRange{0, list.size()}, out);
    std::printf("%s kernel (%s): %d passes over %zu listed pairs\n", argv[2], describe(kernel).c_str(), passes,
                list.size());
    return 0;
}
