// The `staples` Python module (pybind11): state files, the force evaluation of `staples
// eval`, simulations of scenes, and the headless renderer. Arrays are views of the
// engine's own storage wherever one exists (positions, angles, forces, images).
#include "staples/error.hpp"
#include "staples/forces.hpp"
#include "staples/integrator.hpp"
#include "staples/io.hpp"
#include "staples/run.hpp"
#include "staples/scene.hpp"
#include "staples/shape.hpp"
#include "staples/state_checks.hpp"
#include "staples/snapshot_builder.hpp"
#include "staples/stepper.hpp"
#include "staples/trajectory_export.hpp"

#ifdef STAPLES_HAVE_RENDER
#include "frame_writer.hpp"
#include "gl_context.hpp"
#include "scene_renderer.hpp"
#endif

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;
using namespace staples;

namespace {

// Owns a vector that a NumPy array views.
template <class T>
py::capsule owner(std::vector<T>* v) {
    return py::capsule(v, [](void* p) { delete static_cast<std::vector<T>*>(p); });
}

DragModel drag_from(const std::string& name, const char* key) {
    DragModel d;
    if (!parse_drag_model(name, d))
        throw InputError(located(key, 0, "", "unknown drag model '" + name + "' (thin_rod or area)"));
    return d;
}

// r_i as an N x 2 view of the state's own storage (kept alive by `base`).
py::array positions_view(State& s, py::handle base) {
    static_assert(sizeof(Eigen::Vector2d) == 2 * sizeof(double));
    return py::array_t<double>(
        {static_cast<py::ssize_t>(s.size()), py::ssize_t{2}},
        {static_cast<py::ssize_t>(sizeof(Eigen::Vector2d)), static_cast<py::ssize_t>(sizeof(double))},
        s.position.empty() ? nullptr : s.position.front().data(), base);
}

py::array vector_view(std::vector<double>& v, py::handle base) {
    return py::array_t<double>({static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(double))},
                               v.data(), base);
}

// The shape of State(...): a staple or rod of axis A, disks or rods with one diameter per
// particle (the species are the distinct diameters, their fractions the counts / N), or a
// composite of rods [x0, y0, x1, y1].
StapleShape shape_from(const std::string& kind_name, double A, DragModel drag,
                       const std::optional<std::vector<double>>& diameters,
                       const std::optional<std::vector<std::array<double, 4>>>& rods, std::size_t N) {
    ShapeKind kind;
    if (!parse_shape_kind(kind_name, kind))
        throw InputError(located("shape", 0, "", "unknown shape '" + kind_name + "' (staple, rod, disk or composite)"));
    const bool uses_A = kind == ShapeKind::staple || kind == ShapeKind::rod;
    if (uses_A && (!(A > 0) || !std::isfinite(A))) throw InputError(located("A", 0, "", "must be a finite number > 0"));
    if (diameters && kind != ShapeKind::disk && kind != ShapeKind::rod)
        throw InputError(located("diameters", 0, "", "only disks and rods have sizes (shape='" + kind_name + "')"));
    if (rods && kind != ShapeKind::composite)
        throw InputError(located("rods", 0, "", "only a composite has rods (shape='" + kind_name + "')"));
    std::vector<double> species, fractions;
    if (diameters) {
        if (diameters->size() != N)
            throw InputError(located("diameters", 0, "", "must hold one diameter per particle"));
        for (double d : *diameters) {
            if (!(d > 0) || !std::isfinite(d))
                throw InputError(located("diameters", 0, "", "must be finite numbers > 0"));
            if (std::find(species.begin(), species.end(), d) == species.end()) species.push_back(d);
        }
        std::sort(species.begin(), species.end());
        for (double d : species)
            fractions.push_back(static_cast<double>(std::count(diameters->begin(), diameters->end(), d)) /
                                static_cast<double>(N));
    }
    if (kind == ShapeKind::composite && (!rods || rods->empty()))
        throw InputError(located("rods", 0, "", "a composite needs rods [[x0, y0, x1, y1], ...]"));
    if (kind == ShapeKind::disk && !diameters) species = {1.0}, fractions = {1.0};
    StapleShape shape;
    try {
        switch (kind) {
            case ShapeKind::staple: shape = StapleShape::make(A, drag); break;
            case ShapeKind::rod: shape = make_rod_shape(A, drag, species, fractions); break;
            case ShapeKind::disk: shape = make_disk_shape(species, fractions, drag); break;
            case ShapeKind::composite: shape = make_composite_shape(*rods, drag); break;
        }
    } catch (const InputError& e) {  // the shape's own checks, e.g. a rod of zero length
        throw InputError(located(kind == ShapeKind::composite ? "rods" : "diameters", 0, "", e.what()));
    }
    if (shape.sized()) {
        if (diameters)
            shape.particle_D = *diameters;
        else
            shape.particle_D.assign(N, 1.0);
    }
    return shape;
}

