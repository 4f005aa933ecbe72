#include "paper_rotation.hpp"

#include "checkpoint.hpp"
#include "io.hpp"

#include <cmath>
#include <limits>

namespace staples::paper {
namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
enum Rot { w_mean, w_abs, w_sq, f_mean, w_elastic, w_dtheta, w_dt, w_stress, w_step, rot_count };
}  // namespace

BlockEstimate RotationObservable::mean_rate() const { return series_.estimate(w_mean); }

void RotationObservable::sample(const PaperSample& s, std::string& row) {
    if (!sample_) return;
    const RotationSample r = rotation_sample(s.state, s.report.forces, s.angular_velocities());
    const auto step = increments_.add(s.state.time, mean_angle(s.state));
    series_.add({r.mean_rate, r.mean_abs_rate, r.mean_square, r.mean_f, r.mean_elastic, step ? step->dtheta : nan,
                 step ? step->dt : nan, elastic_rate_from_stress(s.state, s.report.stress), s.mean_step_rate()});
    row += "," + fmt(r.mean_rate) + "," + fmt(r.mean_f);
}

void RotationObservable::finish(const PaperReport& r) {
    if (!write_) return;
    const double g = r.rate > 0 ? r.rate : nan;
    const BlockEstimate w = series_.estimate(w_mean), a = series_.estimate(w_abs), f = series_.estimate(f_mean),
                        el = series_.estimate(w_elastic), sq = series_.estimate(w_sq);
    // <w^2> - <w>^2; its error is that of <w^2> (a constant shift of every sample).
    const double var = sq.mean - w.mean * w.mean, var_err = sq.error;
    std::string text = "quantity,mean,error\n";
    auto line = [&](const std::string& q, double m, double e) {
        text += q + "," + fmt(m) + "," + fmt(e) + "\n";
        r.json[q] = json_number(m);
        r.json[q + "_err"] = json_number(e);
    };
    line("omega_bar_over_rate", std::abs(w.mean) / g, w.error / g);
    line("mean_f", f.mean, f.error);
    line("elastic_over_rate", -el.mean / g, el.error / g);
    line("mean_abs_rate_over_rate", a.mean / g, a.error / g);
    line("variance_over_rate2", var / (g * g), var_err / (g * g));
    line("mean_rate", w.mean, w.error);
    line("isolated_ratio", r.shape ? r.shape->isolated_rotation_ratio() : nan, 0.0);
    // Cross-checks (docs/physics.md): omega-bar from the unwrapped change of theta over
    // the sampled window, and the collision part from the antisymmetric stress.
    const BlockEstimate u = series_.ratio(w_dtheta, w_dt), st = series_.estimate(w_stress);
    line("omega_bar_unwrapped_over_rate", std::abs(u.mean) / g, u.error / g);
    line("mean_rate_unwrapped", u.mean, u.error);
    line("elastic_from_stress_over_rate", st.mean / g, st.error / g);
    // And omega-bar from the steps that reached the samples: the rate each staple moved
    // at, free of the error of the step in the rates at the sampled state.
    const BlockEstimate sr = series_.estimate(w_step);
    line("omega_bar_step_over_rate", std::abs(sr.mean) / g, sr.error / g);
    line("mean_rate_step", sr.mean, sr.error);
    const BlockEstimate dt = series_.estimate(w_dt);
    r.json["unwrapped_time"] = json_number(dt.samples > 0 ? dt.mean * static_cast<double>(dt.samples) : 0.0);
    r.json["unwrapped_intervals"] = dt.samples;
    write_file_atomic(r.outputs, r.dir / "omega.csv", text, true);
}

void RotationObservable::save(RecordPart part, std::ostream& out) const {
    if (part == RecordPart::series) {
        series_.save(out);
        out << '\n';
    } else if (part == RecordPart::angle_increments) {
        ckpt::put(out, increments_.has_previous);
        ckpt::put(out, increments_.previous_time);
        ckpt::put(out, increments_.previous_mean_angle);
    }
}

void RotationObservable::load(RecordPart part, std::istream& in) {
    if (part == RecordPart::series) {
        series_.load(in);
    } else if (part == RecordPart::angle_increments) {
        ckpt::get(in, increments_.has_previous);
        increments_.previous_time = ckpt::real(in);
        increments_.previous_mean_angle = ckpt::real(in);
    }
}

}  // namespace staples::paper
