#include "paper_fabric.hpp"

#include "io.hpp"
#include "observables_fabric.hpp"

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

namespace staples::paper {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t stride = 5;  // per tensor: xx, xy, yy, trace, dlambda; then z
// Then R-hat's split (observables_fabric.hpp): the real and imaginary parts of D, the
// shape part, the rest and <b>, each sample (added after z, so a checkpoint of the layout
// before them loads; they then count from the resume on).
constexpr std::size_t split_offset = 2 * stride + 1;

}  // namespace

void FabricObservable::sample(const PaperSample& s, std::string& row) {
    if (!on_) return;
    const FabricTensors t = fabric_tensors(s.report, s.n);
    const Eigen::Matrix2d* m[2] = {&t.unit, &t.literal};
    std::vector<double> x;
    for (int k = 0; k < 2; ++k) {
        const Eigen::Matrix2d& R = *m[k];
        x.insert(x.end(), {R(0, 0), R(0, 1), R(1, 1), R(0, 0) + R(1, 1), fabric_anisotropy(R).delta});
    }
    x.push_back(s.report.mean_contact_number());
    row += "," + fmt(x.back()) + "," + fmt(x[4]);
    const FabricSplit sp = fabric_split(s.report, s.state.theta);
    for (std::complex<double> c : {sp.total, sp.shape, sp.rest, sp.body}) x.insert(x.end(), {c.real(), c.imag()});
    series_.add(x);
}

void FabricObservable::finish(const PaperReport& r) {
    if (!on_) return;
    std::string text = "quantity,mean,error\n";
    const Line line = [&](const std::string& q, double m, double e) {
        text += q + "," + fmt(m) + "," + fmt(e) + "\n";
        r.json["fabric_" + q] = json_number(m);
        r.json["fabric_" + q + "_err"] = json_number(e);
    };
    write_tensors(line, r.samples);
    const BlockEstimate z = series_.estimate(2 * stride);
    line("z", z.mean, z.error);
    write_split(line, r.json);
    write_file_atomic(r.outputs, r.dir / "fabric.csv", text, true);
}

// Each tensor's components, its anisotropy and direction of the mean tensor, errors from
// the block tensors.
void FabricObservable::write_tensors(const Line& line, long samples) const {
    const char* prefix[2] = {"Rhat_", "R_"};
    for (std::size_t k = 0; k < 2; ++k) {
        const std::size_t o = k * stride;
        const BlockEstimate xx = series_.estimate(o), xy = series_.estimate(o + 1), yy = series_.estimate(o + 2);
        const std::string p = prefix[k];
        line(p + "xx", xx.mean, xx.error);
        line(p + "xy", xy.mean, xy.error);
        line(p + "yy", yy.mean, yy.error);
        const BlockEstimate t = series_.estimate(o + 3);
        line(p + "trace", t.mean, t.error);
        const BlockEstimate d = series_.estimate(o + 4);
        line(p + "dlambda", d.mean, d.error);
        Eigen::Matrix2d R;
        R << xx.mean, xy.mean, xy.mean, yy.mean;
        const FabricAnisotropy a = samples > 0 ? fabric_anisotropy(R) : FabricAnisotropy{nan, nan, nan, nan};
        const auto bxx = series_.block_means(o), bxy = series_.block_means(o + 1), byy = series_.block_means(o + 2);
        std::vector<double> bd, ba;
        for (std::size_t b = 0; b < bxx.size(); ++b) {
            Eigen::Matrix2d Rb;
            Rb << bxx[b], bxy[b], bxy[b], byy[b];
            const FabricAnisotropy ab = fabric_anisotropy(Rb);
            bd.push_back(ab.delta);
            double da = ab.angle - a.angle;
            da -= std::numbers::pi * std::round(da / std::numbers::pi);
            ba.push_back(a.angle + da);
        }
        line(p + "dlambda_of_mean", a.delta, plain_average(bd).error);
        line(p + "angle_deg", a.angle * 180 / std::numbers::pi, plain_average(ba).error * 180 / std::numbers::pi);
    }
}

// R-hat's shape part and the rest (observables_fabric.hpp): Delta-lambda and lambda1's
// angle of each mean amplitude, errors from the block amplitudes; the total of the
// same samples beside them, and <b> in the body frame.
void FabricObservable::write_split(const Line& line, nlohmann::json& j) const {
    const char* names[4] = {"split_total_", "shape_", "rest_", "body_"};
    const double deg = 180 / std::numbers::pi;
    for (std::size_t k = 0; k < 4; ++k) {
        const std::size_t o = split_offset + 2 * k;
        const BlockEstimate re = series_.estimate(o), im = series_.estimate(o + 1);
        const FabricAnisotropy a =
            re.samples > 0 ? amplitude_anisotropy({re.mean, im.mean}) : FabricAnisotropy{nan, nan, nan, nan};
        const auto bre = series_.block_means(o), bim = series_.block_means(o + 1);
        std::vector<double> bd, ba;
        for (std::size_t b = 0; b < bre.size() && b < bim.size(); ++b) {
            if (!std::isfinite(bre[b]) || !std::isfinite(bim[b])) continue;
            const FabricAnisotropy ab = amplitude_anisotropy({bre[b], bim[b]});
            bd.push_back(ab.delta);
            double da = ab.angle - a.angle;
            da -= std::numbers::pi * std::round(da / std::numbers::pi);
            ba.push_back(a.angle + da);
        }
        line(std::string(names[k]) + "dlambda", a.delta, plain_average(bd).error);
        line(std::string(names[k]) + "angle_deg", a.angle * deg, plain_average(ba).error * deg);
    }
    j["fabric_split_samples"] = series_.estimate(split_offset).samples;
}

void FabricObservable::save(RecordPart part, std::ostream& out) const {
    if (part != RecordPart::series) return;
    series_.save(out);
    out << '\n';
}

void FabricObservable::load(RecordPart part, std::istream& in) {
    if (part == RecordPart::series) series_.load(in);
}

}  // namespace staples::paper
