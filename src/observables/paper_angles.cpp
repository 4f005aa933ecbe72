#include "paper_angles.hpp"

#include "io.hpp"
#include "observables_angles.hpp"

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

namespace staples::paper {
namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
}

OrderObservable::Result OrderObservable::result(std::size_t k, long samples) const {
    Result r{nan, nan, nan, nan, nan, nan};
    if (samples == 0) return r;
    const int m = orders[k];
    const BlockEstimate c = series_.estimate(2 * k), s = series_.estimate(2 * k + 1);
    const OrderParameter o = order_parameter(std::complex<double>{c.mean, s.mean}, m);
    r.S = o.S;
    r.angle = o.angle;
    r.c = c.mean;
    r.s = s.mean;
    const std::vector<double> bc = series_.block_means(2 * k), bs = series_.block_means(2 * k + 1);
    std::vector<double> S, A;
    const double period = 2 * std::numbers::pi / m;
    for (std::size_t b = 0; b < bc.size(); ++b) {
        const OrderParameter ob = order_parameter(std::complex<double>{bc[b], bs[b]}, m);
        S.push_back(ob.S);
        double a = ob.angle - o.angle;  // unwrap around the overall direction
        a -= period * std::round(a / period);
        A.push_back(o.angle + a);
    }
    r.S_err = plain_average(S).error;
    r.angle_err = plain_average(A).error;
    return r;
}

std::string OrderObservable::columns() const { return on_ ? ",S1,S2,theta2_deg,S4,theta4_deg" : ""; }

void OrderObservable::sample(const PaperSample& s, std::string& row) {
    std::vector<double> moments;
    for (int m : orders) {
        const auto mom = orientation_moment(s.state.theta, m);
        moments.push_back(mom.real());
        moments.push_back(mom.imag());
    }
    series_.add(moments);
    if (!on_) return;
    for (std::size_t k = 0; k < orders.size(); ++k) {
        const auto o = order_parameter(std::complex<double>{moments[2 * k], moments[2 * k + 1]}, orders[k]);
        row += "," + fmt(o.S);
        if (k > 0) row += "," + fmt(o.angle * 180 / std::numbers::pi);
    }
}

void OrderObservable::finish(const PaperReport& r) {
    if (!on_) return;
    std::string text = "m,S,S_err,theta_deg,theta_err_deg,cos_mean,sin_mean\n";
    const double deg = 180 / std::numbers::pi;
    for (std::size_t k = 0; k < orders.size(); ++k) {
        const Result o = result(k, r.samples);
        text += csv_row({static_cast<double>(orders[k]), o.S, o.S_err, o.angle * deg, o.angle_err * deg, o.c, o.s});
        const std::string m = std::to_string(orders[k]);
        r.json["S" + m] = json_number(o.S);
        r.json["S" + m + "_err"] = json_number(o.S_err);
        r.json["theta" + m + "_deg"] = json_number(o.angle * deg);
        r.json["theta" + m + "_deg_err"] = json_number(o.angle_err * deg);
    }
    write_file_atomic(r.outputs, r.dir / "order.csv", text, true);
}

void OrderObservable::save(RecordPart part, std::ostream& out) const {
    if (part != RecordPart::series) return;
    series_.save(out);
    out << '\n';
}

void OrderObservable::load(RecordPart part, std::istream& in) {
    if (part == RecordPart::series) series_.load(in);
}

void PThetaObservable::sample(const PaperSample& s, std::string&) {
    if (on_) series_.add(angle_density(s.state.theta, bins_));
}

void PThetaObservable::finish(const PaperReport& r) {
    if (!on_) return;
    const double width = 2 * std::numbers::pi / bins_;
    std::vector<double> iso(bins_, nan);
    if (r.shape) iso = isolated_angle_density(*r.shape, bins_);
    std::string text = "theta_lo,theta_hi,theta,P,P_err,P_isolated\n";
    for (int k = 0; k < bins_; ++k) {
        const BlockEstimate e = series_.estimate(static_cast<std::size_t>(k));
        text += csv_row({k * width, (k + 1) * width, (k + 0.5) * width, e.mean, e.error, iso[k]});
    }
    write_file_atomic(r.outputs, r.dir / "p_theta.csv", text, true);
}

void PThetaObservable::save(RecordPart part, std::ostream& out) const {
    if (part != RecordPart::series) return;
    series_.save(out);
    out << '\n';
}

void PThetaObservable::load(RecordPart part, std::istream& in) {
    if (part == RecordPart::series) series_.load(in);
}

}  // namespace staples::paper
