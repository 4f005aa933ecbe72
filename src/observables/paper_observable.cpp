#include "paper_observable.hpp"

#include "error.hpp"
#include "observables_rotation.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace staples::paper {

const std::vector<double>& PaperSample::angular_velocities() const {
    if (!rates_) rates_ = staples::angular_velocities(state, report.forces, instant.shear_rate);
    return *rates_;
}

std::string fmt(double x) {
    if (!std::isfinite(x)) return "nan";
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.10g", x);
    return buf;
}

std::string csv_row(std::initializer_list<double> v) {
    std::string r;
    for (double x : v) r += (r.empty() ? "" : ",") + fmt(x);
    return r + "\n";
}

double json_number(double x) { return std::isfinite(x) ? x : std::numeric_limits<double>::quiet_NaN(); }

long long file_bytes(const std::filesystem::path& path) {
    std::error_code ec;
    const auto n = std::filesystem::file_size(path, ec);
    return ec ? 0 : static_cast<long long>(n);
}

void append_file(const std::filesystem::path& path, const std::string& text) {
    std::FILE* f = std::fopen(path.c_str(), "ab");
    if (!f) throw InputError(located(path.string(), 0, "", "cannot append"));
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
}

void truncate_file(const std::filesystem::path& path, long long bytes) {
    std::error_code e;
    const auto size = std::filesystem::file_size(path, e);
    if (e || static_cast<long long>(size) < bytes)
        throw InputError(located(path.string(), 0, "", "shorter than the checkpoint says: cannot resume"));
    std::filesystem::resize_file(path, static_cast<std::uintmax_t>(bytes));
}

}  // namespace staples::paper
