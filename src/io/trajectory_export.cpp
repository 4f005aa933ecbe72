#include "trajectory_export.hpp"

#include "error.hpp"
#include "forces.hpp"
#include "io.hpp"
#include "snapshot_builder.hpp"
#include "version.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <numbers>

namespace staples {
namespace {

std::string number(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return buf;
}

// A distinct colour per staple: hues a golden angle apart, two lightness levels.
std::array<double, 3> staple_color(int i) {
    const double h = std::fmod(i * 0.6180339887498949, 1.0) * 6.0;
    const double v = i % 2 ? 0.75 : 0.95, s = 0.7;
    const double c = v * s, x = c * (1.0 - std::abs(std::fmod(h, 2.0) - 1.0)), m = v - c;
    double r = 0, g = 0, b = 0;
    switch (static_cast<int>(h)) {
        case 0:
            r = c;
            g = x;
            break;
        case 1:
            r = x;
            g = c;
            break;
        case 2:
            g = c;
            b = x;
            break;
        case 3:
            g = x;
            b = c;
            break;
        case 4:
            r = x;
            b = c;
            break;
        default:
            r = c;
            b = x;
            break;
    }
    return {r + m, g + m, b + m};
}

// The comment line's box part, as state files write it.
std::string box_fields(const State& state) {
    const double S = state.box().shift();
    return "Lattice=\"" + number(state.L) + " 0 0 " + number(S) + " " + number(state.L) + " 0 0 0 1\" Origin=\"" +
           number(-0.5 * (state.L + S)) + " " + number(-0.5 * state.L) + " -0.5\" pbc=\"T T F\"";
}

// GSD file layer (version 2.0): a 256-byte header, the data chunks, the index (32-byte
// entries sorted by frame, then name id; the first with location 0 ends it) and the
// name list (0-terminated names in 64-byte segments).
class GsdBuilder {
public:
    enum Type : std::uint8_t { u8 = 1, u32 = 3, u64 = 4, i8 = 5, f32 = 9, f64 = 10 };

    explicit GsdBuilder(const std::vector<std::string>& names) : names_(names) { bytes_.assign(256, '\0'); }

    template <class T>
    void chunk(std::uint64_t frame, const std::string& name, Type type, std::uint64_t N, std::uint32_t M,
               const std::vector<T>& data) {
        const auto it = std::find(names_.begin(), names_.end(), name);
        Entry e;
        e.frame = frame;
        e.N = N;
        e.M = M;
        e.id = static_cast<std::uint16_t>(it - names_.begin());
        e.type = type;
        e.location = static_cast<std::int64_t>(bytes_.size());
        bytes_.append(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(T));
        entries_.push_back(e);
    }

    std::string finish(const std::string& application) {
        std::stable_sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) {
            return a.frame != b.frame ? a.frame < b.frame : a.id < b.id;
        });
        const std::uint64_t index_location = bytes_.size();
        const std::uint64_t index_entries = entries_.size() + 1;  // a zero entry ends the list
        for (const Entry& e : entries_) {
            put(e.frame);
            put(e.N);
            put(e.location);
            put(e.M);
            put(e.id);
            put(e.type);
            put(std::uint8_t{0});
        }
        bytes_.append(32, '\0');
        const std::uint64_t namelist_location = bytes_.size();
        std::string names;
        for (const std::string& n : names_) names += n + '\0';
        names += '\0';
        const std::uint64_t segments = (names.size() + 63) / 64;
        names.resize(segments * 64, '\0');
        bytes_ += names;
        // The header.
        std::string h;
        auto add = [&h](const auto& v) { h.append(reinterpret_cast<const char*>(&v), sizeof v); };
        add(std::uint64_t{0x65DF65DF65DF65DFull});
        add(index_location);
        add(index_entries);
        add(namelist_location);
        add(segments);
        add(std::uint32_t{(1u << 16) | 4u});  // hoomd schema 1.4
        add(std::uint32_t{(2u << 16) | 0u});  // file layer 2.0
        std::string app = application.substr(0, 63), schema = "hoomd";
        app.resize(64, '\0');
        schema.resize(64, '\0');
        h += app + schema;
        h.resize(256, '\0');
        std::memcpy(bytes_.data(), h.data(), 256);
        return std::move(bytes_);
    }

private:
    struct Entry {
        std::uint64_t frame = 0, N = 0;
        std::int64_t location = 0;
        std::uint32_t M = 0;
        std::uint16_t id = 0;
        std::uint8_t type = 0;
    };
    template <class T>
    void put(const T& v) {
        bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
    }

    std::vector<std::string> names_;
    std::vector<Entry> entries_;
    std::string bytes_;
};

