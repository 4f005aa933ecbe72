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

}  // namespace staples::paper
