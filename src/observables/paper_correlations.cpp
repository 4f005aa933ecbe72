#include "paper_correlations.hpp"

#include "checkpoint.hpp"
#include "error.hpp"
#include "io.hpp"
#include "paper_angles.hpp"
#include "paper_rotation.hpp"

#include <cmath>
#include <limits>

namespace staples::paper {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

BinFlags bin_flags(const Curve& c, PairGeometry g, const Settings& s) {
    BinFlags f;
    for (std::size_t k = 0; k < c.bins(); ++k) {
        f.density.push_back(c.pair_density(k, g, s.strip, s.min_pair_distance));
        f.sparse.push_back(sparse_bin(c.pairs_in(k), f.density.back(), s.min_pairs, s.min_pair_density));
        f.sparse_bins += f.sparse.back();
    }
    return f;
}

// The flags' counts and one warning line per kind into observables.json.
void report_flags(nlohmann::json& j, const std::string& name, const std::string& axis, const std::vector<double>& x,
                  const BinFlags& f, const std::vector<bool>* out_of_range, const std::string& normalised) {
    j[name + "_sparse_bins"] = f.sparse_bins;
    auto list = [&](const std::vector<bool>& which) {
        std::string xs;
        for (std::size_t k = 0; k < which.size() && k < x.size(); ++k)
            if (which[k]) xs += (xs.empty() ? "" : ", ") + fmt(x[k]);
        return xs;
    };
    if (f.sparse_bins > 0)
        j["warnings"].push_back(name + ": " + std::to_string(f.sparse_bins) + " sparse bin(s) (too few pairs) at " +
                                axis + " = " + list(f.sparse));
    if (!out_of_range) return;
    long n = 0;
    for (bool b : *out_of_range) n += b;
    j[name + "_out_of_range_bins"] = n;
    if (n > 0)
        j["warnings"].push_back(name + ": " + normalised + " outside [-1, 1] in " + std::to_string(n) + " bin(s) at " +
                                axis + " = " + list(*out_of_range));
}

// Rows: separation 0 (the i = j term), then the bin centres. Appended to the first
// four columns: pair_density, sparse (0/1).
std::string curve_text(const Curve& c, const std::string& name, double shift, double scale, const BinFlags& f,
                       long samples) {
    std::string text = "r," + name + "," + name + "_err,pairs,pair_density,sparse\n";
    const BlockEstimate s0 = c.series.estimate(0);
    text +=
        csv_row({0.0, (s0.mean - shift) * scale, s0.error * std::abs(scale), static_cast<double>(samples), nan, 0.0});
    for (std::size_t k = 0; k < c.bins(); ++k) {
        const BlockEstimate e = c.series.estimate(k + 1);
        text += csv_row({(k + 0.5) * c.width, (e.mean - shift) * scale, e.error * std::abs(scale),
                         static_cast<double>(c.pairs_in(k)), f.density[k], f.sparse[k] ? 1.0 : 0.0});
    }
    return text;
}

}  // namespace

void Curve::add(const PairBins& b, int n, double L) {
    std::vector<double> x{b.self_mean()};
    const std::vector<double> m = b.means();
    x.insert(x.end(), m.begin(), m.end());
    series.add(x);
    if (pairs.size() < b.count.size()) pairs.resize(b.count.size(), 0);
    for (std::size_t k = 0; k < b.count.size(); ++k) pairs[k] += b.count[k];
    width = b.width;
    const std::size_t nb = b.count.size();
    if (pooled_sum.size() < nb) {
        pooled_sum.resize(nb, 0.0);
        pooled_square.resize(nb, 0.0);
        pooled_pairs.resize(nb, 0);
    }
    if (pooled_linear.size() < b.linear.size()) pooled_linear.resize(b.linear.size());
    for (auto& l : pooled_linear)
        if (l.size() < nb) l.resize(nb, 0.0);
    for (std::size_t k = 0; k < nb; ++k) {
        pooled_sum[k] += b.sum[k];
        pooled_square[k] += b.square[k];
        pooled_pairs[k] += b.count[k];
        for (std::size_t f = 0; f < b.linear.size(); ++f) pooled_linear[f][k] += b.linear[f][k];
    }
    ++pooled_samples;
    uniform_density += 0.5 * n * (n - 1.0) / (L * L);
    ++density_samples;
}

std::vector<double> Curve::centres() const {
    std::vector<double> x;
    for (std::size_t k = 0; k < bins(); ++k) x.push_back((k + 0.5) * width);
    return x;
}

double Curve::pair_density(std::size_t k, PairGeometry g, double strip, double min_distance) const {
    const long samples = series.samples();
    if (density_samples == 0 || samples == 0) return nan;
    const double expected = uniform_density * static_cast<double>(samples) / static_cast<double>(density_samples) *
                            bin_area(g, static_cast<int>(k), width, strip, min_distance);
    return expected > 0 ? static_cast<double>(pairs_in(k)) / expected : nan;
}

