#include "checkpoint.hpp"

#include "shape.hpp"

#include "error.hpp"

#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace staples {

std::uint64_t fnv1a64(const std::string& bytes) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 0x100000001b3ull;
    }
    return h;
}

std::string hex64(std::uint64_t value) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(value));
    return buf;
}

namespace ckpt {
namespace {

[[noreturn]] void bad(const std::string& msg) { throw InputError("checkpoint: " + msg); }

// Largest element count a reader accepts; elements are read one by one, so a count
// larger than the input only fails at the end of the input, without a large allocation.
constexpr long long max_count = 1LL << 40;

}  // namespace

void put(std::ostream& out, double x) {
    char buf[48];
    if (std::isnan(x))
        std::snprintf(buf, sizeof buf, "nan");
    else
        std::snprintf(buf, sizeof buf, "%a", x);
    out << ' ' << buf;
}

void put(std::ostream& out, long long x) { out << ' ' << x; }

void put(std::ostream& out, const std::string& w) {
    if (w.empty() || w.find_first_of(" \t\r\n\v\f") != std::string::npos) bad("cannot store the word '" + w + "'");
    out << ' ' << w;
}

void put(std::ostream& out, const std::vector<double>& v) {
    put(out, static_cast<long long>(v.size()));
    for (double x : v) put(out, x);
}

void put(std::ostream& out, const std::vector<long>& v) {
    put(out, static_cast<long long>(v.size()));
    for (long x : v) put(out, static_cast<long long>(x));
}

void put(std::ostream& out, const std::vector<std::vector<double>>& v) {
    put(out, static_cast<long long>(v.size()));
    for (const auto& row : v) put(out, row);
    out << '\n';
}

std::string word(std::istream& in) {
    std::string w;
    if (!(in >> w)) bad("truncated");
    if (w.size() > 4096) bad("token too long");
    return w;
}

void expect(std::istream& in, const std::string& w) {
    const std::string got = word(in);
    if (got != w) bad("expected '" + w + "', found '" + got.substr(0, 64) + "'");
}

double real(std::istream& in) {
    const std::string w = word(in);
    if (w == "nan") return std::nan("");
    if (w == "inf") return HUGE_VAL;
    if (w == "-inf") return -HUGE_VAL;
    std::size_t i = 0;
    const bool negative = !w.empty() && w[0] == '-';
    if (negative) i = 1;
    if (w.compare(i, 2, "0x") != 0) bad("not a hexfloat: '" + w.substr(0, 64) + "'");
    i += 2;
    double x = 0.0;
    const char* b = w.data() + i;
    const char* e = w.data() + w.size();
    auto [ptr, ec] = std::from_chars(b, e, x, std::chars_format::hex);
    if (ec != std::errc() || ptr != e || b == e || *b == '-' || *b == '+')
        bad("not a hexfloat: '" + w.substr(0, 64) + "'");
    return negative ? -x : x;
}

long long integer(std::istream& in, long long lo, long long hi) {
    const std::string w = word(in);
    long long x = 0;
    auto [ptr, ec] = std::from_chars(w.data(), w.data() + w.size(), x);
    if (ec != std::errc() || ptr != w.data() + w.size()) bad("not an integer: '" + w.substr(0, 64) + "'");
    if (x < lo || x > hi) bad("integer out of range: " + w);
    return x;
}

void get(std::istream& in, double& x) { x = real(in); }
void get(std::istream& in, long& x) { x = static_cast<long>(integer(in, LONG_MIN, LONG_MAX)); }
void get(std::istream& in, int& x) { x = static_cast<int>(integer(in, INT_MIN, INT_MAX)); }
void get(std::istream& in, bool& x) { x = integer(in, 0, 1) != 0; }

void get(std::istream& in, std::vector<double>& v) {
    const long long n = integer(in, 0, max_count);
    v.clear();
    for (long long k = 0; k < n; ++k) v.push_back(real(in));
}

void get(std::istream& in, std::vector<long>& v) {
    const long long n = integer(in, 0, max_count);
    v.clear();
    for (long long k = 0; k < n; ++k) v.push_back(static_cast<long>(integer(in, LONG_MIN, LONG_MAX)));
}

void get(std::istream& in, std::vector<std::vector<double>>& v) {
    const long long n = integer(in, 0, max_count);
    v.clear();
    for (long long k = 0; k < n; ++k) {
        v.emplace_back();
        get(in, v.back());
    }
}

}  // namespace ckpt

