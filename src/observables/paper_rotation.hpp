#pragma once
// Rotation under shear ("omega"): the averages of theta-dot_i and their cross-checks
// (observables_rotation.hpp), omega.csv. Sampled when "c_omega" alone is on too, which
// centres on <theta-dot>.

#include "observables_blocks.hpp"
#include "observables_rotation.hpp"
#include "paper_observable.hpp"

namespace staples::paper {

class RotationObservable final : public PaperObservable {
public:
    explicit RotationObservable(const Settings& s)
        : write_(s.on("omega")), sample_(s.on("omega") || s.on("c_omega")), series_(s.block) {}
    /// <theta-dot_i> over the samples.
    BlockEstimate mean_rate() const;

    std::string columns() const override { return sample_ ? ",mean_rate,mean_f" : ""; }
    void sample(const PaperSample& s, std::string& row) override;
    void finish(const PaperReport& r) override;
    void save(RecordPart part, std::ostream& out) const override;
    void load(RecordPart part, std::istream& in) override;

private:
    bool write_, sample_;
    // The components: w_dtheta, w_dt are the increments of the mean unwrapped angle and of
    // time since the previous sample (none at the first); w_stress -<tau>/I from the
    // antisymmetric stress; w_step <theta-dot_i> over the step that reached the sample. A
    // run resumed from a checkpoint of the layout before them has them from then on only.
    BlockSeries series_;
    AngleIncrements increments_;  // omega-bar from the unwrapped angles
};

}  // namespace staples::paper
