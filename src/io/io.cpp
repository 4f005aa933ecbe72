#include "io.hpp"

#include "appended_files.hpp"
#include "shape.hpp"

#include "error.hpp"
#include "output_dir.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include <fcntl.h>
#include <unistd.h>

namespace staples {
namespace {

// The species of every row: ASE's dummy element (a chemical symbol it accepts; OVITO
// takes any name). Readers of this project ignore the species column.
constexpr const char* species = "X";

std::string number(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return buf;
}

// Splits the extended-XYZ comment line into key=value pairs (values may be quoted).
std::map<std::string, std::string> parse_comment(const std::string& line, const std::string& name, int lineno) {
    std::map<std::string, std::string> kv;
    std::size_t i = 0;
    const std::size_t n = line.size();
    while (i < n) {
        while (i < n && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
        if (i >= n) break;
        std::size_t k0 = i;
        while (i < n && line[i] != '=' && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
        std::string key = line.substr(k0, i - k0);
        if (i >= n || line[i] != '=')
            throw InputError(located(name, lineno, key, "expected key=value in the comment line"));
        ++i;
        std::string value;
        if (i < n && line[i] == '"') {
            std::size_t close = line.find('"', i + 1);
            if (close == std::string::npos) throw InputError(located(name, lineno, key, "unterminated quoted value"));
            value = line.substr(i + 1, close - i - 1);
            i = close + 1;
        } else {
            std::size_t v0 = i;
            while (i < n && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
            value = line.substr(v0, i - v0);
        }
        kv[key] = value;
    }
    return kv;
}

double parse_double(const std::string& text, const std::string& name, int lineno, const std::string& key) {
    double x = 0.0;
    const char* b = text.data();
    const char* e = b + text.size();
    auto [ptr, ec] = std::from_chars(b, e, x);
    if (ec != std::errc() || ptr != e) throw InputError(located(name, lineno, key, "not a number: '" + text + "'"));
    if (!std::isfinite(x)) throw InputError(located(name, lineno, key, "not finite: '" + text + "'"));
    return x;
}

std::vector<std::string> split_ws(const std::string& line) {
    std::vector<std::string> out;
    std::istringstream in(line);
    std::string w;
    while (in >> w) out.push_back(w);
    return out;
}

std::vector<std::string> split(const std::string& text, char sep) {
    std::vector<std::string> out;
    std::string cur;
    for (char ch : text) {
        if (ch == sep) {
            out.push_back(cur);
            cur.clear();
        } else
            cur += ch;
    }
    out.push_back(cur);
    return out;
}

// The cell that readers see is the parallelogram O + u (L, 0) + v (S, L), u, v in [0, 1),
// with O = (-(L + S)/2, -L/2): centred on the origin like the engine's box, and the same
// cell as a HOOMD box of tilt S/L (GSD). r lies in the rectangle [-L/2, L/2)^2, which has
// the cell's y range, so its x moves by one box side at most: up where the tilt has
// pushed the cell's left edge past r, down where r lies beyond its right edge.
double cell_left_edge(const Box& box, double y) {
    const double S = box.shift();
    return -0.5 * (box.L + S) + (y + 0.5 * box.L) / box.L * S;
}

}  // namespace

double cell_x(const Box& box, const Eigen::Vector2d& r) {
    const double edge = cell_left_edge(box, r.y());
    double x = r.x();
    if (x < edge)
        x += box.L;
    else if (x >= edge + box.L)
        x -= box.L;
    return x;
}

std::string format_frame(const State& state, const ExtraColumns& extra) {
    const int n = state.size();
    const Box box = state.box();
    const double S = box.shift();
    // Tilted (S != 0): pos is r_i moved into the declared cell, which changes x by L for
    // some staples and rounds it, so the exact x of r_i is kept in x_le.
    const bool with_x_le = S != 0.0;
    std::string out = std::to_string(n) + "\n";
    out += "Lattice=\"" + number(state.L) + " 0 0 " + number(S) + " " + number(state.L) + " 0 0 0 1\" Origin=\"" +
           number(-0.5 * (state.L + S)) + " " + number(-0.5 * state.L) + " -0.5\" pbc=\"T T F\"" +
           " Properties=species:S:1:pos:R:3:theta:R:1";
    const bool with_omega = static_cast<int>(extra.angular_velocity.size()) == n && n > 0;
    const bool with_z = static_cast<int>(extra.contact_number.size()) == n && n > 0;
    // Shapes with sizes (disks, polydisperse rods) carry each particle's diameter.
    const bool with_size = state.shape.sized();
    if (with_size) out += ":diameter:R:1";
    if (with_x_le) out += ":x_le:R:1";
    if (with_omega) out += ":omega:R:1";
    if (with_z) out += ":z:I:1";
    out += " Time=" + number(state.time) + " Strain=" + number(state.strain) + " A=" + number(state.shape.A) +
           " D=" + number(state.shape.D) + " Drag=" + to_string(state.shape.drag);
    // A staple's line stays as it always was; other shapes name themselves.
    const StapleShape& shape = state.shape;
    if (shape.kind != ShapeKind::staple) {
        out += " Shape=" + to_string(shape.kind);
        auto list = [&](const std::vector<double>& v) {
            std::string t;
            for (std::size_t k = 0; k < v.size(); ++k) t += (k ? " " : "") + number(v[k]);
            return t;
        };
        if (shape.sized())
            out += " Diameters=\"" + list(shape.species_D) + "\" Fractions=\"" + list(shape.species_fraction) + "\"";
        if (shape.kind == ShapeKind::composite) {
            std::vector<double> flat;
            for (const auto& r : shape.input_rods) flat.insert(flat.end(), r.begin(), r.end());
            out += " Rods=\"" + list(flat) + "\"";
        }
    }
    out += "\n";
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector2d& r = state.position[i];
        out += std::string(species) + " " + number(with_x_le ? cell_x(box, r) : r.x()) + " " + number(r.y()) + " 0 " +
               number(state.theta[i]);
        if (with_size) out += " " + number(shape.diameter(i));
        if (with_x_le) out += " " + number(r.x());
        if (with_omega) out += " " + number(extra.angular_velocity[i]);
        if (with_z) out += " " + std::to_string(extra.contact_number[i]);
        out += "\n";
    }
    return out;
}

void write_file_atomic(const std::filesystem::path& path, const std::string& text, bool durable) {
    // POSIX calls, so that the data can be fsync'd before the rename makes it visible.
    const std::filesystem::path tmp = path.string() + ".tmp";
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw InputError(located(path.string(), 0, "", "cannot write file: " + os_reason()));
    std::size_t done = 0;
    while (done < text.size()) {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const std::string reason = os_reason();
            ::close(fd);
            ::unlink(tmp.c_str());
            throw InputError(located(path.string(), 0, "", "write failed: " + reason));
        }
        done += static_cast<std::size_t>(n);
    }
    if (durable && ::fsync(fd) != 0) {
        const std::string reason = os_reason();
        ::close(fd);
        throw InputError(located(path.string(), 0, "", "fsync failed: " + reason));
    }
    if (::close(fd) != 0) throw InputError(located(path.string(), 0, "", "write failed: " + os_reason()));
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw InputError(located(path.string(), 0, "", "cannot rename into place: " + ec.message()));
    if (durable) sync_directory_of(path);
}

void write_file_atomic(OutputSet& outputs, const std::filesystem::path& path, const std::string& text, bool durable) {
    write_file_atomic(path, text, durable);
    outputs.note(path);
}

void sync_file(const std::filesystem::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return;
    ::fsync(fd);
    ::close(fd);
}

void sync_directory_of(const std::filesystem::path& path) {
    const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    ::fsync(fd);
    ::close(fd);
}

void write_state(const std::filesystem::path& path, const State& state, const ExtraColumns& extra) {
    write_file_atomic(path, format_frame(state, extra), true);
}

void write_state(OutputSet& outputs, const std::filesystem::path& path, const State& state, const ExtraColumns& extra) {
    write_file_atomic(outputs, path, format_frame(state, extra), true);
}

void append_frame(const std::filesystem::path& path, const State& state, const ExtraColumns& extra) {
    const std::string text = format_frame(state, extra);
    std::FILE* f = std::fopen(path.c_str(), "ab");
    if (!f) throw InputError(located(path.string(), 0, "", "cannot append to trajectory"));
    const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    std::fclose(f);
    if (!ok) throw InputError(located(path.string(), 0, "", "write failed"));
}

void append_frame(OutputSet& outputs, const std::filesystem::path& path, const State& state,
                  const ExtraColumns& extra) {
    append_frame(path, state, extra);
    outputs.note(path);
}

std::string read_file(const std::filesystem::path& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw InputError(located(path.string(), 0, "", "cannot read: it is a directory"));
    errno = 0;
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw InputError(
            located(path.string(), 0, "", "cannot open file: " + (errno ? os_reason() : std::string("unreadable"))));
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

namespace {

// Where a frame's columns are, from its Properties (name:type:count triples).
struct Columns {
    int pos = -1, theta = -1, x_le = -1, omega = -1, diameter = -1, count = 0;
};

template <class Map>
Columns column_layout(const Map& kv, const std::string& name, int comment_line) {
    Columns c;
    auto it = kv.find("Properties");
    if (it == kv.end()) throw InputError(located(name, comment_line, "Properties", "missing"));
    const auto parts = split(it->second, ':');
    if (parts.size() % 3 != 0)
        throw InputError(located(name, comment_line, "Properties", "expected name:type:count triples"));
    for (std::size_t p = 0; p < parts.size(); p += 3) {
        int width = 0;
        auto [ptr, ec] = std::from_chars(parts[p + 2].data(), parts[p + 2].data() + parts[p + 2].size(), width);
        if (ec != std::errc() || width <= 0 || width > 64)
            throw InputError(located(name, comment_line, "Properties", "bad column count '" + parts[p + 2] + "'"));
        if (parts[p] == "pos") {
            if (width < 2) throw InputError(located(name, comment_line, "Properties", "pos needs 2 or 3 columns"));
            c.pos = c.count;
        }
        if (parts[p] == "theta") c.theta = c.count;
        if (parts[p] == "x_le") c.x_le = c.count;
        if (parts[p] == "omega") c.omega = c.count;
        if (parts[p] == "diameter") c.diameter = c.count;
        c.count += width;
    }
    if (c.pos < 0 || c.theta < 0)
        throw InputError(located(name, comment_line, "Properties", "needs pos and theta columns"));
    return c;
}

using Comment = std::map<std::string, std::string>;

// The text's lines one by one, counted, a trailing CR dropped.
struct LineReader {
    std::istringstream in;
    int lineno = 0;
    bool next(std::string& out) {
        if (!std::getline(in, out)) return false;
        ++lineno;
        if (!out.empty() && out.back() == '\r') out.pop_back();
        return true;
    }
};

// A frame's first line: its number of staples.
long long frame_count(const std::string& line, const std::string& name, int lineno) {
    const auto count_words = split_ws(line);
    long long count = -1;
    if (count_words.size() == 1) {
        const std::string& w = count_words[0];
        auto [ptr, ec] = std::from_chars(w.data(), w.data() + w.size(), count);
        if (ec != std::errc() || ptr != w.data() + w.size()) count = -1;
    }
    if (count <= 0)
        throw InputError(located(name, lineno, "N", "expected a positive number of staples, got '" + line + "'"));
    if (count > 100000000) throw InputError(located(name, lineno, "N", "too many staples: " + line));
    return count;
}

// Lattice (and Origin, only checked): the box side L and the cell's tilt S.
void read_cell(const Comment& kv, const std::string& name, int comment_line, double& L, double& S) {
    auto lattice = kv.find("Lattice");
    if (lattice == kv.end()) throw InputError(located(name, comment_line, "Lattice", "missing"));
    const auto lat = split_ws(lattice->second);
    if (lat.size() != 9) throw InputError(located(name, comment_line, "Lattice", "expected 9 numbers"));
    double m[9];
    for (int k = 0; k < 9; ++k) m[k] = parse_double(lat[k], name, comment_line, "Lattice");
    L = m[0];
    if (!(L > 0) || m[1] != 0 || m[2] != 0 || m[4] != L || m[5] != 0 || m[6] != 0 || m[7] != 0 || m[8] != 1)
        throw InputError(located(name, comment_line, "Lattice", "expected \"L 0 0 S L 0 0 0 1\" with L > 0"));
    S = m[3];
    if (auto it = kv.find("Origin"); it != kv.end()) {
        // Where the cell starts; positions are absolute, so only checked.
        const auto origin = split_ws(it->second);
        if (origin.size() != 3) throw InputError(located(name, comment_line, "Origin", "expected 3 numbers"));
        for (const auto& w : origin) parse_double(w, name, comment_line, "Origin");
    }
}

// The frame's shape from Shape, A, D, Drag and the keys its kind needs (Diameters,
// Fractions, Rods); kind and file_drag say what the header named.
StapleShape read_frame_shape(const Comment& kv, const std::string& name, int comment_line, ShapeKind& kind,
                             DragModel& file_drag) {
    kind = ShapeKind::staple;
    if (auto it = kv.find("Shape"); it != kv.end() && !parse_shape_kind(it->second, kind))
        throw InputError(located(name, comment_line, "Shape",
                                 "unknown shape '" + it->second + "' (staple, rod, disk or composite)"));
    const bool needs_A = kind == ShapeKind::staple || kind == ShapeKind::rod;
    double A = 4.0;
    if (auto it = kv.find("A"); it != kv.end()) A = parse_double(it->second, name, comment_line, "A");
    if (needs_A && !(A > 0)) throw InputError(located(name, comment_line, "A", "must be > 0"));
    if (auto it = kv.find("D"); it != kv.end()) {
        if (parse_double(it->second, name, comment_line, "D") != 1.0)
            throw InputError(located(name, comment_line, "D", "must be 1 (lengths are in units of D)"));
    }
    file_drag = DragModel::thin_rod;
    if (auto it = kv.find("Drag"); it != kv.end() && !parse_drag_model(it->second, file_drag))
        throw InputError(located(name, comment_line, "Drag", "unknown drag model '" + it->second + "'"));
    auto numbers_of = [&](const char* key) {
        auto it = kv.find(key);
        if (it == kv.end())
            throw InputError(located(name, comment_line, key, "missing (Shape=" + to_string(kind) + " needs it)"));
        std::vector<double> v;
        for (const auto& w : split_ws(it->second)) v.push_back(parse_double(w, name, comment_line, key));
        return v;
    };
    const char* shape_key = "Shape";
    try {
        switch (kind) {
            case ShapeKind::staple: return StapleShape::make(A, file_drag);
            case ShapeKind::rod:
                if (kv.count("Diameters")) {  // polydisperse rods
                    shape_key = "Diameters";
                    const auto d = numbers_of("Diameters");
                    shape_key = "Fractions";
                    return make_rod_shape(A, file_drag, d, numbers_of("Fractions"));
                }
                return make_rod_shape(A, file_drag);
            case ShapeKind::disk: {
                shape_key = "Diameters";
                const auto d = numbers_of("Diameters");
                shape_key = "Fractions";
                return make_disk_shape(d, numbers_of("Fractions"), file_drag);
            }
            case ShapeKind::composite: {
                shape_key = "Rods";
                const auto v = numbers_of("Rods");
                if (v.empty() || v.size() % 4 != 0) throw InputError("expected x0 y0 x1 y1 for each rod");
                std::vector<std::array<double, 4>> rods;
                for (std::size_t k = 0; k < v.size(); k += 4) rods.push_back({v[k], v[k + 1], v[k + 2], v[k + 3]});
                return make_composite_shape(rods, file_drag);
            }
        }
    } catch (const InputError& e) {
        const std::string what = e.what();
        if (what.find(name) == 0) throw;  // already located
        throw InputError(located(name, comment_line, shape_key, what));
    }
    return StapleShape{};
}

// One staple's line (its words) appended to s: position, angle, diameter when the
// shape is sized, omega into `omega` when given and the frame has the column. S is the
// cell's tilt.
void read_staple(const std::vector<std::string>& words, const Columns& cols, double S, const std::string& name,
                 int lineno, State& s, std::vector<double>* omega) {
    const double L = s.L;
    const int pos_col = cols.pos, x_le_col = cols.x_le;
    double x = parse_double(words[pos_col], name, lineno, "pos");
    const double x_pos = x;
    if (x_le_col >= 0) {
        // The exact x of r_i; pos.x is the same point moved into the declared cell.
        const double x_le = parse_double(words[x_le_col], name, lineno, "x_le");
        const double d = x - x_le;
        if (!(std::abs(d - std::round(d / L) * L) <= 1e-9 * std::max(1.0, std::abs(x) + L)))
            throw InputError(located(name, lineno, "x_le", "differs from pos by more than a whole box side"));
        x = x_le;
    }
    const double y = parse_double(words[pos_col + 1], name, lineno, "pos");
    // A point more than a box side outside the box is no typo the wrap should hide
    // (docs/outputs.md, "Inputs checked at the door"); a tilted cell reaches |S|
    // further in x.
    const int bad_column = !(std::abs(y) <= 1.5 * L)                     ? pos_col + 2
                           : !(std::abs(x_pos) <= 1.5 * L + std::abs(S)) ? pos_col + 1
                                                                         : 0;
    if (bad_column || (x_le_col >= 0 && !(std::abs(x) <= 1.5 * L))) {
        const int column = bad_column ? bad_column : x_le_col + 1;
        char side[32];
        std::snprintf(side, sizeof side, "%g", L);
        throw InputError(located(name, lineno,
                                 column == pos_col + 2   ? "pos.y"
                                 : column == pos_col + 1 ? "pos.x"
                                                         : "x_le",
                                 "column " + std::to_string(column) + ": " + words[column - 1] +
                                     " lies more than one box side (L = " + side + ") outside the box"));
    }
    s.position.emplace_back(x, y);
    s.theta.push_back(parse_double(words[cols.theta], name, lineno, "theta"));
    if (s.shape.sized()) {
        const double d = parse_double(words[cols.diameter], name, lineno, "diameter");
        if (std::find(s.shape.species_D.begin(), s.shape.species_D.end(), d) == s.shape.species_D.end())
            throw InputError(located(name, lineno, "diameter", "not one of the Diameters of the header"));
        s.shape.particle_D.push_back(d);
    }
    if (omega && cols.omega >= 0) omega->push_back(parse_double(words[cols.omega], name, lineno, "omega"));
}

}  // namespace

std::vector<State> parse_frames(const std::string& text, const std::string& name, std::optional<DragModel> drag,
                                std::size_t max_frames, std::vector<ExtraColumns>* extras) {
    std::vector<State> frames;
    LineReader in{std::istringstream(text)};
    std::string line;
    while (frames.size() < max_frames) {
        // Frame header: the count (blank lines between frames are skipped).
        bool have = false;
        while (in.next(line)) {
            if (line.find_first_not_of(" \t") != std::string::npos) {
                have = true;
                break;
            }
        }
        if (!have) break;
        const long long count = frame_count(line, name, in.lineno);
        const int header_line = in.lineno;
        if (!in.next(line))
            throw InputError(located(name, header_line + 1, "", "truncated file: missing the comment line"));
        const int comment_line = in.lineno;
        const auto kv = parse_comment(line, name, comment_line);
        double L = 0, S = 0;
        read_cell(kv, name, comment_line, L, S);
        ShapeKind kind = ShapeKind::staple;
        DragModel file_drag = DragModel::thin_rod;
        State s;
        s.shape = read_frame_shape(kv, name, comment_line, kind, file_drag);
        s.L = L;
        s.time = 0.0;
        if (auto it = kv.find("Time"); it != kv.end()) s.time = parse_double(it->second, name, comment_line, "Time");
        if (auto it = kv.find("Strain"); it != kv.end())
            s.strain = parse_double(it->second, name, comment_line, "Strain");
        else
            s.strain = S / L;

        const Columns cols = column_layout(kv, name, comment_line);
        if (s.shape.sized() && cols.diameter < 0)
            throw InputError(located(name, comment_line, "Properties",
                                     "Shape=" + to_string(kind) + " with Diameters needs a diameter:R:1 column"));
        // Grown line by line: a count larger than the file holds fails at its end
        // without a large allocation first (each staple line is at least 8 bytes).
        const std::size_t most = text.size() / 8 + 1;
        s.position.reserve(std::min<std::size_t>(static_cast<std::size_t>(count), most));
        s.theta.reserve(std::min<std::size_t>(static_cast<std::size_t>(count), most));
        std::vector<double> omega;
        for (long long i = 0; i < count; ++i) {
            if (!in.next(line))
                throw InputError(located(
                    name, in.lineno + 1, "",
                    "truncated file: expected " + std::to_string(count) + " staples, found " + std::to_string(i)));
            const auto words = split_ws(line);
            if (static_cast<int>(words.size()) < cols.count)
                throw InputError(located(
                    name, in.lineno, "",
                    "expected " + std::to_string(cols.count) + " columns, found " + std::to_string(words.size())));
            read_staple(words, cols, S, name, in.lineno, s, extras ? &omega : nullptr);
        }
        if (extras) extras->push_back(ExtraColumns{std::move(omega), {}});
        convert_drag(s, drag.value_or(file_drag));
        frames.push_back(std::move(s));
    }
    if (frames.empty()) throw InputError(located(name, in.lineno, "", "no frame found"));
    return frames;
}

void convert_drag(State& state, DragModel drag) {
    if (state.shape.drag != drag && state.shape.kind != ShapeKind::staple) {
        // Any body: keep the rods in place. A body point p (input frame) sits at
        // r + R(theta - delta)(p - centre); the new centre and delta give r' and theta'.
        const StapleShape next = with_drag(state.shape, drag);
        for (int i = 0; i < state.size(); ++i) {
            const double turn = state.theta[i] - state.shape.delta;
            state.position[i] += rotation(turn) * (next.centre - state.shape.centre);
            state.theta[i] = turn + next.delta;
        }
        state.shape = next;
    }
    if (state.shape.drag != drag) {
        // Keep the rods in place: the spine axis sits at R(theta) (0, c) from r_i.
        const double dc = state.shape.offset - StapleShape::make(state.shape.A, drag).offset;
        state.shape = StapleShape::make(state.shape.A, drag);
        for (int i = 0; i < state.size(); ++i) state.position[i] += rotation(state.theta[i]) * Eigen::Vector2d(0.0, dc);
    }
    state.wrap_positions();
}

State read_state(const std::filesystem::path& path, std::optional<DragModel> drag) {
    return parse_frames(read_file(path), path.string(), drag, 1).front();
}

std::vector<State> read_trajectory(const std::filesystem::path& path, std::optional<DragModel> drag) {
    return parse_frames(read_file(path), path.string(), drag, static_cast<std::size_t>(-1));
}

std::vector<State> read_trajectory(const std::filesystem::path& path, std::vector<ExtraColumns>& extras) {
    extras.clear();
    return parse_frames(read_file(path), path.string(), std::nullopt, static_cast<std::size_t>(-1), &extras);
}

long long file_bytes(const std::filesystem::path& path) {
    std::error_code ec;
    const auto n = std::filesystem::file_size(path, ec);
    return ec ? 0 : static_cast<long long>(n);
}

void truncate_file(const std::filesystem::path& path, long long bytes) {
    std::error_code e;
    const auto size = std::filesystem::file_size(path, e);
    if (e || static_cast<long long>(size) < bytes)
        throw InputError(located(path.string(), 0, "", "shorter than the checkpoint says: cannot resume"));
    std::filesystem::resize_file(path, static_cast<std::uintmax_t>(bytes));
}

void append_file(const std::filesystem::path& path, const std::string& text) {
    std::FILE* f = std::fopen(path.c_str(), "ab");
    if (!f) throw InputError(located(path.string(), 0, "", "cannot append"));
    std::fwrite(text.data(), 1, text.size(), f);  // one whole row per write
    std::fclose(f);
}

}  // namespace staples