State make_state(py::array_t<double, py::array::c_style | py::array::forcecast> positions,
                 py::array_t<double, py::array::c_style | py::array::forcecast> theta, double L, double strain,
                 double time, double A, const std::string& drag, const std::string& shape,
                 const std::optional<std::vector<double>>& diameters,
                 const std::optional<std::vector<std::array<double, 4>>>& rods) {
    if (positions.ndim() != 2 || positions.shape(1) != 2)
        throw InputError(located("positions", 0, "", "must be an N x 2 array"));
    if (theta.ndim() != 1 || theta.shape(0) != positions.shape(0))
        throw InputError(located("theta", 0, "", "must hold one angle per particle"));
    if (!(L > 0) || !std::isfinite(L)) throw InputError(located("L", 0, "", "must be a finite number > 0"));
    State s;
    s.shape =
        shape_from(shape, A, drag_from(drag, "drag"), diameters, rods, static_cast<std::size_t>(positions.shape(0)));
    s.L = L;
    s.strain = strain;
    s.time = time;
    const auto p = positions.unchecked<2>();
    const auto t = theta.unchecked<1>();
    for (py::ssize_t i = 0; i < positions.shape(0); ++i) {
        if (!std::isfinite(p(i, 0)) || !std::isfinite(p(i, 1)) || !std::isfinite(t(i)))
            throw InputError(located("positions", 0, "", "particle " + std::to_string(i) + " is not finite"));
        s.position.emplace_back(p(i, 0), p(i, 1));
        s.theta.push_back(t(i));
    }
    s.wrap_positions();
    return s;
}

// What `staples eval` prints, with arrays for force, torque and stress.
py::dict evaluate(const State& input, const std::optional<std::string>& drag) {
    State s = input;
    if (drag) convert_drag(s, drag_from(*drag, "--drag"));
    if (s.L < s.shape.min_box)
        throw InputError(
            located("state", 0, "L", "box side below the smallest allowed " + std::to_string(s.shape.min_box)));
    auto report = std::make_unique<ContactReport>();
    {
        py::gil_scoped_release release;
        ForceField field(s.shape, 0.5);
        *report = field.report(s.position, s.theta, s.box());
    }
    py::dict j;
    j["N"] = s.size();
    j["L"] = s.L;
    j["strain"] = s.strain;
    j["phi"] = s.packing_fraction();
    j["shape"] = to_string(s.shape.kind);
    j["drag"] = to_string(s.shape.drag);
    j["energy"] = report->energy;  // total, as staples eval
    j["energy_per_staple"] = report->energy / static_cast<double>(s.size());
    j["pressure"] = report->pressure();
    py::array_t<double> stress({2, 2});
    auto st = stress.mutable_unchecked<2>();
    for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) st(a, b) = report->stress(a, b);
    j["stress"] = stress;
    j["contacts"] = report->contacts.size();
    j["crossings"] = report->crossings;
    j["z"] = report->mean_contact_number();
    j["max_overlap"] = report->max_overlap;
    // The shear cross-checks, as staples eval (state_checks.hpp).
    const NamedChecks checks = named_checks(s, state_checks(s, *report));
    for (const auto& [key, value] : checks.top) j[py::str(key)] = value;
    py::dict fabric;
    for (const auto& [key, value] : checks.fabric) fabric[py::str(key)] = value;
    j["fabric"] = fabric;
    auto* force = new std::vector<Eigen::Vector2d>(std::move(report->forces.force));
    auto* torque = new std::vector<double>(std::move(report->forces.torque));
    py::capsule force_owner(force, [](void* p) { delete static_cast<std::vector<Eigen::Vector2d>*>(p); });
    j["force"] = py::array_t<double>(
        {static_cast<py::ssize_t>(force->size()), py::ssize_t{2}},
        {static_cast<py::ssize_t>(sizeof(Eigen::Vector2d)), static_cast<py::ssize_t>(sizeof(double))},
        force->empty() ? nullptr : force->front().data(), force_owner);
    j["torque"] = py::array_t<double>({static_cast<py::ssize_t>(torque->size())},
                                      {static_cast<py::ssize_t>(sizeof(double))}, torque->data(), owner(torque));
    return j;
}