std::vector<std::int8_t> padded_strings(const std::vector<std::string>& strings, std::uint32_t& width) {
    std::size_t w = 1;
    for (const auto& s : strings) w = std::max(w, s.size() + 1);
    width = static_cast<std::uint32_t>(w);
    std::vector<std::int8_t> out(strings.size() * w, 0);
    for (std::size_t k = 0; k < strings.size(); ++k)
        std::memcpy(out.data() + k * w, strings[k].data(), strings[k].size());
    return out;
}

std::string json_number(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", x);
    return buf;
}

std::string json_points(const std::vector<Eigen::Vector2d>& v) {
    std::string out = "[";
    for (std::size_t k = 0; k < v.size(); ++k)
        out += (k ? ", [" : "[") + json_number(v[k].x()) + ", " + json_number(v[k].y()) + "]";
    return out + "]";
}

std::string polygon_json(const std::vector<Eigen::Vector2d>& v, double rounding) {
    return "{\"type\": \"Polygon\", \"rounding_radius\": " + json_number(rounding) +
           ", \"vertices\": " + json_points(v) + "}";
}

// A type name for a size species: "disk_1.4"; the index where two would print alike.
std::vector<std::string> species_names(const std::string& kind, const std::vector<double>& diameters) {
    std::vector<std::string> names;
    for (std::size_t k = 0; k < diameters.size(); ++k) {
        char buf[48];
        std::snprintf(buf, sizeof buf, "%s_%g", kind.c_str(), diameters[k]);
        names.emplace_back(buf);
    }
    for (std::size_t k = 0; k < names.size(); ++k)
        if (std::count(names.begin(), names.end(), names[k]) > 1) names[k] += "_" + std::to_string(k);
    return names;
}

}  // namespace

const std::vector<std::string>& export_formats() {
    static const std::vector<std::string> formats{"ovito", "gsd"};
    return formats;
}

std::string format_ovito_frame(const State& state) {
    const Snapshot snap = make_snapshot(state, nullptr);
    const double s = std::sqrt(0.5);
    const int rods = state.shape.rods;  // a staple's 3; other shapes' own (docs/physics.md, "Other shapes")
    std::string out =
        std::to_string(rods * state.size()) + "\n" + box_fields(state) +
        " Properties=species:S:1:pos:R:3:orientation:R:4:aspherical_shape:R:3:molecule:I:1:rod:I:1:color:R:3:axis:R:3"
        " Time=" +
        number(state.time) + " Strain=" + number(state.strain) + " A=" + number(state.shape.A) +
        " D=" + number(state.shape.D) + "\n";
    for (int i = 0; i < state.size(); ++i) {
        const auto color = staple_color(i);
        const double r = 0.5 * state.shape.diameter(i);
        for (int k = 0; k < rods; ++k) {
            const RodAxis& a = snap.rods[i][k];
            const Eigen::Vector2d c = 0.5 * (a.from + a.to);
            const double len = (a.to - a.from).norm();
            const Eigen::Vector2d u = len > 0 ? Eigen::Vector2d((a.to - a.from) / len) : Eigen::Vector2d(1.0, 0.0);
            // The rotation of the local z axis onto u: 90 degrees about z x u = (-u_y, u_x, 0);
            // OVITO's order is (x, y, z, w).
            out += "X " + number(c.x()) + " " + number(c.y()) + " 0 " + number(-u.y() * s) + " " + number(u.x() * s) +
                   " 0 " + number(s) + " " + number(r) + " " + number(r) + " " + number((a.to - a.from).norm()) + " " +
                   std::to_string(i + 1) + " " + std::to_string(k) + " " + number(color[0]) + " " + number(color[1]) +
                   " " + number(color[2]) + " " + number(a.to.x() - a.from.x()) + " " + number(a.to.y() - a.from.y()) +
                   " 0\n";
        }
    }
    return out;
}

std::vector<Eigen::Vector2d> staple_outline(const StapleShape& shape, int arc_segments) {
    const double A = shape.A, a = 0.5 * shape.D, h = 0.5 * A + shape.D;
    // Body frame of docs/physics.md's table, moved so that r_i is the origin: the spine at
    // y = c, the barbs from y = c down to c - A.
    const double c = shape.offset;
    std::vector<Eigen::Vector2d> v;
    auto arc = [&](double cx, double cy, double from, double to) {
        for (int k = 0; k <= arc_segments; ++k) {
            const double t = from + (to - from) * k / arc_segments;
            v.emplace_back(cx + a * std::cos(t), cy + a * std::sin(t));
        }
    };
    const double pi = std::numbers::pi;
    arc(h, c, 0.0, 0.5 * pi);       // top of the right barb, to (h, c + a)
    arc(-h, c, 0.5 * pi, pi);       // along the top to the left barb's cap
    arc(-h, c - A, pi, 2.0 * pi);   // the left barb's tip
    v.emplace_back(-h + a, c - a);  // up its inner side to the spine's underside
    v.emplace_back(h - a, c - a);
    arc(h, c - A, pi, 2.0 * pi);  // down the right barb's inner side, round its tip
    return v;                     // up its outer side back to the start
}

