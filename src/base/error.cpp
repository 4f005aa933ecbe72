#include "error.hpp"

namespace staples {

std::string located(const std::string& file, int line, const std::string& key, const std::string& message) {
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

namespace {
std::atomic<const std::atomic<bool>*> current_stop{nullptr};
}

void set_stop_flag(const std::atomic<bool>* flag) { current_stop.store(flag); }

const std::atomic<bool>* stop_flag() { return current_stop.load(); }

void poll_stop(const char* what) {
    const std::atomic<bool>* f = current_stop.load();
    if (f && f->load()) throw Interrupted(std::string("interrupted during ") + what);
}

}  // namespace staples

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>

namespace staples {

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
    // Optimal string alignment: insertions, deletions, substitutions, adjacent swaps.
    const std::size_t n = a.size(), m = b.size();
    std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1, 0));
    for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
    auto low = [](char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); };
    for (std::size_t i = 1; i <= n; ++i)
        for (std::size_t j = 1; j <= m; ++j) {
            const std::size_t cost = low(a[i - 1]) == low(b[j - 1]) ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && low(a[i - 1]) == low(b[j - 2]) && low(a[i - 2]) == low(b[j - 1]))
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[n][m];
}

}  // namespace

std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
    if (word.empty() || word.size() > 200) return "";
    const std::size_t limit = word.size() <= 4 ? 1 : std::min<std::size_t>(3, (word.size() + 2) / 3);
    std::string best;
    std::size_t best_d = limit + 1;
    for (const auto& c : candidates) {
        if (c == word) continue;
        const std::size_t dist = edit_distance(word, c);
        if (dist < best_d) {
            best_d = dist;
            best = c;
        }
    }
    return best_d <= limit ? best : "";
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
    const std::string n = nearest(word, candidates);
    return n.empty() ? "" : "; did you mean `" + n + "`?";
}

std::string os_reason() { return std::strerror(errno); }

}  // namespace staples
