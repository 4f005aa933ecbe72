#include "error.hpp"

namespace staples {

std::string located(const std::string& file, int line, const std::string& key,
                    const std::string& message) {
    std::string out;
    out.reserve(file.size() + key.size() + message.size() + 16);
    out.append(file);
    if (line > 0) out.append(":").append(std::to_string(line));
    if (!key.empty()) {
        if (!out.empty()) out.append(": ");
        out.append(key);
    }
    if (!out.empty()) out.append(": ");
    out.append(message);
    return out;
}

}  // namespace staples