// Rod axes (N x rods x 2 x 2: particle, rod, end, xy; rods = 3 for staples, the shape's
// own count otherwise) around r_i, from the engine's geometry.
py::array rod_axes(const State& s) {
    const Snapshot snap = make_snapshot(s, nullptr);
    const int rods = s.shape.rods;
    py::array_t<double> out({static_cast<py::ssize_t>(s.size()), py::ssize_t{rods}, py::ssize_t{2}, py::ssize_t{2}});
    auto o = out.mutable_unchecked<4>();
    for (int i = 0; i < s.size(); ++i)
        for (int k = 0; k < rods; ++k) {
            const RodAxis& a = snap.rods[i][k];
            o(i, k, 0, 0) = a.from.x();
            o(i, k, 0, 1) = a.from.y();
            o(i, k, 1, 0) = a.to.x();
            o(i, k, 1, 1) = a.to.y();
        }
    return out;
}

// The body-frame rods (rods x 2 x 2) of a particle of diameter D, about r_i at theta = 0.
py::array body_rods(const State& s) {
    py::array_t<double> out({static_cast<py::ssize_t>(s.shape.rods), py::ssize_t{2}, py::ssize_t{2}});
    auto o = out.mutable_unchecked<3>();
    for (int k = 0; k < s.shape.rods; ++k) {
        o(k, 0, 0) = s.shape.body_from[k].x();
        o(k, 0, 1) = s.shape.body_from[k].y();
        o(k, 1, 0) = s.shape.body_to[k].x();
        o(k, 1, 1) = s.shape.body_to[k].y();
    }
    return out;
}

// A scene's simulation: run() as `staples run`, or step(n) steps through its stages by the
// same Stepper.
class Simulation {
public:
    Simulation(const std::string& scene_path, const std::vector<std::string>& overrides,
               const std::optional<std::string>& out)
        : scene_(load_scene(scene_path, overrides)) {
        if (out) scene_.out_dir = *out;
        state_ = initial_state(scene_);
    }

    // As `staples run`: every output, the [render] table's frames and video included.
    py::dict run(bool force) {
        RunOptions options;
        options.command_line = "python: staples.Simulation(" + scene_.file + ").run()";
        options.force = force;
        if (scene_.render) {
#ifdef STAPLES_HAVE_RENDER
            const render::FrameSettings settings =
                render::parse_frame_settings(*scene_.render, scene_.file, scene_.overridden);
            if (settings.png_pattern) options.output_patterns.push_back(*settings.png_pattern);
            options.frame_budgets = render::frame_budgets(settings);
            options.open_sinks = [settings, out_dir = scene_.out_dir](RunOptions& o) {
                o.sinks.push_back(render::make_frame_sink(settings, out_dir));
            };
#else
            throw InputError(located(scene_.file, 0, "render",
                                     "this staples module was built without the renderer, so it cannot write the "
                                     "[render] table's frames: remove the table or run `staples run`"));
#endif
        }
        RunSummary summary;
        {
            py::gil_scoped_release release;
            summary = run_scene(scene_, options);
        }
        state_ = summary.final_state;
        ran_ = true;
        // step() goes on from the final state, relaxing, with rows after the run's.
        rows_.clear();
        steps_ = 0;
        stepper_.reset();
        if (summary.status.rfind("failed: ", 0) == 0)
            throw SimulationError(summary.status.substr(8) + "; the last good state is in " +
                                  (scene_.out_dir / "final.xyz").string());
        py::dict d;
        d["status"] = summary.status;
        d["steps"] = summary.steps;
        d["force_evaluations"] = summary.force_evaluations;
        d["wall_seconds"] = summary.wall_seconds;
        d["out_dir"] = scene_.out_dir.string();
        return d;
    }

