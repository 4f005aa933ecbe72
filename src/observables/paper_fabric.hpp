#pragma once
// The contact fabric ("fabric"): R-hat and R, their anisotropy and direction, z, and
// R-hat's split into the shape part and the rest (observables_fabric.hpp); fabric.csv.

#include "observables_blocks.hpp"
#include "paper_observable.hpp"

#include <functional>

namespace staples::paper {

class FabricObservable final : public PaperObservable {
public:
    explicit FabricObservable(const Settings& s) : on_(s.on("fabric")), series_(s.block) {}
    std::string columns() const override { return on_ ? ",z_fabric,dlambda" : ""; }
    void sample(const PaperSample& s, std::string& row) override;
    void finish(const PaperReport& r) override;
    void save(RecordPart part, std::ostream& out) const override;
    void load(RecordPart part, std::istream& in) override;

private:
    using Line = std::function<void(const std::string&, double, double)>;
    void write_tensors(const Line& line, long samples) const;
    void write_split(const Line& line, nlohmann::json& j) const;
    bool on_;
    BlockSeries series_;  // two tensors of `stride` components, then z, then the split
};

}  // namespace staples::paper
