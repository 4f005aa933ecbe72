#include "frame_pattern.hpp"

#include <cctype>
#include <stdexcept>

namespace staples::render {

FramePattern::FramePattern(const std::string& pattern) : text_(pattern) {
    int fields = 0;
    std::string* literal = &prefix_;
    for (std::size_t at = 0; at < pattern.size(); ++at) {
        if (pattern[at] != '%') {
            *literal += pattern[at];
            continue;
        }
        if (at + 1 < pattern.size() && pattern[at + 1] == '%') {
            *literal += '%';
            ++at;
            continue;
        }
        std::size_t digit = at + 1;
        if (digit < pattern.size() && pattern[digit] == '0') {
            zero_padded_ = true;
            ++digit;
        }
        int width = 0;
        while (digit < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[digit]))) {
            width = 10 * width + (pattern[digit] - '0');
            if (width > 20) throw std::invalid_argument("frame number width above 20 in '" + pattern + "'");
            ++digit;
        }
        if (digit >= pattern.size() || pattern[digit] != 'd')
            throw std::invalid_argument("only %d, %Nd or %0Nd may appear in '" + pattern + "'");
        field_width_ = width;
        ++fields;
        literal = &suffix_;
        at = digit;
    }
    if (fields != 1)
        throw std::invalid_argument("pattern '" + pattern + "' needs exactly one frame number field like %05d");
}

std::string FramePattern::format(long index) const {
    std::string number = std::to_string(index);
    if (static_cast<int>(number.size()) < field_width_)
        number.insert(0, std::size_t(field_width_) - number.size(), zero_padded_ ? '0' : ' ');
    return prefix_ + number + suffix_;
}

}  // namespace staples::render
