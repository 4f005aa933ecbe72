#include "scene.hpp"

#include <algorithm>

#include "demo_scene_text.hpp"
#include "error.hpp"
#include "io.hpp"
#include "placement.hpp"
#include "scene_keys.hpp"

#include <algorithm>

#include <cmath>
#include <sstream>

namespace staples {

const std::vector<std::string>& measurement_columns() {
    static const std::vector<std::string> names = {
        "t",   "phi", "L",        "strain",    "energy",      "p",        "Pxx",         "Pxy", "Pyx",
        "Pyy", "z",   "contacts", "crossings", "max_overlap", "rebuilds", "evaluations", "dt"};
    return names;
}

const std::vector<std::string>& optional_measurement_columns() {
    static const std::vector<std::string> names = {"overlap_gt_0.1", "overlap_gt_0.3", "overlap_gt_0.5"};
    return names;
}

bool Scene::needs_contacts() const {
    for (const auto& c : columns)
        if (c != "t" && c != "phi" && c != "L" && c != "strain" && c != "rebuilds" && c != "evaluations" && c != "dt")
            return true;
    return false;
}

std::string Scene::origin(const std::string& key) const { return overridden.count(key) ? std::string("--set") : file; }

const char* demo_scene_text() { return staples_demo_scene; }

namespace {

// Reads typed values out of one scene, with every error located.
class Reader {
public:
    Reader(const Scene& scene) : scene_(scene) {}

    [[noreturn]] void fail(const toml::node* node, const std::string& key, const std::string& msg) const {
        // A key --set made, or a table it made ("--set foo.bar=1" makes the unknown [foo]).
        bool from_set = scene_.overridden.count(key) > 0;
        for (const std::string& o : scene_.overridden)
            from_set = from_set || (o.size() > key.size() && o.compare(0, key.size(), key) == 0 &&
                                    o[key.size()] == '.' && (!node || node->source().begin.line == 0));
        const int line = (!from_set && node) ? static_cast<int>(node->source().begin.line) : 0;
        throw InputError(located(from_set ? "--set" : scene_.file, line, key, msg));
    }

    // Rejects keys outside the section's entries of the key table (scene_keys.hpp),
    // naming the nearest valid key.
    void only(const toml::table& t, const std::string& prefix, const std::string& section) const {
        const std::vector<std::string> allowed = section_keys(section);
        for (auto&& [k, v] : t) {
            const std::string key(k.str());
            if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
            // The key as written: stage.0.rte -> suggest stage.0.rate.
            fail(&v, prefix + key, "unknown key" + did_you_mean(key, allowed));
        }
    }

    std::optional<double> number(const toml::table& t, const std::string& prefix, const char* key) const {
        const toml::node* n = t.get(key);
        if (!n) return std::nullopt;
        double x;
        if (auto i = n->as_integer())
            x = static_cast<double>(i->get());
        else if (auto f = n->as_floating_point())
            x = f->get();
        else
            fail(n, prefix + key, "expected a number");
        if (!std::isfinite(x)) fail(n, prefix + key, "must be finite");
        return x;
    }

    std::optional<long long> integer(const toml::table& t, const std::string& prefix, const char* key) const {
        const toml::node* n = t.get(key);
        if (!n) return std::nullopt;
        if (auto i = n->as_integer()) return i->get();
        fail(n, prefix + key, "expected an integer");
    }

    std::optional<std::string> string(const toml::table& t, const std::string& prefix, const char* key) const {
        const toml::node* n = t.get(key);
        if (!n) return std::nullopt;
        if (auto s = n->as_string()) return s->get();
        fail(n, prefix + key, "expected a string");
    }