    // n steps of the scene's stages through the engine's Stepper (as `staples run` takes
    // them), then an open-ended relaxation; heun_adaptive steps with its controller.
    void step(long n) {
        if (n < 0) throw InputError(located("step", 0, "n", "must be >= 0"));
        if (!stepper_) {
            // After run() only the closing relaxation is left (the stages' lengths are moot).
            std::vector<Leg> legs =
                ran_ ? scene_legs(scene_, std::vector<double>(scene_.stages.size(), 0.0)) : scene_legs(scene_, state_);
            legs.push_back(Leg{});  // after the last stage it relaxes
            stepper_ = std::make_unique<Stepper>(state_.shape, StepperSettings::of(scene_));
            stepper_->set_protocol(std::move(legs), state_, ran_ ? scene_.stages.size() : 0);
        }
        {
            py::gil_scoped_release release;
            for (long k = 0; k < n; ++k) {
                stepper_->step(state_);
                ++steps_;
            }
            stepper_->begin_leg(state_);
        }
        record_row();
    }

    State state() const { return state_; }
    const std::vector<std::string>& columns() const { return scene_.columns; }
    py::array rows() const {
        py::array_t<double> out(
            {static_cast<py::ssize_t>(rows_.size() / std::max<std::size_t>(1, scene_.columns.size())),
             static_cast<py::ssize_t>(scene_.columns.size())});
        std::copy(rows_.begin(), rows_.end(), out.mutable_data());
        return out;
    }
    std::string out_dir() const { return scene_.out_dir.string(); }
    bool ran() const { return ran_; }
    long steps() const { return steps_; }
    std::size_t stage() const { return stepper_ ? stepper_->leg() : ran_ ? scene_.stages.size() : 0; }

private:
    void record_row() {
        std::optional<ContactReport> rep;
        if (scene_.needs_contacts()) rep = stepper_->forces().report(state_.position, state_.theta, state_.box());
        const MeasurementCounters counters{stepper_->forces().rebuilds(), stepper_->forces().evaluations(),
                                           stepper_->current_dt()};
        for (const std::string& c : scene_.columns)
            rows_.push_back(measurement_value(c, state_, rep ? &*rep : nullptr, counters));
    }

    Scene scene_;
    State state_;
    std::unique_ptr<Stepper> stepper_;
    long steps_ = 0;
    bool ran_ = false;
    std::vector<double> rows_;
};

#ifdef STAPLES_HAVE_RENDER
py::array render_state(const State& state, int width, int height, const std::string& color, bool contacts, bool images,
                       bool overlay, const std::optional<std::vector<double>>& window, const std::string& gl) {
    if (width < 16 || height < 16 || width > 8192 || height > 8192)
        throw InputError(located("render", 0, "size", "must be WxH with 16 <= W, H <= 8192"));
    render::SceneStyle style;
    const auto mode = render::parse_color_mode(color);
    if (!mode)
        throw InputError(
            located("render", 0, "color", "unknown colour mode '" + color + "' (" + render::color_mode_names() + ")"));
    style.color = *mode;
    style.contact_network = contacts;
    style.periodic_images = images;
    style.overlay = overlay;
    if (window) {
        if (window->size() != 3 || !((*window)[2] > 0.0))
            throw InputError(located("render", 0, "window", "must be CX,CY,W with W > 0"));
        style.window = render::ViewWindow{(*window)[0], (*window)[1], (*window)[2]};
    }
    auto* pixels = new std::vector<std::uint8_t>();
    py::capsule keep(pixels, [](void* p) { delete static_cast<std::vector<std::uint8_t>*>(p); });
    {
        py::gil_scoped_release release;
        // One context per process and backend, made on first use.
        static std::unique_ptr<render::GlContext> context;
        static std::string context_backend;
        if (!context || context_backend != gl) {
            context.reset();
            context = render::make_gl_context(gl);
            context_backend = gl;
        }
        context->make_current();
        const bool need = render::color_mode_needs_contacts(style.color) || style.contact_network || style.overlay;
        const Snapshot snapshot = make_snapshot(state, need);
        render::SceneRenderer renderer(*context, width, height, style);
        render::RgbaImage image = renderer.render(snapshot);
        *pixels = std::move(image.pixels);
    }
    return py::array_t<std::uint8_t>(
        {static_cast<py::ssize_t>(height), static_cast<py::ssize_t>(width), py::ssize_t{4}},
        {static_cast<py::ssize_t>(4 * width), py::ssize_t{4}, py::ssize_t{1}}, pixels->data(), keep);
}
#endif