namespace {

void put_configuration(std::ostream& out, const std::vector<Eigen::Vector2d>& position,
                       const std::vector<double>& theta) {
    for (std::size_t i = 0; i < position.size(); ++i) {
        ckpt::put(out, position[i].x());
        ckpt::put(out, position[i].y());
        ckpt::put(out, theta[i]);
        out << '\n';
    }
}

void get_configuration(std::istream& in, long long n, std::vector<Eigen::Vector2d>& position,
                       std::vector<double>& theta) {
    position.clear();
    theta.clear();
    for (long long i = 0; i < n; ++i) {
        const double x = ckpt::real(in), y = ckpt::real(in), t = ckpt::real(in);
        if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(t))
            throw InputError("checkpoint: non-finite coordinate");
        position.emplace_back(x, y);
        theta.push_back(t);
    }
}

// Tokens up to (not including) the word `end`, as one string.
std::string tokens_until(std::istream& in, const std::string& end) {
    std::string out;
    for (;;) {
        const std::string w = ckpt::word(in);
        if (w == end) return out;
        out += w;
        out += ' ';
    }
}

}  // namespace

std::string format_checkpoint(const Checkpoint& c) {
    using ckpt::put;
    std::ostringstream out;
    out << "staples-checkpoint 4\n";
    out << "version";
    put(out, c.version.empty() ? std::string("unknown") : c.version);
    out << "\nscene_hash";
    put(out, c.scene_hash);
    out << "\ncomplete";
    put(out, c.complete);
    out << "\nstage";
    put(out, c.stage);
    put(out, c.step);
    out << "\nflow";
    put(out, c.flow_t0);
    put(out, c.flow_L0);
    put(out, c.flow_strain0);
    out << "\ndurations";
    put(out, c.durations);
    out << "\nsteps";
    put(out, c.steps);
    out << " evaluations";
    put(out, c.evaluations);
    out << "\nintegrator";
    put(out, c.method);
    put(out, c.integrator);
    out << "\nshape";
    put(out, c.state.shape.A);
    put(out, to_string(c.state.shape.drag));
    if (c.state.shape.kind != ShapeKind::staple) {
        // Other shapes (a staple's checkpoint stays as it was): the shape in one word,
        // and the particles' sizes where it has them.
        out << "\nbody";
        put(out, shape_word(c.state.shape));
        if (!c.state.shape.particle_D.empty()) {
            out << "\nsizes";
            put(out, c.state.shape.particle_D);
        }
    }
    out << "\nstate";
    put(out, static_cast<long long>(c.state.size()));
    put(out, c.state.L);
    put(out, c.state.strain);
    put(out, c.state.time);
    out << '\n';
    put_configuration(out, c.state.position, c.state.theta);
    out << "list";
    put(out, c.list_built);
    put(out, c.list_rebuilds);
    put(out, c.list_L);
    put(out, c.list_strain);
    put(out, static_cast<long long>(c.list_position.size()));
    out << '\n';
    put_configuration(out, c.list_position, c.list_theta);
    out << "writers";
    put(out, static_cast<long long>(c.writers.size()));
    out << '\n';
    for (const auto& [name, tokens] : c.writers) {
        out << "writer";
        put(out, name);
        out << '\n' << tokens << "\nend-writer\n";
    }
    out << "end\n";
    std::string text = out.str();
    text += "checksum " + hex64(fnv1a64(text)) + "\n";
    return text;
}

std::string checkpoint_damage(const std::string& text) {
    if (text.compare(0, 20, "staples-checkpoint 3") != 0 && text.compare(0, 20, "staples-checkpoint 4") != 0)
        return "";  // formats 1 and 2 carry no checksum
    const auto at = text.rfind("\nchecksum ");
    if (at == std::string::npos) return "damaged: no checksum line (the file is truncated)";
    std::string stored = text.substr(at + 10);
    while (!stored.empty() && (stored.back() == '\n' || stored.back() == '\r')) stored.pop_back();
    if (stored != hex64(fnv1a64(text.substr(0, at + 1))))
        return "damaged: its checksum does not match its contents (the file was truncated or altered)";
    return "";
}

