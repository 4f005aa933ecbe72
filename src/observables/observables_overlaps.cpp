#include "observables_overlaps.hpp"

#include <cstdio>

namespace staples {

double overlap_fraction(const ContactReport& report, double threshold) {
    if (report.contacts.empty()) return 0.0;
    long above = 0;
    for (const ContactRecord& c : report.contacts) above += c.overlap > threshold;
    return static_cast<double>(above) / static_cast<double>(report.contacts.size());
}

std::string overlap_column(double threshold) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "overlap_gt_%g", threshold);
    return buf;
}

std::optional<double> overlap_column_threshold(const std::string& column) {
    for (double t : overlap_thresholds)
        if (column == overlap_column(t)) return t;
    return std::nullopt;
}

}  // namespace staples
