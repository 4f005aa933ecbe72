#pragma once
// The orientation observables of [observables]: P(theta) ("p_theta") and the order
// parameters S_m, theta_m for m = 1, 2, 4 ("order"; S_m^2 also enters G~_m).

#include "observables_blocks.hpp"
#include "paper_observable.hpp"

#include <array>

namespace staples::paper {

/// <cos m theta>, <sin m theta> for m = 1, 2, 4 at every sample (whatever is selected:
/// the record has them); order.csv and the S, theta columns when "order" or "g_m" is on.
class OrderObservable final : public PaperObservable {
public:
    static constexpr std::array<int, 3> orders = {1, 2, 4};
    explicit OrderObservable(const Settings& s) : on_(s.on("order") || s.on("g_m")), series_(s.block) {}

    /// S_m, theta_m of the complex mean over all samples; errors from per-block values.
    struct Result {
        double S = 0, S_err = 0, angle = 0, angle_err = 0, c = 0, s = 0;
    };
    /// For orders[k], after `samples` samples (all NaN without).
    Result result(std::size_t k, long samples) const;

    std::string columns() const override;
    void sample(const PaperSample& s, std::string& row) override;
    void finish(const PaperReport& r) override;
    void save(RecordPart part, std::ostream& out) const override;
    void load(RecordPart part, std::istream& in) override;

private:
    bool on_;
    BlockSeries series_;  // cos, sin of m theta for each of `orders`
};

/// The histogram of the wrapped angles, a density per sample; p_theta.csv beside the
/// isolated staple's.
class PThetaObservable final : public PaperObservable {
public:
    explicit PThetaObservable(const Settings& s) : on_(s.on("p_theta")), bins_(s.theta_bins), series_(s.block) {}
    void sample(const PaperSample& s, std::string& row) override;
    void finish(const PaperReport& r) override;
    void save(RecordPart part, std::ostream& out) const override;
    void load(RecordPart part, std::istream& in) override;

private:
    bool on_;
    int bins_;
    BlockSeries series_;  // the histogram's bins
};

}  // namespace staples::paper
