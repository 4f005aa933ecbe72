#pragma once
// The pair correlations of [observables] (observables_correlations.hpp): G~_2, G~_4
// ("g_m"), C_y ("c_y") and C~_omega ("c_omega"), each a curve of bins streamed into a
// block series, with the pair counts and pooled sums that flag and bound its bins.

#include "observables_blocks.hpp"
#include "observables_correlations.hpp"
#include "paper_observable.hpp"

#include <array>

namespace staples::paper {

class OrderObservable;
class RotationObservable;

/// A binned curve as a streaming block series: component 0 the i = j term, component
/// 1 + k bin k; the pairs per bin summed. Pooled sums over every pair of every sample
/// (since `pooled_samples` began; fewer than the series' samples after resuming a
/// checkpoint written before they existed) give the Cauchy-Schwarz-bounded normalisation,
/// and the sum over samples of N(N-1)/(2 L^2) the pairs uniform centres would give.
struct Curve {
    explicit Curve(long block = 0) : series(block) {}
    BlockSeries series;
    std::vector<long> pairs;
    double width = 2.0;
    std::vector<double> pooled_sum, pooled_square;
    std::vector<std::vector<double>> pooled_linear;  // [feature][bin]
    std::vector<long> pooled_pairs;
    long pooled_samples = 0;
    double uniform_density = 0.0;  // sum over samples of N(N-1)/(2 L^2)
    long density_samples = 0;

    void add(const PairBins& b, int n, double L);
    std::size_t bins() const { return series.components() > 0 ? series.components() - 1 : 0; }
    long pairs_in(std::size_t k) const { return k < pairs.size() ? pairs[k] : 0; }
    std::vector<double> centres() const;
    /// Pairs per bin over the pairs uniformly placed centres give (NaN without samples);
    /// samples the density sum lacks (an older checkpoint's) count at its mean.
    double pair_density(std::size_t k, PairGeometry g, double strip, double min_distance) const;
    /// Sum over pooled pairs of the products centred on `mean` (one per feature) over the
    /// same pairs' (f_i - mean)^2 + (f_j - mean)^2 halves: in [-1, 1] bin by bin.
    double pair_normalised(std::size_t k, const std::vector<double>& mean) const;
    /// Its share of the record's parts: the series, pairs and width in `curves`, the
    /// pooled sums in `pooled_pairs` (written after every older part of the record, so
    /// that a record without them still loads: they then start empty).
    void save(RecordPart part, std::ostream& out) const;
    void load(RecordPart part, std::istream& in);
};

/// What a curve's bins say about themselves (docs/physics.md, "Pair counts and bounds").
struct BinFlags {
    std::vector<double> density;
    std::vector<bool> sparse;
    long sparse_bins = 0;
};

/// G~_m(r) for m = 2, 4 (g2.csv, g4.csv), less S_m^2 of the order observable.
class GmObservable final : public PaperObservable {
public:
    GmObservable(const Settings& s, const OrderObservable& order)
        : s_(s), order_(order), curves_{Curve(s.block), Curve(s.block)} {}
    void sample(const PaperSample& s, std::string& row) override;
    void finish(const PaperReport& r) override;
    void save(RecordPart part, std::ostream& out) const override;
    void load(RecordPart part, std::istream& in) override;

private:
    const Settings& s_;
    const OrderObservable& order_;
    std::array<Curve, 2> curves_;
};

/// C_y(x) of the non-affine velocities along the flow (c_y.csv), and xi, its minimum (xi.csv).
class CyObservable final : public PaperObservable {
public:
    explicit CyObservable(const Settings& s) : s_(s), curve_(s.block) {}
    void sample(const PaperSample& s, std::string& row) override;
    void finish(const PaperReport& r) override;
    void save(RecordPart part, std::ostream& out) const override { curve_.save(part, out); }
    void load(RecordPart part, std::istream& in) override { curve_.load(part, in); }

private:
    void write_xi(const PaperReport& r, const std::vector<double>& x, const std::vector<double>& y,
                  const std::vector<bool>& flagged) const;
    const Settings& s_;
    Curve curve_;
};

/// C~_omega(r) of theta-dot (c_omega.csv), centred on the rotation observable's <theta-dot>.
class COmegaObservable final : public PaperObservable {
public:
    COmegaObservable(const Settings& s, const RotationObservable& rotation)
        : s_(s), rotation_(rotation), curve_(s.block) {}
    void sample(const PaperSample& s, std::string& row) override;
    void finish(const PaperReport& r) override;
    void save(RecordPart part, std::ostream& out) const override { curve_.save(part, out); }
    void load(RecordPart part, std::istream& in) override { curve_.load(part, in); }

private:
    const Settings& s_;
    const RotationObservable& rotation_;
    Curve curve_;
};

}  // namespace staples::paper
