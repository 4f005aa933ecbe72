#include "observables_stress.hpp"

#include <cmath>
#include <limits>
#include <map>

namespace staples {

std::vector<StrainWindow> strain_windows(const std::vector<double>& strain,
                                         const std::vector<std::vector<double>>& series, double width) {
    std::map<long long, std::vector<std::size_t>> groups;
    for (std::size_t i = 0; i < strain.size(); ++i)
        groups[static_cast<long long>(std::floor(strain[i] / width))].push_back(i);
    std::vector<StrainWindow> out;
    for (const auto& [k, members] : groups) {
        StrainWindow w;
        w.lo = static_cast<double>(k) * width;
        w.hi = w.lo + width;
        w.count = static_cast<long>(members.size());
        for (const auto& s : series) {
            double sum = 0;
            for (std::size_t i : members) sum += s[i];
            const double mean = sum / static_cast<double>(members.size());
            double ss = 0;
            for (std::size_t i : members) ss += (s[i] - mean) * (s[i] - mean);
            const double n = static_cast<double>(members.size());
            w.mean.push_back(mean);
            w.error.push_back(members.size() > 1 ? std::sqrt(ss / (n - 1) / n)
                                                 : std::numeric_limits<double>::quiet_NaN());
        }
        out.push_back(std::move(w));
    }
    return out;
}

}  // namespace staples