// staples.State: a configuration, its arrays viewed in place.
void bind_state(py::module_& m) {
    py::class_<State, std::shared_ptr<State>>(
        m, "State",
        "N particles: positions r_i, angles theta_i, box side L, strain, time, and their shape.\n\n"
        "State(positions, theta, L, strain=0, time=0, A=4, drag='thin_rod', shape='staple', diameters=None, "
        "rods=None):\n"
        "shape 'staple' or 'rod' (axis A; a rod given diameters, one per particle, is size-polydisperse with one\n"
        "aspect ratio), 'disk' (diameters one per particle; default all 1), 'composite' (rods [[x0, y0, x1, y1], ...]\n"
        "of diameter 1 in any frame, centred and turned onto the drag's principal axes as in a scene)")
        .def(py::init(&make_state), py::arg("positions"), py::arg("theta"), py::arg("L"), py::arg("strain") = 0.0,
             py::arg("time") = 0.0, py::arg("A") = 4.0, py::arg("drag") = "thin_rod", py::arg("shape") = "staple",
             py::arg("diameters") = py::none(), py::arg("rods") = py::none())
        .def_property_readonly(
            "positions", [](py::object self) { return positions_view(self.cast<State&>(), self); },
            "N x 2 view of the reference points r_i (wrapped into [-L/2, L/2)^2)")
        .def_property_readonly(
            "theta", [](py::object self) { return vector_view(self.cast<State&>().theta, self); },
            "N view of the angles (radians, unwrapped)")
        .def_readwrite("L", &State::L)
        .def_readwrite("strain", &State::strain)
        .def_readwrite("time", &State::time)
        .def_property_readonly("N", &State::size)
        .def_property_readonly("A", [](const State& s) { return s.shape.A; })
        .def_property_readonly("drag", [](const State& s) { return to_string(s.shape.drag); })
        .def_property_readonly(
            "shape", [](const State& s) { return to_string(s.shape.kind); }, "'staple', 'rod', 'disk' or 'composite'")
        .def_property_readonly(
            "diameters",
            [](const State& s) {
                // The snapshot's copy of the sizes (empty: every particle has D).
                std::vector<double> d = make_snapshot(s, nullptr).diameter;
                if (d.size() != static_cast<std::size_t>(s.size()))
                    d.assign(static_cast<std::size_t>(s.size()), s.shape.D);
                return d;
            },
            "N diameters (a list): the state file's diameter column for disks and sized rods, else D = 1")
        .def_property_readonly(
            "species",
            [](const State& s) {
                py::list out;
                for (std::size_t k = 0; k < s.shape.species_D.size(); ++k)
                    out.append(py::make_tuple(s.shape.species_D[k], s.shape.species_fraction[k]));
                return out;
            },
            "(diameter, number fraction) of each size species (disks, sized rods); [] otherwise")
        .def_property_readonly(
            "rods",
            [](const State& s) -> py::object {
                if (s.shape.kind != ShapeKind::composite) return py::none();
                py::array_t<double> r({static_cast<py::ssize_t>(s.shape.input_rods.size()), py::ssize_t{4}});
                auto o = r.mutable_unchecked<2>();
                for (std::size_t k = 0; k < s.shape.input_rods.size(); ++k)
                    for (int c = 0; c < 4; ++c) o(static_cast<py::ssize_t>(k), c) = s.shape.input_rods[k][c];
                return r;
            },
            "a composite's rods as given (K x 4: x0, y0, x1, y1; the file's Rods=); None for other shapes")
        .def_property_readonly(
            "body_rods", &body_rods,
            "rod axes in the body frame about r_i (rods x 2 x 2: rod, end, xy), for a particle of diameter D")
        .def_property_readonly("phi", &State::packing_fraction)
        .def("wrap", &State::wrap_positions, "Wraps the positions into the box (Lees-Edwards shift included)")
        .def(
            "write", [](const State& s, const std::filesystem::path& path) { write_state(path, s); }, py::arg("path"),
            "Writes the state file (extended XYZ, reloads bit for bit)")
        .def("copy", [](const State& s) { return s; })
        .def("__len__", &State::size)
        .def("__repr__", [](const State& s) {
            return "<staples.State shape=" + to_string(s.shape.kind) + " N=" + std::to_string(s.size()) +
                   " L=" + std::to_string(s.L) + " phi=" + std::to_string(s.packing_fraction()) +
                   " strain=" + std::to_string(s.strain) + " time=" + std::to_string(s.time) + ">";
        });
}