    const toml::table* table(const toml::table& root, const char* key) const {
        const toml::node* n = root.get(key);
        if (!n) return nullptr;
        if (auto t = n->as_table()) return t;
        fail(n, key, "expected a table");
    }

private:
    const Scene& scene_;
};

std::vector<std::string> split_path(const std::string& path) {
    std::vector<std::string> parts;
    std::string cur;
    for (char c : path) {
        if (c == '.') {
            parts.push_back(cur);
            cur.clear();
        } else
            cur += c;
    }
    parts.push_back(cur);
    return parts;
}

bool is_index(const std::string& s) {
    return !s.empty() && s.size() < 6 && s.find_first_not_of("0123456789") == std::string::npos;
}

// Canonical name of an override's key: "stage.0.rate" stays, "system.N" stays.
std::string override_key(const std::string& assignment) { return assignment.substr(0, assignment.find('=')); }

}  // namespace

void apply_override(toml::table& root, const std::string& assignment) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError(located("--set", 0, assignment, "expected key=value"));
    const std::string key = assignment.substr(0, eq);
    const std::string text = assignment.substr(eq + 1);
    const auto parts = split_path(key);
    for (const auto& p : parts)
        if (p.empty()) throw InputError(located("--set", 0, key, "empty part in the key"));

    // The value as TOML (number, bool, string, array), or else as a bare string.
    toml::table parsed;
    bool as_toml = true;
    try {
        parsed = toml::parse("v = " + text, std::string_view("--set"));
    } catch (const toml::parse_error&) {
        as_toml = false;
    }
    if (as_toml && !parsed.get("v")) as_toml = false;

    toml::node* cursor = &root;
    for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
        const std::string& p = parts[k];
        if (auto t = cursor->as_table()) {
            toml::node* next = t->get(p);
            if (!next) {
                const bool next_is_index = is_index(parts[k + 1]);
                if (next_is_index)
                    t->insert(p, toml::array{});
                else
                    t->insert(p, toml::table{});
                next = t->get(p);
            }
            cursor = next;
        } else if (auto a = cursor->as_array()) {
            if (!is_index(p)) throw InputError(located("--set", 0, key, "'" + p + "' is not an index"));
            const std::size_t idx = std::stoul(p);
            if (idx > a->size()) throw InputError(located("--set", 0, key, "index " + p + " is past the end"));
            if (idx == a->size()) a->push_back(toml::table{});
            cursor = a->get(idx);
        } else {
            throw InputError(located("--set", 0, key, "'" + p + "' is not a table"));
        }
    }
    const std::string& last = parts.back();
    auto* t = cursor->as_table();
    if (!t) throw InputError(located("--set", 0, key, "the parent of '" + last + "' is not a table"));
    if (as_toml)
        t->insert_or_assign(last, *parsed.get("v"));
    else
        t->insert_or_assign(last, text);
}

ShapeSpec Scene::shape_spec() const {
    ShapeSpec spec;
    spec.kind = shape;
    spec.A = A;
    spec.drag = drag;
    spec.diameters = diameters;
    spec.fractions = fractions;
    spec.rods = rods;
    return spec;
}