GsdTypes gsd_types(const State& state) {
    const StapleShape& shape = state.shape;
    GsdTypes t;
    t.typeid_.assign(static_cast<std::size_t>(state.size()), 0);
    auto species_of = [&](int i) {
        const auto& d = shape.species_D;
        return static_cast<std::uint32_t>(std::find(d.begin(), d.end(), shape.diameter(i)) - d.begin());
    };
    switch (shape.kind) {
        case ShapeKind::staple:
            t.names = {"staple"};
            t.shapes = {polygon_json(staple_outline(shape), 0.0)};
            break;
        case ShapeKind::disk:
            // One type per diameter: readers that draw from the type (a Sphere of one
            // diameter) and readers that draw from particles/diameter both see the sizes.
            t.names = species_names("disk", shape.species_D);
            for (double d : shape.species_D)
                t.shapes.push_back("{\"type\": \"Sphere\", \"diameter\": " + json_number(d) + "}");
            for (int i = 0; i < state.size(); ++i) t.typeid_[static_cast<std::size_t>(i)] = species_of(i);
            t.diameter = true;
            break;
        case ShapeKind::rod: {
            // A spheropolygon: the axis rounded by the radius. HOOMD writes a 2-vertex one;
            // OVITO refuses a Polygon of fewer than 3 vertices, so the axis' midpoint is the
            // third (a polygon of no area, whose rounding is exactly the spherocylinder).
            const std::vector<double> sizes = shape.species_D.empty() ? std::vector<double>{shape.D} : shape.species_D;
            t.names = shape.species_D.empty() ? std::vector<std::string>{"rod"} : species_names("rod", sizes);
            for (double d : sizes) {
                const double h = 0.5 * shape.A * d / shape.D;
                t.shapes.push_back(polygon_json(
                    {Eigen::Vector2d(-h, 0.0), Eigen::Vector2d(h, 0.0), Eigen::Vector2d(0.0, 0.0)}, 0.5 * d));
            }
            if (!shape.species_D.empty())
                for (int i = 0; i < state.size(); ++i) t.typeid_[static_cast<std::size_t>(i)] = species_of(i);
            break;
        }
        case ShapeKind::composite: {
            t.names = {"composite"};
            const auto rings = rods_outline(shape);
            if (rings.size() == 1) {
                t.shapes = {polygon_json(rings.front(), 0.0)};
            } else {
                // Several pieces or a hole: no simple polygon; each rod's outline as a fan of
                // triangles (z = 0) of a Mesh, which overlap where the rods do.
                std::string vertices = "[", indices = "[";
                int base = 0;
                for (int k = 0; k < shape.rods; ++k) {
                    const auto v = rod_outline(shape.body_from[k], shape.body_to[k], 0.5 * shape.D, 16);
                    const Eigen::Vector2d c = 0.5 * (shape.body_from[k] + shape.body_to[k]);
                    vertices += (k ? ", [" : "[") + json_number(c.x()) + ", " + json_number(c.y()) + ", 0]";
                    for (const auto& q : v) vertices += ", [" + json_number(q.x()) + ", " + json_number(q.y()) + ", 0]";
                    const int n = static_cast<int>(v.size());
                    for (int e = 0; e < n; ++e)
                        indices += std::string(base + e ? ", " : "") + "[" + std::to_string(base) + ", " +
                                   std::to_string(base + 1 + e) + ", " + std::to_string(base + 1 + (e + 1) % n) + "]";
                    base += n + 1;
                }
                t.shapes = {"{\"type\": \"Mesh\", \"vertices\": " + vertices + "], \"indices\": " + indices + "]}"};
            }
            break;
        }
    }
    return t;
}