// The module's functions: state files, evaluation, rod axes, trajectory export.
void bind_functions(py::module_& m) {
    m.def(
        "read_state",
        [](const std::filesystem::path& path, const std::optional<std::string>& drag) {
            std::optional<DragModel> d;
            if (drag) d = drag_from(*drag, "--drag");
            return read_state(path, d);
        },
        py::arg("path"), py::arg("drag") = py::none(),
        "Reads the first frame of a state file (converted to `drag` when given)");
    m.def(
        "read_trajectory", [](const std::filesystem::path& path) { return read_trajectory(path); }, py::arg("path"),
        "Reads every frame of an extended-XYZ trajectory");
    m.def(
        "write_state", [](const std::filesystem::path& path, const State& s) { write_state(path, s); }, py::arg("path"),
        py::arg("state"));
    m.def("evaluate", &evaluate, py::arg("state"), py::arg("drag") = py::none(),
          "Energy, stress, contacts, forces and torques: the keys of `staples eval`");
    m.def("rod_axes", &rod_axes, py::arg("state"),
          "Rod axis end points, N x rods x 2 x 2 (particle; rod: a staple's spine/left/right, other shapes' own rods; "
          "end: from/to; xy)");
    m.def(
        "export_trajectory",
        [](const std::filesystem::path& in, const std::string& to, const std::filesystem::path& out) {
            py::gil_scoped_release release;
            export_trajectory(in, to, out);
        },
        py::arg("trajectory"), py::arg("to"), py::arg("out"),
        "Writes an extended-XYZ trajectory as `to` = 'ovito' (rods as spherocylinders) or 'gsd'");
}

// staples._Simulation: a scene run from Python.
void bind_simulation(py::module_& m) {
    py::class_<Simulation>(m, "_Simulation")
        .def(py::init<const std::string&, const std::vector<std::string>&, const std::optional<std::string>&>(),
             py::arg("scene"), py::arg("overrides"), py::arg("out"))
        .def("run", &Simulation::run, py::arg("force") = false)
        .def("step", &Simulation::step, py::arg("n"))
        .def_property_readonly("state", &Simulation::state)
        .def_property_readonly("columns", &Simulation::columns)
        .def_property_readonly("rows", &Simulation::rows)
        .def_property_readonly("out_dir", &Simulation::out_dir)
        .def_property_readonly("ran", &Simulation::ran)
        .def_property_readonly("steps", &Simulation::steps)
        .def_property_readonly("stage", &Simulation::stage);
}

// staples.render (where the renderer is built) and has_render.
void bind_render(py::module_& m) {
#ifdef STAPLES_HAVE_RENDER
    m.def("render", &render_state, py::arg("state"), py::arg("width") = 512, py::arg("height") = 512,
          py::arg("color") = "distinct", py::arg("contacts") = false, py::arg("images") = true,
          py::arg("overlay") = true, py::arg("window") = py::none(), py::arg("gl") = "auto",
          "Draws the state with the headless renderer: an H x W x 4 uint8 array (rows from the top)");
    m.attr("has_render") = true;
#else
    m.attr("has_render") = false;
#endif
}

}  // namespace

PYBIND11_MODULE(_core, m) {
    m.doc() = "Staples engine: state files, forces, simulations and the headless renderer";
    m.attr("__version__") = version();
    auto input_error = py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
    py::register_exception<SimulationError>(m, "SimulationError", PyExc_RuntimeError);
    (void)input_error;

    bind_state(m);
    bind_functions(m);
    bind_simulation(m);
    bind_render(m);
}