namespace {

// [system] shape, diameters, fractions, rods (shape.hpp).
std::vector<double> number_list(const Reader& rd, const toml::node* n, const std::string& key) {
    const toml::array* a = n->as_array();
    if (!a || a->empty()) rd.fail(n, key, "expected a non-empty array of numbers");
    std::vector<double> out;
    for (const auto& e : *a) {
        double x;
        if (auto i = e.as_integer())
            x = static_cast<double>(i->get());
        else if (auto f = e.as_floating_point())
            x = f->get();
        else
            rd.fail(&e, key, "expected numbers");
        if (!std::isfinite(x)) rd.fail(&e, key, "must be finite");
        out.push_back(x);
    }
    return out;
}

void parse_shape_keys(const Reader& rd, const toml::table& sys, Scene& scene) {
    if (auto k = rd.string(sys, "system.", "shape"); k && !parse_shape_kind(*k, scene.shape))
        rd.fail(sys.get("shape"), "system.shape", "unknown shape '" + *k + "' (staple, rod, disk or composite)");
    const bool disk = scene.shape == ShapeKind::disk, composite = scene.shape == ShapeKind::composite;
    const bool rod = scene.shape == ShapeKind::rod;
    for (const char* key : {"diameters", "fractions"})
        if (sys.get(key) && !disk && !rod)
            rd.fail(sys.get(key), std::string("system.") + key, "only for shape = \"disk\" or \"rod\"");
    if (rod && sys.get("fractions") && !sys.get("diameters"))
        rd.fail(sys.get("fractions"), "system.fractions", "needs diameters");
    if (sys.get("rods") && !composite) rd.fail(sys.get("rods"), "system.rods", "only for shape = \"composite\"");
    if (sys.get("A") && (disk || composite))
        rd.fail(sys.get("A"), "system.A",
                "not for shape = \"" + to_string(scene.shape) + "\" (its rods fix the lengths)");
    if (disk || (rod && sys.get("diameters"))) {
        if (const toml::node* n = sys.get("diameters")) scene.diameters = number_list(rd, n, "system.diameters");
        if (const toml::node* n = sys.get("fractions"))
            scene.fractions = number_list(rd, n, "system.fractions");
        else
            scene.fractions.assign(scene.diameters.size(), 1.0 / static_cast<double>(scene.diameters.size()));
        try {
            if (disk)
                make_disk_shape(scene.diameters, scene.fractions, scene.drag);
            else
                make_rod_shape(scene.A, scene.drag, scene.diameters, scene.fractions);
        } catch (const InputError& e) {
            const char* key = sys.get("fractions") ? "fractions" : "diameters";
            rd.fail(sys.get(key), std::string("system.") + key, e.what());
        }
    }
    if (composite) {
        const toml::node* n = sys.get("rods");
        if (!n) rd.fail(&sys, "system.rods", "missing: shape = \"composite\" needs rods = [[x0, y0, x1, y1], ...]");
        const toml::array* a = n->as_array();
        if (!a || a->empty() || static_cast<int>(a->size()) > max_body_rods)
            rd.fail(n, "system.rods", "expected 1 to " + std::to_string(max_body_rods) + " rods [x0, y0, x1, y1]");
        scene.rods.clear();
        for (const auto& e : *a) {
            const auto v = number_list(rd, &e, "system.rods");
            if (v.size() != 4) rd.fail(&e, "system.rods", "each rod is [x0, y0, x1, y1]");
            for (double x : v)
                if (std::abs(x) > 1e6) rd.fail(&e, "system.rods", "coordinates must be within 1e6");
            scene.rods.push_back({v[0], v[1], v[2], v[3]});
        }
        double length = 0.0;
        for (const auto& r : scene.rods) length += std::hypot(r[2] - r[0], r[3] - r[1]);
        if (!(length > 0)) rd.fail(n, "system.rods", "the rods have no length (use shape = \"disk\")");
    }
}

// [system]: N, A, drag, phi0, seed or a state file.
void parse_system(const Reader& rd, const toml::table& root, Scene& scene) {
    // [system]
    const toml::table* sys = rd.table(root, "system");
    if (!sys) rd.fail(nullptr, "system", "missing [system] table");
    rd.only(*sys, "system.", "system");
    if (auto st = rd.string(*sys, "system.", "state")) {
        std::filesystem::path p(*st);
        scene.state_file = p.is_absolute() ? p : scene.dir / p;
        if (sys->get("N")) rd.fail(sys->get("N"), "system.N", "give either N or state, not both");
        if (sys->get("phi0")) rd.fail(sys->get("phi0"), "system.phi0", "give either phi0 or state, not both");
    } else {
        auto N = rd.integer(*sys, "system.", "N");
        if (!N) rd.fail(sys, "system.N", "missing (or give state = \"file.xyz\")");
        if (*N <= 0) rd.fail(sys->get("N"), "system.N", "must be > 0");
        if (*N > 50000000) rd.fail(sys->get("N"), "system.N", "too large");
        scene.N = static_cast<int>(*N);
        scene.phi0 = rd.number(*sys, "system.", "phi0").value_or(key_default("system.phi0"));
        if (!(scene.phi0 > 0 && scene.phi0 < 1)) rd.fail(sys->get("phi0"), "system.phi0", "must be in (0, 1)");
    }
    scene.A = rd.number(*sys, "system.", "A").value_or(key_default("system.A"));
    if (!(scene.A > 0) || scene.A > 1e6) rd.fail(sys->get("A"), "system.A", "must be > 0");
    if (auto d = rd.string(*sys, "system.", "drag"); d && !parse_drag_model(*d, scene.drag))
        rd.fail(sys->get("drag"), "system.drag", "unknown drag model '" + *d + "' (thin_rod or area)");
    parse_shape_keys(rd, *sys, scene);
    if (!scene.state_file) {
        StapleShape shape = make_shape(scene.shape_spec());
        assign_particle_sizes(shape, scene.N, scene.seed);
        const double L = shape.box_side(scene.N, scene.phi0);
        if (const double limit = rsa_phi_limit(shape); scene.phi0 > limit) {
            std::ostringstream msg;
            msg << scene.phi0 << " is beyond what random sequential addition reaches for shape = \""
                << to_string(shape.kind) << "\" (at most " << limit
                << "; docs/outputs.md): give a smaller phi0 and compress to it with a compress stage";
            rd.fail(sys->get("phi0"), "system.phi0", msg.str());
        }
        if (L < shape.min_box) {
            std::ostringstream msg;
            msg << "box side L = " << L << " for N = " << scene.N << " at phi0 = " << scene.phi0
                << " is below the smallest allowed " << shape.min_box << " (a staple would reach its own image)";
            const toml::node* where = sys->get("phi0") ? sys->get("phi0") : sys->get("N");
            rd.fail(where, sys->get("phi0") ? "system.phi0" : "system.N", msg.str());
        }
    }
    if (auto s = rd.integer(*sys, "system.", "seed")) {
        if (*s < 0) rd.fail(sys->get("seed"), "system.seed", "must be >= 0");
        scene.seed = static_cast<std::uint64_t>(*s);
    }
}

// [integrator] and [neighbours].
void parse_integrator(const Reader& rd, const toml::table& root, Scene& scene) {
    // [integrator]
    if (const toml::table* in = rd.table(root, "integrator")) {
        rd.only(*in, "integrator.", "integrator");
        if (auto m = rd.string(*in, "integrator.", "method"); m && !parse_method(*m, scene.method))
            rd.fail(in->get("method"), "integrator.method",
                    "unknown integrator '" + *m + "' (euler, heun, rk4 or heun_adaptive)");
        scene.dt = rd.number(*in, "integrator.", "dt").value_or(key_default("integrator.dt"));
        if (!(scene.dt > 0)) rd.fail(in->get("dt"), "integrator.dt", "must be > 0");
        scene.max_displacement =
            rd.number(*in, "integrator.", "max_displacement").value_or(key_default("integrator.max_displacement"));
        if (!(scene.max_displacement > 0))
            rd.fail(in->get("max_displacement"), "integrator.max_displacement", "must be > 0");
        const bool adaptive = scene.method == Method::heun_adaptive;
        for (const char* key : {"tolerance", "dt_min", "dt_max"})
            if (in->get(key) && !adaptive)
                rd.fail(in->get(key), std::string("integrator.") + key, "only heun_adaptive takes this key");
        scene.tolerance = rd.number(*in, "integrator.", "tolerance").value_or(key_default("integrator.tolerance"));
        if (!(scene.tolerance > 0)) rd.fail(in->get("tolerance"), "integrator.tolerance", "must be > 0");
        scene.dt_min = rd.number(*in, "integrator.", "dt_min").value_or(key_default("integrator.dt_min"));
        if (!(scene.dt_min > 0)) rd.fail(in->get("dt_min"), "integrator.dt_min", "must be > 0");
        scene.dt_max = rd.number(*in, "integrator.", "dt_max").value_or(key_default("integrator.dt_max"));
        if (!(scene.dt_max >= scene.dt_min)) rd.fail(in->get("dt_max"), "integrator.dt_max", "must be >= dt_min");
    }
    if (const toml::table* nb = rd.table(root, "neighbours")) {
        rd.only(*nb, "neighbours.", "neighbours");
        scene.skin = rd.number(*nb, "neighbours.", "skin").value_or(key_default("neighbours.skin"));
        if (!(scene.skin > 0) || scene.skin > 100) rd.fail(nb->get("skin"), "neighbours.skin", "must be in (0, 100]");
    }
}

// A minimize or quasistatic [[stage]] (the scene's only one): no rate, no time; the
// quasistatic search's steps, precision and upper limit; the rattlers' dof.
void parse_energy_stage(const Reader& rd, const toml::table& st, const std::string& prefix, Stage& stage,
                        std::size_t stages) {
    const bool quasistatic = stage.protocol == Protocol::quasistatic;
    const std::string name = quasistatic ? "quasistatic" : "minimize";
    if (stages != 1)
        rd.fail(st.get("protocol"), prefix + "protocol",
                "a " + name +
                    " stage must be the scene's only stage (run the other stages first and start from their "
                    "final.xyz with system.state)");
    for (const char* key : {"rate", "strain", "duration"})
        if (st.get(key)) rd.fail(st.get(key), prefix + key, name + " takes no " + key);
    if (!quasistatic)
        for (const char* key : {"until_phi", "phi_step", "phi_tolerance"})
            if (st.get(key)) rd.fail(st.get(key), prefix + key, "only a quasistatic stage takes this key");
    stage.until_phi = rd.number(st, prefix, "until_phi");
    if (stage.until_phi && !(*stage.until_phi > 0 && *stage.until_phi < 1))
        rd.fail(st.get("until_phi"), prefix + "until_phi", "must be in (0, 1)");
    stage.phi_step = rd.number(st, prefix, "phi_step");
    if (stage.phi_step && !(*stage.phi_step > 0 && *stage.phi_step <= 0.1))
        rd.fail(st.get("phi_step"), prefix + "phi_step", "must be in (0, 0.1]");
    stage.phi_tolerance = rd.number(st, prefix, "phi_tolerance");
    if (stage.phi_tolerance && !(*stage.phi_tolerance >= 1e-12 && *stage.phi_tolerance <= 0.1))
        rd.fail(st.get("phi_tolerance"), prefix + "phi_tolerance", "must be in [1e-12, 0.1]");
    if (stage.phi_step && stage.phi_tolerance && *stage.phi_tolerance > *stage.phi_step)
        rd.fail(st.get("phi_tolerance"), prefix + "phi_tolerance", "must not exceed phi_step");
    if (auto d = rd.integer(st, prefix, "dof")) {
        if (*d != 2 && *d != 3) rd.fail(st.get("dof"), prefix + "dof", "must be 2 (disks) or 3 (bodies that turn)");
        stage.dof = static_cast<int>(*d);
    }
}

// [[stage]]: protocol, rate and one end condition each.
void parse_stages(const Reader& rd, const toml::table& root, Scene& scene) {
    // [[stage]]
    const toml::node* stages = root.get("stage");
    if (!stages) rd.fail(nullptr, "stage", "no [[stage]] given");
    const toml::array* arr = stages->as_array();
    if (!arr || arr->empty()) rd.fail(stages, "stage", "expected one or more [[stage]] tables");
    for (std::size_t k = 0; k < arr->size(); ++k) {
        const std::string prefix = "stage." + std::to_string(k) + ".";
        const toml::node* node = arr->get(k);
        const toml::table* st = node->as_table();
        if (!st) rd.fail(node, "stage." + std::to_string(k), "expected a table");
        rd.only(*st, prefix, "stage");
        Stage stage;
        stage.line = static_cast<int>(st->source().begin.line);
        auto proto = rd.string(*st, prefix, "protocol");
        if (!proto) rd.fail(st, prefix + "protocol", "missing");
        if (*proto == "relax")
            stage.protocol = Protocol::relax;
        else if (*proto == "compress" || *proto == "decompress")
            stage.protocol = Protocol::compress;
        else if (*proto == "shear")
            stage.protocol = Protocol::shear;
        else if (*proto == "minimize")
            stage.protocol = Protocol::minimize;
        else if (*proto == "quasistatic")
            stage.protocol = Protocol::quasistatic;
        else
            rd.fail(st->get("protocol"), prefix + "protocol",
                    "unknown protocol '" + *proto + "' (relax, compress, decompress, shear, minimize or quasistatic)");
        if (stage.protocol == Protocol::minimize || stage.protocol == Protocol::quasistatic) {
            parse_energy_stage(rd, *st, prefix, stage, arr->size());
            scene.stages.push_back(stage);
            continue;
        }
        for (const char* key : {"phi_step", "phi_tolerance", "dof"})
            if (st->get(key))
                rd.fail(st->get(key), prefix + key, "only a quasistatic or minimize stage takes this key");
        auto rate = rd.number(*st, prefix, "rate");
        if (stage.protocol == Protocol::relax) {
            if (rate && *rate != 0.0) rd.fail(st->get("rate"), prefix + "rate", "relax takes no rate");
        } else {
            if (!rate) rd.fail(st, prefix + "rate", "missing");
            if (*rate == 0.0) rd.fail(st->get("rate"), prefix + "rate", "must be non-zero (use protocol = \"relax\")");
            if (std::abs(*rate) > 10.0) rd.fail(st->get("rate"), prefix + "rate", "must have |rate| <= 10");
            stage.rate = *rate;
            if (*proto == "decompress" && stage.rate > 0) stage.rate = -stage.rate;
        }
        stage.until_phi = rd.number(*st, prefix, "until_phi");
        stage.strain = rd.number(*st, prefix, "strain");
        stage.duration = rd.number(*st, prefix, "duration");
        const int ends = (stage.until_phi ? 1 : 0) + (stage.strain ? 1 : 0) + (stage.duration ? 1 : 0);
        if (ends == 0)
            rd.fail(st, prefix + "duration", "the stage has no end condition (until_phi, strain or duration)");
        if (ends > 1) rd.fail(st, prefix + "duration", "give only one of until_phi, strain, duration");
        if (stage.until_phi && stage.protocol != Protocol::compress)
            rd.fail(st->get("until_phi"), prefix + "until_phi", "only a compress stage ends at a packing fraction");
        if (stage.until_phi && !(*stage.until_phi > 0 && *stage.until_phi < 1))
            rd.fail(st->get("until_phi"), prefix + "until_phi", "must be in (0, 1)");
        if (stage.strain && stage.protocol != Protocol::shear)
            rd.fail(st->get("strain"), prefix + "strain", "only a shear stage ends at a strain");
        if (stage.strain && !(*stage.strain > 0)) rd.fail(st->get("strain"), prefix + "strain", "must be > 0");
        if (stage.duration && !(*stage.duration > 0)) rd.fail(st->get("duration"), prefix + "duration", "must be > 0");
        scene.stages.push_back(stage);
    }
}

// [output]: directory, cadences, columns, trajectory formats.
void parse_output(const Reader& rd, const toml::table& root, Scene& scene) {
    // [output]
    scene.out_dir = (scene.dir / "out").lexically_normal();
    scene.columns = measurement_columns();
    if (const toml::table* out = rd.table(root, "output")) {
        rd.only(*out, "output.", "output");
        if (auto d = rd.string(*out, "output.", "dir")) {
            if (d->empty()) rd.fail(out->get("dir"), "output.dir", "must not be empty");
            std::filesystem::path p(*d);
            scene.out_dir = (p.is_absolute() ? p : scene.dir / p).lexically_normal();
        }
        scene.every = rd.number(*out, "output.", "every").value_or(key_default("output.every"));
        if (scene.every < 0) rd.fail(out->get("every"), "output.every", "must be >= 0");
        scene.trajectory_every =
            rd.number(*out, "output.", "trajectory_every").value_or(key_default("output.trajectory_every"));
        if (scene.trajectory_every < 0)
            rd.fail(out->get("trajectory_every"), "output.trajectory_every", "must be >= 0");
        if (const toml::node* n = out->get("trajectory_omega")) {
            const auto b = n->as_boolean();
            if (!b) rd.fail(n, "output.trajectory_omega", "must be true or false");
            scene.trajectory_omega = b->get();
        }
        scene.checkpoint_every =
            rd.number(*out, "output.", "checkpoint_every").value_or(key_default("output.checkpoint_every"));
        if (scene.checkpoint_every < 0)
            rd.fail(out->get("checkpoint_every"), "output.checkpoint_every", "must be >= 0 (seconds; 0: none)");
        scene.checkpoint_every_time =
            rd.number(*out, "output.", "checkpoint_every_time").value_or(key_default("output.checkpoint_every_time"));
        if (scene.checkpoint_every_time < 0)
            rd.fail(out->get("checkpoint_every_time"), "output.checkpoint_every_time", "must be >= 0 (0: none)");
        // trajectory_format: "xyz" (default), "gsd", "ovito", or an array of them.
        // trajectory.xyz is always written (the exact, resumable record); the others
        // are made from it when the run ends (trajectory_export.hpp).
        if (const toml::node* tf = out->get("trajectory_format")) {
            std::vector<const toml::node*> items;
            if (const toml::array* a = tf->as_array()) {
                for (const auto& e : *a) items.push_back(&e);
            } else {
                items.push_back(tf);
            }
            for (const toml::node* e : items) {
                auto name = e->as_string();
                if (!name)
                    rd.fail(e, "output.trajectory_format",
                            "expected \"xyz\", \"gsd\" or \"ovito\" (or an array of them)");
                const std::string f = name->get();
                if (f != "xyz" && f != "gsd" && f != "ovito")
                    rd.fail(e, "output.trajectory_format", "unknown format '" + f + "' (xyz, gsd or ovito)");
                if (f != "xyz" && std::find(scene.trajectory_formats.begin(), scene.trajectory_formats.end(), f) ==
                                      scene.trajectory_formats.end())
                    scene.trajectory_formats.push_back(f);
            }
            if (!scene.trajectory_formats.empty() && !(scene.trajectory_every > 0))
                rd.fail(tf, "output.trajectory_format", "needs output.trajectory_every > 0 (no trajectory is written)");
        }
        if (const toml::node* cols = out->get("columns")) {
            const toml::array* a = cols->as_array();
            if (!a) rd.fail(cols, "output.columns", "expected an array of column names");
            scene.columns.clear();
            for (const auto& c : *a) {
                auto s = c.as_string();
                if (!s) rd.fail(&c, "output.columns", "expected column names as strings");
                bool known = false;
                std::vector<std::string> names = measurement_columns();
                names.insert(names.end(), optional_measurement_columns().begin(), optional_measurement_columns().end());
                for (const auto& name : names) known = known || name == s->get();
                if (!known)
                    rd.fail(&c, "output.columns", "unknown column '" + s->get() + "'" + did_you_mean(s->get(), names));
                scene.columns.push_back(s->get());
            }
        }
    }
}

// [minimizer]: FIRE's parameters and stopping rules (only with a minimize or
// quasistatic stage).
void parse_minimizer(const Reader& rd, const toml::table& root, Scene& scene) {
    const toml::table* m = rd.table(root, "minimizer");
    const bool energy = scene.stages.size() == 1 && (scene.stages[0].protocol == Protocol::minimize ||
                                                     scene.stages[0].protocol == Protocol::quasistatic);
    if (energy) {
        // What a time integration writes has no meaning here.
        for (const char* key : {"render", "observables"})
            if (root.get(key))
                rd.fail(root.get(key), key, "a minimize or quasistatic scene takes no [" + std::string(key) + "]");
        if (const toml::table* out = root["output"].as_table())
            for (const char* key : {"every", "trajectory_every", "trajectory_omega", "columns", "trajectory_format",
                                    "checkpoint_every", "checkpoint_every_time"})
                if (out->get(key))
                    rd.fail(out->get(key), std::string("output.") + key,
                            "not used by a minimize or quasistatic scene (its measurements.csv has one row per "
                            "minimised state)");
    }
    if (!m) return;
    if (!energy) rd.fail(m, "minimizer", "only a minimize or quasistatic stage uses [minimizer]");
    rd.only(*m, "minimizer.", "minimizer");
    FireSettings& f = scene.minimizer;
    auto positive = [&](const char* key, double& value, double upper) {
        if (auto x = rd.number(*m, "minimizer.", key)) {
            if (!(*x > 0 && *x <= upper)) {
                std::ostringstream msg;
                msg << "must be in (0, " << upper << "]";
                rd.fail(m->get(key), std::string("minimizer.") + key, msg.str());
            }
            value = *x;
        }
    };
    positive("dt", f.dt, 10.0);
    positive("dt_max", f.dt_max, 10.0);
    positive("dt_min", f.dt_min, 10.0);
    positive("alpha_start", f.alpha_start, 1.0);
    positive("max_move", f.max_move, 10.0);
    positive("force_tolerance", f.force_tolerance, 1.0);
    positive("energy_tolerance", f.energy_tolerance, 1.0);
    positive("energy_change_tolerance", f.energy_change_tolerance, 1.0);
    if (auto x = rd.number(*m, "minimizer.", "f_alpha")) {
        if (!(*x > 0 && *x < 1)) rd.fail(m->get("f_alpha"), "minimizer.f_alpha", "must be in (0, 1)");
        f.f_alpha = *x;
    }
    if (auto x = rd.number(*m, "minimizer.", "f_dec")) {
        if (!(*x > 0 && *x < 1)) rd.fail(m->get("f_dec"), "minimizer.f_dec", "must be in (0, 1)");
        f.f_dec = *x;
    }
    if (auto x = rd.number(*m, "minimizer.", "f_inc")) {
        if (!(*x >= 1 && *x <= 2)) rd.fail(m->get("f_inc"), "minimizer.f_inc", "must be in [1, 2]");
        f.f_inc = *x;
    }
    if (auto x = rd.integer(*m, "minimizer.", "n_min")) {
        if (*x < 0 || *x > 1000000) rd.fail(m->get("n_min"), "minimizer.n_min", "must be in 0 .. 1e6");
        f.n_min = static_cast<int>(*x);
    }
    if (auto x = rd.integer(*m, "minimizer.", "check_every")) {
        if (*x < 1 || *x > 1000000) rd.fail(m->get("check_every"), "minimizer.check_every", "must be in 1 .. 1e6");
        f.check_every = static_cast<int>(*x);
    }
    if (auto x = rd.integer(*m, "minimizer.", "max_iterations")) {
        if (*x < 1 || *x > 1000000000000LL)
            rd.fail(m->get("max_iterations"), "minimizer.max_iterations", "must be in 1 .. 1e12");
        f.max_iterations = static_cast<long>(*x);
    }
    if (f.dt_max < f.dt)
        rd.fail(m->get("dt_max") ? m->get("dt_max") : m->get("dt"),
                m->get("dt_max") ? "minimizer.dt_max" : "minimizer.dt", "dt_max must be >= dt");
    if (f.dt_min > f.dt)
        rd.fail(m->get("dt_min") ? m->get("dt_min") : m->get("dt"),
                m->get("dt_min") ? "minimizer.dt_min" : "minimizer.dt", "dt_min must be <= dt");
}

// [render] and [observables] (handed on as they are) and [view].
void parse_tables(const Reader& rd, const toml::table& root, Scene& scene) {
    if (const toml::table* r = rd.table(root, "render")) scene.render = *r;
    if (const toml::table* o = rd.table(root, "observables")) scene.observables = *o;
    if (const toml::table* v = rd.table(root, "view")) {
        rd.only(*v, "view.", "view");
        if (auto c = rd.string(*v, "view.", "color")) {
            static const std::vector<std::string> modes = {"distinct", "orientation", "contacts", "omega", "energy"};
            if (std::find(modes.begin(), modes.end(), *c) == modes.end())
                rd.fail(v->get("color"), "view.color", "unknown colour mode '" + *c + "'" + did_you_mean(*c, modes));
            scene.view_color = *c;
        }
        if (const toml::node* n = v->get("contacts")) {
            const auto b = n->as_boolean();
            if (!b) rd.fail(n, "view.contacts", "must be true or false");
            scene.view_contacts = b->get();
        }
    }
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& file, const std::filesystem::path& dir,
                  const std::vector<std::string>& overrides) {
    Scene scene;
    scene.file = file;
    scene.dir = dir;
    toml::table root;
    try {
        root = toml::parse(text, std::string_view(file));
    } catch (const toml::parse_error& e) {
        throw InputError(located(file, static_cast<int>(e.source().begin.line), "", std::string(e.description())));
    }
    for (const auto& o : overrides) {
        apply_override(root, o);
        scene.overridden.insert(override_key(o));
    }
    scene.as_run = root;
    Reader rd(scene);
    rd.only(root, "", "");
    rd.string(root, "", "title");  // checked for type only
    rd.string(root, "", "description");

    parse_system(rd, root, scene);
    parse_integrator(rd, root, scene);
    parse_stages(rd, root, scene);
    parse_output(rd, root, scene);
    parse_minimizer(rd, root, scene);
    parse_tables(rd, root, scene);
    // Moved, not copied, so that its nodes keep their lines (scene_line, run.hpp).
    scene.as_run = std::move(root);
    return scene;
}

Scene load_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
    const std::string text = read_file(path);
    std::filesystem::path dir = path.parent_path();
    if (dir.empty()) dir = ".";
    return parse_scene(text, path.string(), dir, overrides);
}

Scene demo_scene(const std::vector<std::string>& overrides) {
    return parse_scene(demo_scene_text(), "<built-in demo>", ".", overrides);
}

}  // namespace staples