std::string gsd_file(const std::vector<State>& frames) {
    if (frames.empty()) throw InputError("gsd: no frames to write");
    const std::vector<std::string> names{"configuration/step",
                                         "configuration/dimensions",
                                         "configuration/box",
                                         "particles/N",
                                         "particles/types",
                                         "particles/typeid",
                                         "particles/type_shapes",
                                         "particles/diameter",
                                         "particles/position",
                                         "particles/orientation",
                                         "log/t",
                                         "log/phi",
                                         "log/strain",
                                         "log/L",
                                         "log/p",
                                         "log/z"};
    GsdBuilder g(names);
    const StapleShape& shape = frames.front().shape;
    ForceField field(shape, 0.5);
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const State& s = frames[f];
        if (s.size() != frames.front().size() || s.shape.kind != shape.kind || s.shape.A != shape.A ||
            s.shape.drag != shape.drag || s.shape.particle_D != shape.particle_D ||
            s.shape.input_rods != shape.input_rods)
            throw InputError("gsd: frame " + std::to_string(f) + " has another N, shape, size or drag than frame 0");
        const std::uint64_t n = static_cast<std::uint64_t>(s.size());
        const Box box = s.box();
        g.chunk(f, "configuration/step", GsdBuilder::u64, 1, 1, std::vector<std::uint64_t>{f});
        if (f == 0) g.chunk(f, "configuration/dimensions", GsdBuilder::u8, 1, 1, std::vector<std::uint8_t>{2});
        // HOOMD box [Lx, Ly, Lz, xy, xz, yz]: a2 = (xy Ly, Ly), so xy = S / L.
        g.chunk(f, "configuration/box", GsdBuilder::f32, 6, 1,
                std::vector<float>{static_cast<float>(s.L), static_cast<float>(s.L), 1.0f,
                                   static_cast<float>(box.shift() / s.L), 0.0f, 0.0f});
        g.chunk(f, "particles/N", GsdBuilder::u32, 1, 1, std::vector<std::uint32_t>{static_cast<std::uint32_t>(n)});
        if (f == 0) {
            // The particles' types, sizes and shapes do not change: written once (GSD
            // readers take a chunk missing from a frame from frame 0).
            const GsdTypes types = gsd_types(s);
            std::uint32_t w = 0;
            const auto names_chunk = padded_strings(types.names, w);
            g.chunk(f, "particles/types", GsdBuilder::i8, types.names.size(), w, names_chunk);
            g.chunk(f, "particles/typeid", GsdBuilder::u32, n, 1, types.typeid_);
            const auto shapes = padded_strings(types.shapes, w);
            g.chunk(f, "particles/type_shapes", GsdBuilder::i8, types.shapes.size(), w, shapes);
            if (types.diameter) {
                std::vector<float> diameter(n);
                for (std::uint64_t i = 0; i < n; ++i)
                    diameter[i] = static_cast<float>(s.shape.diameter(static_cast<int>(i)));
                g.chunk(f, "particles/diameter", GsdBuilder::f32, n, 1, diameter);
            }
        }
        std::vector<float> pos(3 * n), quat(4 * n);
        for (std::uint64_t i = 0; i < n; ++i) {
            // Inside HOOMD's cell (centred on the origin, the state files' declared cell).
            pos[3 * i] = static_cast<float>(cell_x(box, s.position[i]));
            pos[3 * i + 1] = static_cast<float>(s.position[i].y());
            pos[3 * i + 2] = 0.0f;
            quat[4 * i] = static_cast<float>(std::cos(0.5 * s.theta[i]));
            quat[4 * i + 3] = static_cast<float>(std::sin(0.5 * s.theta[i]));
        }
        g.chunk(f, "particles/position", GsdBuilder::f32, n, 3, pos);
        g.chunk(f, "particles/orientation", GsdBuilder::f32, n, 4, quat);
        const ContactReport rep = field.report(s.position, s.theta, box);
        const std::vector<std::pair<std::string, double>> log{
            {"log/t", s.time}, {"log/phi", s.packing_fraction()}, {"log/strain", s.strain},
            {"log/L", s.L},    {"log/p", rep.pressure()},         {"log/z", rep.mean_contact_number()}};
        for (const auto& [name, value] : log) g.chunk(f, name, GsdBuilder::f64, 1, 1, std::vector<double>{value});
    }
    return g.finish(std::string("staples ") + staples_version);
}

void write_trajectory_as(const std::vector<State>& frames, const std::string& format,
                         const std::filesystem::path& out) {
    if (format == "ovito") {
        std::string text;
        for (const State& s : frames) text += format_ovito_frame(s);
        write_file_atomic(out, text);
    } else if (format == "gsd") {
        write_file_atomic(out, gsd_file(frames));
    } else {
        throw InputError(located("--to", 0, "", "unknown format '" + format + "' (ovito or gsd)"));
    }
}

void export_trajectory(const std::filesystem::path& in, const std::string& format, const std::filesystem::path& out) {
    if (std::find(export_formats().begin(), export_formats().end(), format) == export_formats().end())
        throw InputError(located("--to", 0, "", "unknown format '" + format + "' (ovito or gsd)"));
    write_trajectory_as(read_trajectory(in), format, out);
}

}  // namespace staples
