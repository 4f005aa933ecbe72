#include "frame_settings.hpp"

#include "staples/error.hpp"
#include "staples/scene_keys.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>

namespace staples::render {
namespace {

class TableReader {
public:
    explicit TableReader(const FrameSettings& settings) : settings_(settings) {}

    [[noreturn]] void fail(const std::string& key, const std::string& message) const {
        throw InputError(settings_.located_message(key, message));
    }

    double number(const std::string& key, const toml::node& node) const {
        if (auto value = node.value<double>(); value && (node.is_floating_point() || node.is_integer())) {
            if (!std::isfinite(*value)) fail(key, "must be finite");
            return *value;
        }
        fail(key, "must be a number");
    }
    double positive(const std::string& key, const toml::node& node) const {
        const double value = number(key, node);
        if (!(value > 0.0)) fail(key, "must be positive");
        return value;
    }
    long integer(const std::string& key, const toml::node& node, long lowest, long highest) const {
        const auto value = node.value_exact<std::int64_t>();
        if (!value) fail(key, "must be an integer");
        if (*value < lowest || *value > highest)
            fail(key, "must be in " + std::to_string(lowest) + ".." + std::to_string(highest));
        return long(*value);
    }
    bool boolean(const std::string& key, const toml::node& node) const {
        const auto value = node.value_exact<bool>();
        if (!value) fail(key, "must be true or false");
        return *value;
    }
    std::string text(const std::string& key, const toml::node& node) const {
        const auto value = node.value_exact<std::string>();
        if (!value) fail(key, "must be a string");
        return *value;
    }
    std::vector<double> numbers(const std::string& key, const toml::node& node, std::size_t count) const {
        const toml::array* array = node.as_array();
        if (array == nullptr || array->size() != count)
            fail(key, "must be an array of " + std::to_string(count) + " numbers");
        std::vector<double> values;
        for (const toml::node& element : *array) values.push_back(number(key, element));
        return values;
    }

private:
    const FrameSettings& settings_;
};

void set_cadence(FrameSettings& settings, const TableReader& reader, const std::string& key, const toml::node& node,
                 Clock clock, bool& cadence_seen) {
    if (cadence_seen) reader.fail(key, "give only one of every, every_strain, every_phi");
    cadence_seen = true;
    settings.cadence = {clock, reader.positive(key, node)};
}

}  // namespace

std::string FrameSettings::located_message(const std::string& key, const std::string& message) const {
    if (const auto name = origin.names.find(key); name != origin.names.end())
        return located(origin.source, 0, origin.key_prefix + name->second, message);
    const auto line = origin.lines.find(key);
    if (origin.from_set.count(key)) return located("--set", 0, origin.key_prefix + key, message);
    return located(origin.source, line != origin.lines.end() ? line->second : 0,
                   key.empty() ? origin.table_key : origin.key_prefix + key, message);
}

FrameSettings parse_frame_settings(const toml::table& render_table, const std::string& scene_file,
                                   const std::set<std::string>& overridden) {
    FrameSettings settings;
    settings.origin.source = scene_file;
    for (const std::string& key : overridden)
        if (key.rfind("render.", 0) == 0) settings.origin.from_set.insert(key.substr(7));
    settings.origin.key_prefix = "render.";
    settings.origin.table_key = "render";
    settings.origin.lines[""] = int(render_table.source().begin.line);
    for (auto&& [key, node] : render_table)
        settings.origin.lines[std::string(key.str())] = int(node.source().begin.line);
    const TableReader reader(settings);

    bool cadence_seen = false;
    const std::vector<std::string> known = section_keys("render");  // scene_keys.hpp
    for (auto&& [toml_key, node] : render_table) {
        const std::string key(toml_key.str());
        if (std::find(known.begin(), known.end(), key) == known.end())
            reader.fail(key, "unknown key" + did_you_mean(key, known));
        if (key == "every")
            set_cadence(settings, reader, key, node, Clock::time, cadence_seen);
        else if (key == "every_strain")
            set_cadence(settings, reader, key, node, Clock::strain, cadence_seen);
        else if (key == "every_phi")
            set_cadence(settings, reader, key, node, Clock::phi, cadence_seen);
        else if (key == "width")
            settings.width = int(reader.integer(key, node, 16, 8192));
        else if (key == "height")
            settings.height = int(reader.integer(key, node, 16, 8192));
        else if (key == "color") {
            const std::string name = reader.text(key, node);
            const auto mode = parse_color_mode(name);
            if (!mode) reader.fail(key, "unknown colour mode '" + name + "' (" + color_mode_names() + ")");
            settings.style.color = *mode;
        } else if (key == "color_range") {
            const auto range = reader.numbers(key, node, 2);
            if (!(range[1] > range[0])) reader.fail(key, "needs lower < upper");
            settings.style.color_range = std::array<double, 2>{range[0], range[1]};
        } else if (key == "contacts")
            settings.style.contact_network = reader.boolean(key, node);
        else if (key == "images")
            settings.style.periodic_images = reader.boolean(key, node);
        else if (key == "overlay")
            settings.style.overlay = reader.boolean(key, node);
        else if (key == "window") {
            const auto window = reader.numbers(key, node, 3);
            if (!(window[2] > 0.0)) reader.fail(key, "width (third number) must be positive");
            settings.style.window = ViewWindow{window[0], window[1], window[2]};
        } else if (key == "png") {
            settings.png_pattern = reader.text(key, node);
        } else if (key == "video") {
            const std::filesystem::path file = reader.text(key, node);
            if (!is_video_file(file)) reader.fail(key, "must end in .mp4 (H.264) or .mpg (MPEG-1)");
            settings.video = file;
        } else if (key == "fps")
            settings.video_settings.fps = reader.positive(key, node);
        else if (key == "crf")
            settings.video_settings.crf = int(reader.integer(key, node, 0, 51));
        else if (key == "preset")
            settings.video_settings.preset = reader.text(key, node);
        else if (key == "tune")
            settings.video_settings.tune = reader.text(key, node);
        else if (key == "bitrate")
            settings.video_settings.bitrate_kbps = int(reader.integer(key, node, 100, 1000000));
        else if (key == "gl") {
            settings.gl = reader.text(key, node);
            if (settings.gl != "auto" && settings.gl != "osmesa" && settings.gl != "egl")
                reader.fail(key, "must be auto, osmesa or egl");
        } else
            reader.fail(key, "unknown key" + did_you_mean(key, known));
    }
    if (!cadence_seen) reader.fail("", "needs a cadence: every, every_strain or every_phi");
    if (!settings.png_pattern && !settings.video) reader.fail("", "nothing to write: give png or video");
    return settings;
}

std::vector<staples::FrameBudget> frame_budgets(const FrameSettings& settings) {
    const char* key = settings.cadence.clock == Clock::time     ? "render.every"
                      : settings.cadence.clock == Clock::strain ? "render.every_strain"
                                                                : "render.every_phi";
    const double pixels = static_cast<double>(settings.width) * settings.height;
    std::vector<staples::FrameBudget> out;
    if (settings.png_pattern)
        out.push_back({"PNG frames", key, settings.cadence.clock, settings.cadence.interval, 3.0 * pixels});
    if (settings.video)
        out.push_back(
            {settings.video->string(), key, settings.cadence.clock, settings.cadence.interval, 0.25 * pixels});
    return out;
}

}  // namespace staples::render