double Curve::pair_normalised(std::size_t k, const std::vector<double>& mean) const {
    if (k >= pooled_pairs.size() || pooled_pairs[k] == 0) return nan;
    double num = pooled_sum[k], den = pooled_square[k];
    const double n = static_cast<double>(pooled_pairs[k]);
    for (std::size_t f = 0; f < mean.size() && f < pooled_linear.size(); ++f) {
        const double c = -2 * mean[f] * pooled_linear[f][k] + n * mean[f] * mean[f];
        num += c;
        den += c;
    }
    return den > 0 ? num / den : nan;
}

void Curve::save(RecordPart part, std::ostream& out) const {
    using ckpt::put;
    if (part == RecordPart::curves) {
        series.save(out);
        put(out, pairs);
        put(out, width);
        out << '\n';
    } else if (part == RecordPart::pooled_pairs) {
        put(out, pooled_sum);
        put(out, pooled_square);
        put(out, pooled_linear);
        put(out, pooled_pairs);
        put(out, pooled_samples);
        put(out, uniform_density);
        put(out, density_samples);
        out << '\n';
    }
}

void Curve::load(RecordPart part, std::istream& in) {
    using ckpt::get;
    if (part == RecordPart::curves) {
        series.load(in);
        get(in, pairs);
        get(in, width);
    } else if (part == RecordPart::pooled_pairs) {
        get(in, pooled_sum);
        get(in, pooled_square);
        get(in, pooled_linear);
        get(in, pooled_pairs);
        get(in, pooled_samples);
        get(in, uniform_density);
        get(in, density_samples);
        if (pooled_square.size() != pooled_sum.size() || pooled_pairs.size() != pooled_sum.size())
            throw InputError("checkpoint: observables: pooled pair sums of different lengths");
        for (const auto& l : pooled_linear)
            if (l.size() != pooled_sum.size())
                throw InputError("checkpoint: observables: pooled pair sums of different lengths");
    }
}

void GmObservable::sample(const PaperSample& s, std::string&) {
    if (!s_.on("g_m")) return;
    const std::vector<double>& theta = s.state.theta;
    for (int k = 0; k < 2; ++k) {
        const int m = k == 0 ? 2 : 4;
        std::vector<std::vector<double>> f(2, std::vector<double>(s.n));
        for (int i = 0; i < s.n; ++i) {
            f[0][i] = std::cos(m * theta[i]);
            f[1][i] = std::sin(m * theta[i]);
        }
        curves_[k].add(pair_products(s.state.position, s.box, f, PairGeometry::radial, s_.bin_width, s.r_max, s_.strip,
                                     s_.min_pair_distance),
                       s.n, s.state.L);
    }
}

void GmObservable::finish(const PaperReport& r) {
    if (!s_.on("g_m")) return;
    for (int k = 0; k < 2; ++k) {
        const OrderObservable::Result o = order_.result(k + 1, r.samples);  // m = 2, 4
        const double S2 = o.S * o.S;
        const std::string name = k == 0 ? "g2" : "g4";
        const BinFlags f = bin_flags(curves_[k], PairGeometry::radial, s_);
        write_file_atomic(r.outputs, r.dir / (name + ".csv"), curve_text(curves_[k], "G", S2, 1.0, f, r.samples), true);
        r.json[name + "_S_squared"] = json_number(S2);
        report_flags(r.json, name, "r", curves_[k].centres(), f, nullptr, "");
    }
}

void GmObservable::save(RecordPart part, std::ostream& out) const {
    for (const Curve& c : curves_) c.save(part, out);
}

void GmObservable::load(RecordPart part, std::istream& in) {
    for (Curve& c : curves_) c.load(part, in);
}

void CyObservable::sample(const PaperSample& s, std::string&) {
    if (!s_.on("c_y")) return;
    // Non-affine velocity v_i = F_i (k_d A = 1); the affine flow has no y part.
    std::vector<std::vector<double>> f(1, std::vector<double>(s.n));
    for (int i = 0; i < s.n; ++i) f[0][i] = s.report.forces.force[i].y();
    curve_.add(pair_products(s.state.position, s.box, f, PairGeometry::along_flow, s_.bin_width, s.r_max, s_.strip,
                             s_.min_pair_distance),
               s.n, s.state.L);
}

