#include "view_script.hpp"

#include "staples/error.hpp"
#include "staples/io.hpp"

#include <algorithm>
#include <sstream>

namespace staples::ui {

const std::vector<std::string>& setting_keys() {
    static const std::vector<std::string> keys = {"protocol",    "target_phi",   "compression_rate",
                                                  "shear_rate",  "integrator",   "dt",
                                                  "skin",        "speed",        "N",
                                                  "A",           "drag",         "phi0",
                                                  "seed",        "color",        "contacts",
                                                  "images",      "overlay",      "ui_scale",
                                                  "canvas_only", "record_every", "record_clock",
                                                  "controls",    "plots"};
    return keys;
}

std::vector<ScriptCommand> read_script(const std::filesystem::path& file) {
    return parse_script(read_file(file), file.string());
}

std::vector<ScriptCommand> parse_script(const std::string& script, const std::string& file) {
    std::istringstream text(script);
    std::vector<ScriptCommand> commands;
    std::string line;
    for (int number = 1; std::getline(text, line); ++number) {
        if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
        std::istringstream words(line);
        std::vector<std::string> w;
        for (std::string word; words >> word;) w.push_back(word);
        if (w.empty()) continue;
        const std::string where = file + ":" + std::to_string(number);
        auto fail = [&](const std::string& message) { throw InputError(where + ": " + message); };
        if (w.size() < 3 || w[0] != "at") fail("expected 'at FRAME COMMAND ...'");
        ScriptCommand c;
        c.where = where;
        try {
            std::size_t used = 0;
            c.frame = std::stol(w[1], &used);
            if (used != w[1].size() || c.frame < 0) throw std::invalid_argument("frame");
        } catch (const std::exception&) {
            fail("'" + w[1] + "' is not a frame number (0, 1, ...)");
        }
        c.verb = w[2];
        c.args.assign(w.begin() + 3, w.end());
        std::size_t want = 0;
        if (c.verb == "set")
            want = 2;
        else if (c.verb == "preset" || c.verb == "screenshot" || c.verb == "record" || c.verb == "layout")
            want = 1;
        else if (c.verb != "pause" && c.verb != "resume" && c.verb != "step" && c.verb != "reset" &&
                 c.verb != "clear" && c.verb != "stop" && c.verb != "quit")
            fail("unknown command '" + c.verb + "'" +
                 did_you_mean(c.verb, {"set", "pause", "resume", "step", "reset", "clear", "preset", "screenshot",
                                       "layout", "record", "stop", "quit"}) +
                 " (set, pause, resume, step, reset, clear, preset, screenshot, layout, record, stop, quit)");
        if (c.verb == "preset") {
            // Preset names have spaces: the rest of the line is the name.
            std::string name;
            for (std::size_t k = 3; k < w.size(); ++k) name += (k > 3 ? " " : "") + w[k];
            c.args = {name};
        }
        if (c.args.size() != want || (want == 1 && c.args[0].empty()))
            fail("'" + c.verb + "' takes " + std::to_string(want) + " argument(s)");
        if (c.verb == "set" &&
            std::find(setting_keys().begin(), setting_keys().end(), c.args[0]) == setting_keys().end()) {
            std::string keys;
            for (const auto& k : setting_keys()) keys += (keys.empty() ? "" : ", ") + k;
            fail("unknown setting '" + c.args[0] + "'" + did_you_mean(c.args[0], setting_keys()) + " (" + keys + ")");
        }
        commands.push_back(std::move(c));
    }
    std::stable_sort(commands.begin(), commands.end(),
                     [](const ScriptCommand& a, const ScriptCommand& b) { return a.frame < b.frame; });
    return commands;
}

}  // namespace staples::ui
