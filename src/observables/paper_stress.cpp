#include "paper_stress.hpp"

#include "checkpoint.hpp"
#include "io.hpp"

#include <cmath>
#include <limits>

namespace staples::paper {
namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
enum Str { s_pxx, s_pxy, s_pyx, s_pyy, s_p, s_sigma, s_z, s_energy, str_count };
constexpr const char* windows_file = "stress_windows.csv";
}  // namespace

void StressObservable::Window::add(const std::array<double, 3>& x) {
    ++count;
    for (std::size_t k = 0; k < 3; ++k) {
        sum[k] += x[k];
        const double d = x[k] - mean[k];
        mean[k] += d / static_cast<double>(count);
        m2[k] += d * (x[k] - mean[k]);
    }
}

void StressObservable::begin(const std::filesystem::path& dir, OutputSet& outputs) const {
    if (on_)
        write_file_atomic(outputs, dir / windows_file,
                          "strain_lo,strain_hi,strain,samples,p,p_err,sigma,sigma_err,z,z_err,mu\n", true);
}

void StressObservable::sample(const PaperSample& s, std::string& row) {
    if (!on_) return;
    const Eigen::Matrix2d& P = s.report.stress;
    const double p = s.report.pressure(), sigma = -P(0, 1), z = s.report.mean_contact_number();
    const double energy = s.report.energy / s.n;
    series_.add({P(0, 0), P(0, 1), P(1, 0), P(1, 1), p, sigma, z, energy});
    row += "," + fmt(p) + "," + fmt(sigma) + "," + fmt(z) + "," + fmt(energy);
    add_to_window(s.state.strain, {p, sigma, z});
}

void StressObservable::add_to_window(double strain, const std::array<double, 3>& x) {
    const auto k = static_cast<long long>(std::floor(strain / strain_window_));
    if (window_.open && window_.index != k) close_window();
    if (!window_.open) {
        window_ = Window{};
        window_.open = true;
        window_.index = k;
    }
    window_.add(x);
}

void StressObservable::close_window() {
    if (!window_.open) return;
    const Window& w = window_;
    const double lo = static_cast<double>(w.index) * strain_window_, hi = lo + strain_window_;
    const double n = static_cast<double>(w.count);
    std::array<double, 3> mean{}, err{};
    for (std::size_t k = 0; k < 3; ++k) {
        mean[k] = w.sum[k] / n;
        err[k] = w.count > 1 ? std::sqrt(w.m2[k] / (n - 1) / n) : nan;
    }
    append_file(dir_ / windows_file, csv_row({lo, hi, 0.5 * (lo + hi), n, mean[0], err[0], mean[1], err[1], mean[2],
                                              err[2], mean[1] / mean[0]}));
    window_ = Window{};
}

void StressObservable::finish(const PaperReport& r) {
    close_window();
    if (!on_) return;
    std::string text = "quantity,mean,error\n";
    auto line = [&](const std::string& q, const BlockEstimate& e, double scale = 1.0) {
        text += q + "," + fmt(e.mean * scale) + "," + fmt(e.error * scale) + "\n";
        r.json[q] = json_number(e.mean * scale);
        r.json[q + "_err"] = json_number(e.error * scale);
    };
    const BlockEstimate p = series_.estimate(s_p);
    line("p", p);
    line("sigma", series_.estimate(s_sigma));
    line("mu", series_.ratio(s_sigma, s_p));
    line("p_over_rate", p, r.rate > 0 ? 1.0 / r.rate : nan);
    line("z", series_.estimate(s_z));
    line("energy", series_.estimate(s_energy));
    line("Pxx", series_.estimate(s_pxx));
    line("Pxy", series_.estimate(s_pxy));
    line("Pyx", series_.estimate(s_pyx));
    line("Pyy", series_.estimate(s_pyy));
    write_file_atomic(r.outputs, r.dir / "stress.csv", text, true);
}

void StressObservable::save(RecordPart part, std::ostream& out) const {
    using ckpt::put;
    if (part == RecordPart::file_lengths) {
        put(out, on_ ? file_bytes(dir_ / windows_file) : 0LL);
    } else if (part == RecordPart::series) {
        series_.save(out);
        out << '\n';
    } else if (part == RecordPart::window) {
        put(out, window_.open);
        put(out, window_.index);
        put(out, window_.count);
        for (const auto* a : {&window_.sum, &window_.mean, &window_.m2})
            for (double x : *a) put(out, x);
    }
}

void StressObservable::load(RecordPart part, std::istream& in) {
    if (part == RecordPart::file_lengths) {
        file_bytes_ = ckpt::integer(in, 0, 1LL << 62);
    } else if (part == RecordPart::series) {
        series_.load(in);
    } else if (part == RecordPart::window) {
        ckpt::get(in, window_.open);
        window_.index = ckpt::integer(in, -(1LL << 62), 1LL << 62);
        ckpt::get(in, window_.count);
        for (auto* a : {&window_.sum, &window_.mean, &window_.m2})
            for (double& x : *a) x = ckpt::real(in);
    }
}

void StressObservable::restore_files(const std::filesystem::path& dir) const {
    if (on_) truncate_file(dir / windows_file, file_bytes_);
}

}  // namespace staples::paper
