// What the page's JavaScript sees (embind): a Page holds the simulation (session.hpp)
// and draws it into the canvas with the renderer of render/ (scene_renderer.hpp).
// Status and statistics travel as JSON text.
#include "session.hpp"
#include "web_gl.hpp"

#include "scene_renderer.hpp"
#include "scene_style.hpp"
#include "staples/run.hpp"

#include <emscripten/bind.h>
#include <nlohmann/json.hpp>

#include <memory>
#include <string>

namespace staples::web {
namespace {

class Page {
public:
    explicit Page(const std::string& canvas) : context_(canvas) { take_style(); }

    std::string load_scene(const std::string& text, const std::string& name) {
        std::string message = session_.load_scene(text, name);
        if (message.empty()) take_style();
        return message;
    }
    std::string reset(const std::string& overrides_json) {
        std::vector<std::string> overrides;
        try {
            overrides = nlohmann::json::parse(overrides_json).get<std::vector<std::string>>();
        } catch (const std::exception& e) {
            return std::string("reset: ") + e.what();
        }
        return session_.reset(overrides);
    }
    std::string set_drive(const std::string& drive, const std::string& rate, const std::string& target) {
        return session_.set_drive(drive, rate, target);
    }
    // Step counts come from JavaScript as doubles; long is 32 bits in wasm32.
    static long steps_of(double n) { return n >= 1e9 ? 1000000000L : n > 0 ? static_cast<long>(n) : 0L; }
    double advance(double budget_ms, double max_steps, double max_time) {
        return double(session_.advance(budget_ms, steps_of(max_steps), max_time));
    }
    double run_stages(double max_steps) { return double(session_.run_stages(steps_of(max_steps))); }

    std::string set_style(const std::string& color, bool contacts, bool overlay) {
        const auto mode = render::parse_color_mode(color);
        if (!mode) return "colour: unknown mode " + color + "; expected " + render::color_mode_names();
        style_.color = *mode;
        style_.contact_network = contacts;
        style_.overlay = overlay;
        renderer_.reset();
        return "";
    }

    // Draws the current state into the canvas (width x height pixels) and returns the
    // status the page shows, as JSON.
    std::string draw(int width, int height) {
        nlohmann::json status;
        const Snapshot snapshot = session_.snapshot();
        try {
            if (!renderer_ || width != width_ || height != height_) {
                renderer_.reset();
                renderer_ = std::make_unique<render::SceneRenderer>(context_, width, height, style_);
                width_ = width;
                height_ = height;
            }
            renderer_->draw(snapshot, false);
            show_texture(renderer_->color_texture(), width, height);
        } catch (const std::exception& e) {
            status["draw_error"] = e.what();
        }
        const Sample s = session_.sample(snapshot);
        status["t"] = s.time;
        status["strain"] = s.strain;
        status["phi"] = s.packing_fraction;
        status["p"] = s.pressure;
        status["z"] = s.mean_contact_number;
        status["rotation_ratio"] = s.rotation_ratio;
        status["N"] = snapshot.N;
        status["L"] = snapshot.L;
        status["steps"] = session_.steps();
        status["dt"] = session_.stepper().current_dt();
        status["drive"] = session_.drive();
        status["stage"] = session_.stage();
        status["stages"] = session_.scene().stages.size();
        status["stages_done"] = session_.stages_done();
        status["shear_rate"] = snapshot.shear_rate;
        status["compression_rate"] = snapshot.compression_rate;
        status["error"] = session_.error();
        status["gl_renderer"] = renderer_ ? renderer_->gl_renderer() : "";
        return status.dump();
    }

    std::string statistics() const {
        nlohmann::json out;
        out["density"] = session_.orientation_density();
        out["mean_abs_rotation_ratio"] = session_.mean_abs_rotation_ratio();
        out["steps"] = session_.statistics_steps();
        const StapleShape& shape = session_.state().shape;
        out["isolated_ratio"] = shape.isolated_rotation_ratio();
        out["anisotropy"] = shape.anisotropy;
        return out.dump();
    }

    std::string scene_info() const {
        const Scene& scene = session_.scene();
        nlohmann::json out;
        out["file"] = scene.file;
        out["title"] = scene.as_run["title"].value_or(scene.file);
        out["description"] = scene.as_run["description"].value_or(std::string());
        out["N"] = scene.N;
        out["A"] = scene.A;
        out["phi0"] = scene.phi0;
        out["seed"] = scene.seed;
        out["color"] = render::color_mode_name(style_.color);
        out["contacts"] = style_.contact_network;
        nlohmann::json stages = nlohmann::json::array();
        for (const Stage& stage : scene.stages) {
            nlohmann::json st;
            st["protocol"] = stage.protocol == Protocol::shear      ? "shear"
                             : stage.protocol == Protocol::compress ? "compress"
                                                                    : "relax";
            st["rate"] = stage.rate;
            if (stage.until_phi) st["until_phi"] = *stage.until_phi;
            if (stage.strain) st["strain"] = *stage.strain;
            if (stage.duration) st["duration"] = *stage.duration;
            stages.push_back(st);
        }
        out["stages"] = stages;
        return out.dump();
    }

    std::string state_xyz() const { return session_.state_xyz(); }
    std::string scene_toml() const {
        try {
            return session_.scene_toml();
        } catch (const std::exception& e) {
            return std::string("# cannot save the scene: ") + e.what() + "\n";
        }
    }

private:
    // The look a scene asks for ([view]).
    void take_style() {
        const Scene& scene = session_.scene();
        style_.color = render::ColorMode::distinct;
        if (scene.view_color)
            if (auto mode = render::parse_color_mode(*scene.view_color)) style_.color = *mode;
        style_.contact_network = scene.view_contacts;
        renderer_.reset();
    }

    WebGlContext context_;
    Session session_;
    render::SceneStyle style_;
    std::unique_ptr<render::SceneRenderer> renderer_;
    int width_ = 0, height_ = 0;
};

std::string preset_list() {
    nlohmann::json out = nlohmann::json::array();
    for (const PresetText& p : presets()) {
        Scene scene = parse_scene(p.text, p.file, ".");
        out.push_back({{"file", p.file},
                       {"title", scene.as_run["title"].value_or(std::string(p.file))},
                       {"description", scene.as_run["description"].value_or(std::string())},
                       {"text", p.text}});
    }
    return out.dump();
}

std::string engine_version() { return version(); }

}  // namespace
}  // namespace staples::web

EMSCRIPTEN_BINDINGS(staples_web) {
    using staples::web::Page;
    emscripten::class_<Page>("Page")
        .constructor<std::string>()
        .function("loadScene", &Page::load_scene)
        .function("reset", &Page::reset)
        .function("setDrive", &Page::set_drive)
        .function("advance", &Page::advance)
        .function("runStages", &Page::run_stages)
        .function("setStyle", &Page::set_style)
        .function("draw", &Page::draw)
        .function("statistics", &Page::statistics)
        .function("sceneInfo", &Page::scene_info)
        .function("stateXyz", &Page::state_xyz)
        .function("sceneToml", &Page::scene_toml);
    emscripten::function("presets", &staples::web::preset_list);
    emscripten::function("version", &staples::web::engine_version);
}
