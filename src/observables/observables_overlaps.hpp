#pragma once
/// \file observables_overlaps.hpp
/// The distribution of contact overlaps (issue 26, item 4): the overlap of a contact is
/// 1 - d/D (d: the closest distance of the two rod axes), and a harmonic model is only
/// trusted where most overlaps are small. The opt-in measurement columns
/// `overlap_gt_0.1`, `overlap_gt_0.3`, `overlap_gt_0.5` (docs/outputs.md) and
/// `staples eval` report the fraction of contacts above each threshold, beside the
/// largest overlap (`max_overlap`).

#include "forces.hpp"

#include <array>
#include <optional>
#include <string>

namespace staples {

/// The thresholds of the overlap columns, in units of D.
inline constexpr std::array<double, 3> overlap_thresholds = {0.1, 0.3, 0.5};

/// Fraction of the report's contacts whose overlap exceeds `threshold` (strictly); 0
/// when there are no contacts (as max_overlap is).
double overlap_fraction(const ContactReport& report, double threshold);

/// The column name of a threshold: "overlap_gt_0.1".
std::string overlap_column(double threshold);

/// The threshold a column name stands for, or nothing when it is not an overlap column.
std::optional<double> overlap_column_threshold(const std::string& column);

}  // namespace staples