namespace {

// From the format line through the integrator: where the run stands.
void get_progress(std::istream& in, Checkpoint& c) {
    using namespace ckpt;
    expect(in, "staples-checkpoint");
    const long long format = integer(in, 0, 1000);
    if (format < 1 || format > 4) throw InputError("checkpoint: unknown format version");
    c.format = format;
    expect(in, "version");
    c.version = word(in);
    expect(in, "scene_hash");
    c.scene_hash = word(in);
    expect(in, "complete");
    get(in, c.complete);
    expect(in, "stage");
    c.stage = integer(in, 0, 1LL << 31);
    c.step = integer(in, 0, 1LL << 62);
    expect(in, "flow");
    c.flow_t0 = real(in);
    c.flow_L0 = real(in);
    c.flow_strain0 = real(in);
    expect(in, "durations");
    get(in, c.durations);
    expect(in, "steps");
    c.steps = integer(in, 0, 1LL << 62);
    if (format >= 2) {
        expect(in, "evaluations");
        c.evaluations = integer(in, 0, 1LL << 62);
    }
    if (format < 4) {  // their cadences, measurement and files lines
        expect(in, "cadences");
        for (int k = 0; k < 4; ++k) (void)word(in);
        expect(in, "measurement");
        for (int k = 0; k < 2; ++k) (void)word(in);
        expect(in, "files");
        for (int k = 0; k < 2; ++k) (void)word(in);
    }
    expect(in, "integrator");
    c.method = word(in);
    get(in, c.integrator);
}

// The shape line, then body and sizes where it has them; returns the word after them.
std::string get_shape(std::istream& in, Checkpoint& c) {
    using namespace ckpt;
    expect(in, "shape");
    const double A = real(in);
    DragModel drag;
    if (!parse_drag_model(word(in), drag)) throw InputError("checkpoint: unknown drag model");
    if (!(A >= 0) || !std::isfinite(A) || A > 1e6) throw InputError("checkpoint: bad staple shape");
    std::string next = word(in);
    if (next != "body" && !(A > 0)) throw InputError("checkpoint: bad staple shape");
    if (A > 0) c.state.shape = StapleShape::make(A, drag);
    if (next == "body") {
        if (!parse_shape_word(word(in), drag, A, c.state.shape)) throw InputError("checkpoint: bad shape");
        next = word(in);
        if (next == "sizes") {
            get(in, c.state.shape.particle_D);
            for (double d : c.state.shape.particle_D)
                if (!(d > 0) || !std::isfinite(d)) throw InputError("checkpoint: bad particle size");
            next = word(in);
        }
    }
    return next;
}

// The state (after its word) and the neighbour list's configuration.
void get_state_and_list(std::istream& in, Checkpoint& c) {
    using namespace ckpt;
    const long long n = integer(in, 1, 100000000);
    c.state.L = real(in);
    c.state.strain = real(in);
    c.state.time = real(in);
    if (!(c.state.L > 0) || !std::isfinite(c.state.L) || !std::isfinite(c.state.strain) || !std::isfinite(c.state.time))
        throw InputError("checkpoint: bad box or clock");
    get_configuration(in, n, c.state.position, c.state.theta);
    if (!c.state.shape.particle_D.empty() && c.state.shape.particle_D.size() != static_cast<std::size_t>(n))
        throw InputError("checkpoint: the sizes do not match the number of particles");
    expect(in, "list");
    get(in, c.list_built);
    c.list_rebuilds = integer(in, 0, 1LL << 62);
    c.list_L = real(in);
    c.list_strain = real(in);
    const long long m = integer(in, 0, 100000000);
    if (c.list_built && (m != n || !(c.list_L > 0) || !std::isfinite(c.list_L) || !std::isfinite(c.list_strain)))
        throw InputError("checkpoint: bad neighbour-list configuration");
    get_configuration(in, m, c.list_position, c.list_theta);
}

// The writers' states (format 4); an older format's sampler and sinks, skipped.
void get_writers(std::istream& in, Checkpoint& c) {
    using namespace ckpt;
    if (c.format < 4) {
        expect(in, "sampler");
        (void)word(in);
        (void)tokens_until(in, "end-sampler");
        expect(in, "sinks");
        const long long sinks = integer(in, 0, 1000);
        for (long long k = 0; k < sinks; ++k) {
            expect(in, "sink");
            (void)tokens_until(in, "end-sink");
        }
    } else {
        expect(in, "writers");
        const long long writers = integer(in, 0, 1000);
        for (long long k = 0; k < writers; ++k) {
            expect(in, "writer");
            std::string name = word(in);
            c.writers.emplace_back(std::move(name), tokens_until(in, "end-writer"));
        }
    }
}

}  // namespace

Checkpoint parse_checkpoint(const std::string& text, const std::string& name) {
    using ckpt::expect;
    if (const std::string damage = checkpoint_damage(text); !damage.empty())
        throw InputError(located(name, 0, "", damage));
    std::istringstream in(text);
    Checkpoint c;
    try {
        get_progress(in, c);
        const std::string next = get_shape(in, c);
        if (next != "state") throw InputError("checkpoint: expected 'state', found '" + next.substr(0, 64) + "'");
        get_state_and_list(in, c);
        get_writers(in, c);
        expect(in, "end");
    } catch (const InputError& e) {
        throw InputError(located(name, 0, "", e.what()));
    }
    return c;
}

CheckpointInfo read_checkpoint_info(const std::string& text, const std::string& name) {
    const Checkpoint c = parse_checkpoint(text, name);
    return CheckpointInfo{c.version, c.scene_hash, c.complete};
}

}  // namespace staples
