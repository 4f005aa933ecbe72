#pragma once
/// \file frame_pattern.hpp
/// File names of numbered frames from a printf-like pattern ("frames/frame_%05d.png"),
/// parsed once and formatted without handing user text to printf.

#include <string>

namespace staples::render {

/// A pattern with exactly one integer field `%d`, `%Nd` or `%0Nd`; `%%` is a literal %.
class FramePattern {
public:
    /// Parses `pattern`; throws std::invalid_argument when it has no field, more than one,
    /// or a conversion other than d.
    explicit FramePattern(const std::string& pattern);

    /// The file name of frame `index`.
    std::string format(long index) const;
    /// The pattern as written.
    const std::string& text() const { return text_; }

private:
    std::string text_;
    std::string prefix_;
    std::string suffix_;
    int field_width_ = 0;
    bool zero_padded_ = false;
};

}  // namespace staples::render