void CyObservable::finish(const PaperReport& r) {
    if (!s_.on("c_y")) return;
    // Appended to the first five columns: pair_density, sparse, out_of_range (0/1:
    // |C_y_norm| > 1), C_y_pair_norm (normalised by the same pairs' variance).
    std::string text = "x,C_y,C_y_err,C_y_norm,pairs,pair_density,sparse,out_of_range,C_y_pair_norm\n";
    const BlockSeries& c = curve_.series;
    const BlockEstimate s0 = c.estimate(0);
    const BinFlags f = bin_flags(curve_, PairGeometry::along_flow, s_);
    text += csv_row({0.0, s0.mean, s0.error, 1.0, static_cast<double>(r.samples), nan, 0.0, 0.0, 1.0});
    std::vector<double> x, y;
    std::vector<bool> out_of_range, flagged;
    for (std::size_t k = 0; k < curve_.bins(); ++k) {
        const BlockEstimate e = c.estimate(k + 1);
        x.push_back((k + 0.5) * curve_.width);
        y.push_back(e.mean);
        const double norm = e.mean / s0.mean;
        out_of_range.push_back(out_of_unit_range(norm));
        flagged.push_back(f.sparse[k]);
        text += csv_row({x.back(), e.mean, e.error, norm, static_cast<double>(curve_.pairs_in(k)), f.density[k],
                         f.sparse[k] ? 1.0 : 0.0, out_of_range.back() ? 1.0 : 0.0, curve_.pair_normalised(k, {})});
    }
    write_file_atomic(r.outputs, r.dir / "c_y.csv", text, true);
    report_flags(r.json, "c_y", "x", x, f, &out_of_range, "C_y_norm = C_y(x)/C_y(0)");
    r.json["c_y_pair_norm_samples"] = curve_.pooled_samples;
    write_xi(r, x, y, flagged);
}

// xi: the minimum of the mean curve over the bins not sparse; its error from the minima
// of block curves over the same bins.
void CyObservable::write_xi(const PaperReport& r, const std::vector<double>& x, const std::vector<double>& y,
                            const std::vector<bool>& flagged) const {
    const BlockSeries& c = curve_.series;
    const double xi = minimum_position(x, y, flagged);
    std::vector<double> block_xi;
    const std::size_t nb = c.block_means(0).size();
    std::vector<std::vector<double>> columns;
    for (std::size_t k = 0; k < curve_.bins(); ++k) columns.push_back(c.block_means(k + 1));
    for (std::size_t b = 0; b < nb; ++b) {
        std::vector<double> yb;
        for (const auto& col : columns) yb.push_back(b < col.size() ? col[b] : nan);
        block_xi.push_back(minimum_position(x, yb, flagged));
    }
    const BlockEstimate xe = plain_average(block_xi);
    write_file_atomic(r.outputs, r.dir / "xi.csv",
                      "xi,xi_err,blocks\n" + csv_row({xi, xe.error, static_cast<double>(xe.samples)}), true);
    r.json["xi"] = json_number(xi);
    r.json["xi_err"] = json_number(xe.error);
}

void COmegaObservable::sample(const PaperSample& s, std::string&) {
    if (!s_.on("c_omega") || !s.has_rates()) return;
    curve_.add(pair_products(s.state.position, s.box, {s.angular_velocities()}, PairGeometry::radial, s_.bin_width,
                             s.r_max, s_.strip, s_.min_pair_distance),
               s.n, s.state.L);
}

void COmegaObservable::finish(const PaperReport& r) {
    if (!s_.on("c_omega")) return;
    const BlockEstimate w = rotation_.mean_rate();
    const double scale = r.rate > 0 ? 1.0 / (r.rate * r.rate) : 1.0;
    const BinFlags f = bin_flags(curve_, PairGeometry::radial, s_);
    // Appended to curve_text's columns: C_omega_norm (C~_w(r)/C~_w(0)), out_of_range
    // (0/1: |C_omega_norm| > 1), C_omega_pair_norm (centred on <w>, normalised by the
    // same pairs' variance).
    const std::string text = curve_text(curve_, "C_omega", w.mean * w.mean, scale, f, r.samples);
    const BlockEstimate s0 = curve_.series.estimate(0);
    const double var = s0.mean - w.mean * w.mean;
    std::vector<std::string> lines;
    for (std::size_t at = 0, next; (next = text.find('\n', at)) != std::string::npos; at = next + 1)
        lines.push_back(text.substr(at, next - at));
    std::string out = lines[0] + ",C_omega_norm,out_of_range,C_omega_pair_norm\n";
    out += lines[1] + "," + fmt(1.0) + ",0," + fmt(1.0) + "\n";
    std::vector<bool> out_of_range;
    for (std::size_t k = 0; k < curve_.bins(); ++k) {
        const double norm = (curve_.series.estimate(k + 1).mean - w.mean * w.mean) / var;
        out_of_range.push_back(out_of_unit_range(norm));
        out += lines[k + 2] + "," + fmt(norm) + "," + (out_of_range.back() ? "1" : "0") + "," +
               fmt(curve_.pair_normalised(k, {w.mean})) + "\n";
    }
    write_file_atomic(r.outputs, r.dir / "c_omega.csv", out, true);
    report_flags(r.json, "c_omega", "r", curve_.centres(), f, &out_of_range, "C_omega_norm = C~_omega(r)/C~_omega(0)");
    r.json["c_omega_pair_norm_samples"] = curve_.pooled_samples;
    r.json["c_omega_0"] = json_number((s0.mean - w.mean * w.mean) * scale);
    r.json["c_omega_0_err"] = json_number(s0.error * scale);
    r.json["c_omega_scaled_by_rate"] = r.rate > 0;
}

}  // namespace staples::paper
