#pragma once
// Stress ("stress"): the pressure tensor, p, sigma, mu = sigma/p, z and the energy per
// staple (stress.csv), and p, sigma, z over windows of strain, one row of
// stress_windows.csv per window as the strain leaves it (nothing grows with the run).

#include "observables_blocks.hpp"
#include "paper_observable.hpp"

#include <array>

namespace staples::paper {

class StressObservable final : public PaperObservable {
public:
    explicit StressObservable(const Settings& s, std::filesystem::path dir)
        : on_(s.on("stress")), strain_window_(s.strain_window), dir_(std::move(dir)), series_(s.block) {}
    std::string columns() const override { return on_ ? ",p,sigma,z,energy" : ""; }
    void begin(const std::filesystem::path& dir, OutputSet& outputs) const override;
    void sample(const PaperSample& s, std::string& row) override;
    void finish(const PaperReport& r) override;
    void save(RecordPart part, std::ostream& out) const override;
    void load(RecordPart part, std::istream& in) override;
    void restore_files(const std::filesystem::path& dir) const override;

private:
    // The window being filled: its samples' sums (for the means) and Welford sums of
    // squares (for the errors) of p, sigma, z.
    struct Window {
        bool open = false;
        long long index = 0;
        long count = 0;
        std::array<double, 3> sum{}, mean{}, m2{};
        void add(const std::array<double, 3>& x);
    };
    void add_to_window(double strain, const std::array<double, 3>& x);
    void close_window();

    bool on_;
    double strain_window_;
    std::filesystem::path dir_;
    BlockSeries series_;  // Str (paper_stress.cpp)
    Window window_;
    long long file_bytes_ = 0;  // stress_windows.csv's length in the checkpoint loaded
};

}  // namespace staples::paper
