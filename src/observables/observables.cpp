// The [observables] table of a scene turned into a Sampler that measures the paper's
// quantities at its own cadence and writes one CSV per observable (with block-averaged
// error bars), samples.csv (the per-sample scalar series) and observables.json (the
// scalar means, for sweeps) at the end of the run.
//
// [observables] keys (all optional except one of every / every_strain):
//   select        = ["p_theta", "order", "g_m", "c_y", "omega", "c_omega", "fabric", "stress"]
//                   (default: all of them)
//   every         = time between samples (0: every step)
//   every_strain  = |strain| between samples (0: every step)
//   start_time, end_time      sampling window in time (default: whole run)
//   start_strain, end_strain  sampling window in |strain| (accumulated, unreduced)
//   during        = "shear" | "compress" | "relax" | "any" (default "any"): samples taken
//                   while another protocol runs are dropped
//   block         = samples per block for the error bars (default 0: 20 blocks)
//   theta_bins    = bins of P(theta) on [0, 2 pi) (default 72)
//   bin_width     = width of the correlation bins (default 2, i.e. 2D)
//   r_max         = largest separation of the correlations (default 0: L/2)
//   strip         = half-width in y of the pairs C_y(x) uses (default 1, i.e. D)
//   strain_window = width of the p(gamma) windows (default 5, the paper's)
//   min_pairs, min_pair_density = a correlation bin with fewer pairs (over all samples),
//                   or fewer than this fraction of the pairs uniformly placed centres
//                   would give, is flagged `sparse` and left out of xi (default 100, 0.1)
//   min_pair_distance = pairs of centres closer than this are left out of g_m, c_y and
//                   c_omega (default 0: none)

#include "observables.hpp"

#include "checkpoint.hpp"
#include "error.hpp"
#include "io.hpp"
#include "scene_keys.hpp"
#include "observables_angles.hpp"
#include "observables_blocks.hpp"
#include "observables_correlations.hpp"
#include "observables_fabric.hpp"
#include "observables_rotation.hpp"
#include "observables_stress.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>

namespace staples {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
const std::array<const char*, 8> observable_names = {"p_theta", "order",   "g_m",    "c_y",
                                                     "omega",   "c_omega", "fabric", "stress"};
constexpr std::array<int, 3> orders = {1, 2, 4};

struct Settings {
    std::set<std::string> select;
    double every = nan, every_strain = nan;
    double start_time = -std::numeric_limits<double>::infinity();
    double end_time = std::numeric_limits<double>::infinity();
    double start_strain = 0.0;
    double end_strain = std::numeric_limits<double>::infinity();
    std::string during = "any";
    long block = 0;
    int theta_bins = 72;
    double bin_width = 2.0;
    double r_max = 0.0;
    double strip = 1.0;
    double strain_window = 5.0;
    long min_pairs = 100;
    double min_pair_density = 0.1;
    double min_pair_distance = 0.0;
};

// The scene keeps a copy of the [observables] table, and a copied toml++ node forgets
// where it was written; so the line of a bad key is looked up again in the scene file
// (the key's line, the array element's for a bad element, else the table's).
int line_in_file(const std::string& file, const std::string& key, const toml::node* bad) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) return 0;
    try {
        const toml::table root = toml::parse_file(file);
        const toml::node* t = root.get("observables");
        if (!t || !t->as_table()) return 0;
        const toml::node* n = t->as_table()->get(key);
        if (!n) return static_cast<int>(t->source().begin.line);
        if (const toml::array* a = n->as_array(); a && bad && bad->is_value()) {
            for (const auto& e : *a)
                if (e.type() == bad->type() && e.is_string() && bad->is_string() &&
                    e.as_string()->get() == bad->as_string()->get())
                    return static_cast<int>(e.source().begin.line);
        }
        return static_cast<int>(n->source().begin.line);
    } catch (...) {
        return 0;
    }
}

// Reads and validates the table; every error names file, line and key.
Settings read_settings(const toml::table& table, const Scene& scene) {
    Settings s;
    auto fail = [&](const toml::node* node, const std::string& key, const std::string& msg) {
        const std::string full = "observables." + key;
        const std::string origin = scene.origin(full);
        const bool from_set = origin != scene.file;
        int line = from_set ? 0 : static_cast<int>((node ? node->source() : table.source()).begin.line);
        if (!from_set && line == 0) line = line_in_file(scene.file, key, node);
        throw InputError(located(origin, line, full, msg));
    };
    auto number = [&](const char* key) -> std::optional<double> {
        const toml::node* n = table.get(key);
        if (!n) return std::nullopt;
        double x = 0.0;  // fail() throws
        if (auto i = n->as_integer())
            x = static_cast<double>(i->get());
        else if (auto f = n->as_floating_point())
            x = f->get();
        else
            fail(n, key, "expected a number");
        if (!std::isfinite(x)) fail(n, key, "must be finite");
        return x;
    };
    auto positive = [&](const char* key, bool allow_zero) -> std::optional<double> {
        auto x = number(key);
        if (x && (allow_zero ? *x < 0 : *x <= 0))
            fail(table.get(key), key, allow_zero ? "must be >= 0" : "must be > 0");
        return x;
    };
    auto integer = [&](const char* key, long long lo, long long hi) -> std::optional<long long> {
        const toml::node* n = table.get(key);
        if (!n) return std::nullopt;
        auto i = n->as_integer();
        if (!i) fail(n, key, "expected an integer");
        if (i->get() < lo || i->get() > hi)
            fail(n, key, "must be between " + std::to_string(lo) + " and " + std::to_string(hi));
        return i->get();
    };

    const std::vector<std::string> known = section_keys("observables");  // scene_keys.hpp
    for (auto&& [k, v] : table)
        if (std::find(known.begin(), known.end(), std::string(k.str())) == known.end())
            fail(&v, std::string(k.str()), "unknown key" + did_you_mean(std::string(k.str()), known));

    if (const toml::node* n = table.get("select")) {
        const toml::array* a = n->as_array();
        if (!a) fail(n, "select", "expected an array of observable names");
        for (const auto& e : *a) {
            auto name = e.as_string();
            if (!name) fail(&e, "select", "expected observable names as strings");
            bool ok = false;
            for (const char* o : observable_names) ok = ok || name->get() == o;
            if (!ok) {
                std::string list;
                for (const char* o : observable_names) list += (list.empty() ? "" : ", ") + std::string(o);
                fail(&e, "select", "unknown observable '" + name->get() + "' (known: " + list + ")");
            }
            s.select.insert(name->get());
        }
    } else {
        for (const char* o : observable_names) s.select.insert(o);
    }
    // Disks have no orientation: the angle observables would be about an arbitrary
    // label. Asked for by name, that is an error; by default they are left out.
    if (scene.shape == ShapeKind::disk) {
        for (const char* o : {"p_theta", "order", "g_m", "omega", "c_omega"}) {
            if (!s.select.count(o)) continue;
            if (const toml::node* n = table.get("select")) {
                for (const auto& e : *n->as_array())
                    if (e.as_string() && e.as_string()->get() == o)
                        fail(&e, "select",
                             "'" + std::string(o) + "' needs particles with an orientation; disks have none");
            }
            s.select.erase(o);
        }
    }

    if (auto x = positive("every", true)) s.every = *x;
    if (auto x = positive("every_strain", true)) s.every_strain = *x;
    if (table.get("every") && table.get("every_strain"))
        fail(table.get("every_strain"), "every_strain", "give either every or every_strain, not both");
    if (!table.get("every") && !table.get("every_strain"))
        fail(nullptr, "every", "missing: give every (time) or every_strain (strain) between samples");
    if (auto x = number("start_time")) s.start_time = *x;
    if (auto x = number("end_time")) s.end_time = *x;
    if (s.end_time <= s.start_time) fail(table.get("end_time"), "end_time", "must be greater than start_time");
    if (auto x = positive("start_strain", true)) s.start_strain = *x;
    if (auto x = positive("end_strain", false)) s.end_strain = *x;
    if (s.end_strain <= s.start_strain)
        fail(table.get("end_strain"), "end_strain", "must be greater than start_strain");
    if (const toml::node* n = table.get("during")) {
        auto d = n->as_string();
        if (!d) fail(n, "during", "expected a string");
        const std::string v = d->get();
        if (v != "shear" && v != "compress" && v != "relax" && v != "any")
            fail(n, "during", "must be \"shear\", \"compress\", \"relax\" or \"any\"");
        s.during = v;
    }
    if (auto b = integer("block", 0, 1LL << 40)) s.block = static_cast<long>(*b);
    if (auto b = integer("theta_bins", 1, 100000)) s.theta_bins = static_cast<int>(*b);
    if (auto x = positive("bin_width", false)) s.bin_width = *x;
    if (auto x = positive("r_max", true)) s.r_max = *x;
    if (auto x = positive("strip", false)) s.strip = *x;
    if (auto x = positive("strain_window", false)) s.strain_window = *x;
    if (auto b = integer("min_pairs", 0, 1LL << 40)) s.min_pairs = static_cast<long>(*b);
    if (auto x = positive("min_pair_density", true)) s.min_pair_density = *x;
    if (auto x = positive("min_pair_distance", true)) s.min_pair_distance = *x;
    return s;
}

std::string fmt(double x) {
    if (!std::isfinite(x)) return "nan";
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.10g", x);
    return buf;
}

double json_number(double x) { return std::isfinite(x) ? x : nan; }

// A binned curve as a streaming block series: component 0 the i = j term, component
// 1 + k bin k; the pairs per bin summed. Pooled sums over every pair of every sample
// (since `pooled_samples` began; fewer than the series' samples after resuming a
// checkpoint written before they existed) give the Cauchy-Schwarz-bounded normalisation,
// and the sum over samples of N(N-1)/(2 L^2) the pairs uniform centres would give.
struct Curve {
    explicit Curve(long block = 0) : series(block) {}
    BlockSeries series;
    std::vector<long> pairs;
    double width = 2.0;
    std::vector<double> pooled_sum, pooled_square;
    std::vector<std::vector<double>> pooled_linear;  // [feature][bin]
    std::vector<long> pooled_pairs;
    long pooled_samples = 0;
    double uniform_density = 0.0;  // sum over samples of N(N-1)/(2 L^2)
    long density_samples = 0;

    void add(const PairBins& b, int n, double L) {
        std::vector<double> x{b.self_mean()};
        const std::vector<double> m = b.means();
        x.insert(x.end(), m.begin(), m.end());
        series.add(x);
        if (pairs.size() < b.count.size()) pairs.resize(b.count.size(), 0);
        for (std::size_t k = 0; k < b.count.size(); ++k) pairs[k] += b.count[k];
        width = b.width;
        const std::size_t nb = b.count.size();
        if (pooled_sum.size() < nb) {
            pooled_sum.resize(nb, 0.0);
            pooled_square.resize(nb, 0.0);
            pooled_pairs.resize(nb, 0);
        }
        if (pooled_linear.size() < b.linear.size()) pooled_linear.resize(b.linear.size());
        for (auto& l : pooled_linear)
            if (l.size() < nb) l.resize(nb, 0.0);
        for (std::size_t k = 0; k < nb; ++k) {
            pooled_sum[k] += b.sum[k];
            pooled_square[k] += b.square[k];
            pooled_pairs[k] += b.count[k];
            for (std::size_t f = 0; f < b.linear.size(); ++f) pooled_linear[f][k] += b.linear[f][k];
        }
        ++pooled_samples;
        uniform_density += 0.5 * n * (n - 1.0) / (L * L);
        ++density_samples;
    }
    std::size_t bins() const { return series.components() > 0 ? series.components() - 1 : 0; }
    long pairs_in(std::size_t k) const { return k < pairs.size() ? pairs[k] : 0; }
    // Pairs per bin over the pairs uniformly placed centres give (NaN without samples);
    // samples the density sum lacks (an older checkpoint's) count at its mean.
    double pair_density(std::size_t k, PairGeometry g, double strip, double min_distance) const {
        const long samples = series.samples();
        if (density_samples == 0 || samples == 0) return std::numeric_limits<double>::quiet_NaN();
        const double expected = uniform_density * static_cast<double>(samples) / static_cast<double>(density_samples) *
                                bin_area(g, static_cast<int>(k), width, strip, min_distance);
        return expected > 0 ? static_cast<double>(pairs_in(k)) / expected : std::numeric_limits<double>::quiet_NaN();
    }
    // sum over pooled pairs of the products centred on `mean` (one per feature) over the
    // same pairs' (f_i - mean)^2 + (f_j - mean)^2 halves: in [-1, 1] bin by bin.
    double pair_normalised(std::size_t k, const std::vector<double>& mean) const {
        if (k >= pooled_pairs.size() || pooled_pairs[k] == 0) return std::numeric_limits<double>::quiet_NaN();
        double num = pooled_sum[k], den = pooled_square[k];
        const double n = static_cast<double>(pooled_pairs[k]);
        for (std::size_t f = 0; f < mean.size() && f < pooled_linear.size(); ++f) {
            const double c = -2 * mean[f] * pooled_linear[f][k] + n * mean[f] * mean[f];
            num += c;
            den += c;
        }
        return den > 0 ? num / den : std::numeric_limits<double>::quiet_NaN();
    }
    void save(std::ostream& out) const {
        series.save(out);
        ckpt::put(out, pairs);
        ckpt::put(out, width);
    }
    void load(std::istream& in) {
        series.load(in);
        ckpt::get(in, pairs);
        ckpt::get(in, width);
    }
    // Written after every older part of the observables' record, so that a record without
    // it (a checkpoint of an older staples) still loads: the pooled sums then start empty.
    void save_pooled(std::ostream& out) const {
        ckpt::put(out, pooled_sum);
        ckpt::put(out, pooled_square);
        ckpt::put(out, pooled_linear);
        ckpt::put(out, pooled_pairs);
        ckpt::put(out, pooled_samples);
        ckpt::put(out, uniform_density);
        ckpt::put(out, density_samples);
        out << '\n';
    }
    void load_pooled(std::istream& in) {
        ckpt::get(in, pooled_sum);
        ckpt::get(in, pooled_square);
        ckpt::get(in, pooled_linear);
        ckpt::get(in, pooled_pairs);
        ckpt::get(in, pooled_samples);
        ckpt::get(in, uniform_density);
        ckpt::get(in, density_samples);
        if (pooled_square.size() != pooled_sum.size() || pooled_pairs.size() != pooled_sum.size())
            throw InputError("checkpoint: observables: pooled pair sums of different lengths");
        for (const auto& l : pooled_linear)
            if (l.size() != pooled_sum.size())
                throw InputError("checkpoint: observables: pooled pair sums of different lengths");
    }
};

// Components of the scalar series.
// w_dtheta, w_dt: the increments of the mean unwrapped angle and of time since the
// previous sample (none at the first); w_stress: -<tau>/I from the antisymmetric stress.
// A run resumed from a checkpoint of the layout before them has them from then on only.
enum Rot { w_mean, w_abs, w_sq, f_mean, w_elastic, w_dtheta, w_dt, w_stress, rot_count };
enum Str { s_pxx, s_pxy, s_pyx, s_pyy, s_p, s_sigma, s_z, s_energy, str_count };
constexpr std::size_t fabric_stride = 5;  // per tensor: xx, xy, yy, trace, dlambda; then z
// Then R-hat's split (observables_fabric.hpp): the real and imaginary parts of D, the
// shape part, the rest and <b>, each sample (added after z, so a checkpoint of the layout
// before them loads; they then count from the resume on).
constexpr std::size_t split_offset = 2 * fabric_stride + 1;

// The p(gamma) window being filled: its samples' sums (for the means) and Welford sums
// of squares (for the errors) of p, sigma, z. A window's row goes to stress_windows.csv
// when the strain leaves it, so nothing grows with the run's length.
struct StrainWindowSums {
    bool open = false;
    long long index = 0;
    long count = 0;
    std::array<double, 3> sum{}, mean{}, m2{};
    void add(const std::array<double, 3>& x) {
        ++count;
        for (std::size_t k = 0; k < 3; ++k) {
            sum[k] += x[k];
            const double d = x[k] - mean[k];
            mean[k] += d / static_cast<double>(count);
            m2[k] += d * (x[k] - mean[k]);
        }
    }
};

// The [observables] table as a writer: streaming accumulators (BlockSeries) whose
// memory and checkpoint size do not grow with the number of samples; samples.csv and
// stress_windows.csv are appended to as the run goes (truncated back on resume).
class PaperObservables final : public Writer {
public:
    PaperObservables(Settings settings, const Scene& scene, OutputSet* outputs)
        : Writer(make_trigger(settings)),
          s_(std::move(settings)),
          out_dir_(scene.out_dir),
          own_outputs_(outputs ? nullptr : std::make_unique<OutputSet>()),
          outputs_(outputs ? *outputs : *own_outputs_),
          basic_(s_.block),
          order_(s_.block),
          p_theta_(s_.block),
          g_{Curve(s_.block), Curve(s_.block)},
          c_y_(s_.block),
          c_w_(s_.block),
          rot_(s_.block),
          fabric_(s_.block),
          stress_(s_.block) {}

    std::string name() const override { return "observables"; }
    Needs needs() const override { return Needs{true, false}; }

    void begin(bool resumed) override {
        if (resumed) return;  // the files hold what was written so far (load truncates them)
        write_file_atomic(outputs_, out_dir_ / "samples.csv", samples_header(), true);
        if (on("stress"))
            write_file_atomic(outputs_, out_dir_ / "stress_windows.csv",
                              "strain_lo,strain_hi,strain,samples,p,p_err,sigma,sigma_err,z,z_err,mu\n", true);
    }

    void write(const Instant& in) override {
        const std::string protocol = in.shear_rate != 0 ? "shear" : (in.compression_rate != 0 ? "compress" : "relax");
        if (s_.during != "any" && s_.during != protocol) return;
        const State& st = in.state;
        const ContactReport& report = *in.report;
        const int n = st.size();
        if (n == 0) return;
        shape_ = st.shape;
        has_shape_ = true;
        const Box box = st.box();
        const double r_max = s_.r_max > 0 ? std::min(s_.r_max, 0.5 * st.L) : 0.5 * st.L;
        ++samples_;
        const double phi = st.packing_fraction();
        basic_.add({phi, std::abs(in.shear_rate)});
        std::string row = fmt(st.time) + "," + fmt(st.strain) + "," + fmt(phi) + "," + fmt(in.shear_rate);

        // Orientation moments feed both "order" and the S_m^2 of G~_m.
        std::vector<double> moments;
        for (int m : orders) {
            const auto mom = orientation_moment(st.theta, m);
            moments.push_back(mom.real());
            moments.push_back(mom.imag());
        }
        order_.add(moments);
        if (on("order") || on("g_m")) {
            for (std::size_t k = 0; k < orders.size(); ++k) {
                const auto o = order_parameter(std::complex<double>{moments[2 * k], moments[2 * k + 1]}, orders[k]);
                row += "," + fmt(o.S);
                if (k > 0) row += "," + fmt(o.angle * 180 / std::numbers::pi);
            }
        }
        if (on("p_theta")) p_theta_.add(angle_density(st.theta, s_.theta_bins));
        if (on("g_m")) {
            for (int k = 0; k < 2; ++k) {
                const int m = k == 0 ? 2 : 4;
                std::vector<std::vector<double>> f(2, std::vector<double>(n));
                for (int i = 0; i < n; ++i) {
                    f[0][i] = std::cos(m * st.theta[i]);
                    f[1][i] = std::sin(m * st.theta[i]);
                }
                g_[k].add(pair_products(st.position, box, f, PairGeometry::radial, s_.bin_width, r_max, s_.strip,
                                        s_.min_pair_distance),
                          n, st.L);
            }
        }
        if (on("c_y")) {
            // Non-affine velocity v_i = F_i (k_d A = 1); the affine flow has no y part.
            std::vector<std::vector<double>> f(1, std::vector<double>(n));
            for (int i = 0; i < n; ++i) f[0][i] = report.forces.force[i].y();
            c_y_.add(pair_products(st.position, box, f, PairGeometry::along_flow, s_.bin_width, r_max, s_.strip,
                                   s_.min_pair_distance),
                     n, st.L);
        }
        if (on("omega") || on("c_omega")) {
            const std::vector<double> w = angular_velocities(st, report.forces, in.shear_rate);
            const RotationSample r = rotation_sample(st, report.forces, w);
            const auto step = increments_.add(st.time, mean_angle(st));
            rot_.add({r.mean_rate, r.mean_abs_rate, r.mean_square, r.mean_f, r.mean_elastic, step ? step->dtheta : nan,
                      step ? step->dt : nan, elastic_rate_from_stress(st, report.stress)});
            row += "," + fmt(r.mean_rate) + "," + fmt(r.mean_f);
            if (on("c_omega"))
                c_w_.add(pair_products(st.position, box, {w}, PairGeometry::radial, s_.bin_width, r_max, s_.strip,
                                       s_.min_pair_distance),
                         n, st.L);
        }
        if (on("fabric")) {
            const FabricTensors t = fabric_tensors(report, n);
            const Eigen::Matrix2d* m[2] = {&t.unit, &t.literal};
            std::vector<double> x;
            for (int k = 0; k < 2; ++k) {
                const Eigen::Matrix2d& R = *m[k];
                x.insert(x.end(), {R(0, 0), R(0, 1), R(1, 1), R(0, 0) + R(1, 1), fabric_anisotropy(R).delta});
            }
            x.push_back(report.mean_contact_number());
            row += "," + fmt(x.back()) + "," + fmt(x[4]);
            const FabricSplit sp = fabric_split(report, st.theta);
            for (std::complex<double> c : {sp.total, sp.shape, sp.rest, sp.body})
                x.insert(x.end(), {c.real(), c.imag()});
            fabric_.add(x);
        }
        if (on("stress")) {
            const Eigen::Matrix2d& P = report.stress;
            const double p = report.pressure(), sigma = -P(0, 1), z = report.mean_contact_number();
            const double energy = report.energy / n;
            stress_.add({P(0, 0), P(0, 1), P(1, 0), P(1, 1), p, sigma, z, energy});
            row += "," + fmt(p) + "," + fmt(sigma) + "," + fmt(z) + "," + fmt(energy);
            add_to_window(st.strain, {p, sigma, z});
        }
        append_file(out_dir_ / "samples.csv", row + "\n");
    }

    void finish(const Instant&) override {
        close_window();
        const std::filesystem::path& dir = out_dir_;
        nlohmann::json j;
        j["warnings"] = nlohmann::json::array();  // one line per flagged curve (correlations)
        j["samples"] = samples_;
        j["block"] = basic_.block();
        nlohmann::json sel = nlohmann::json::array();
        for (const auto& o : s_.select) sel.push_back(o);
        j["select"] = sel;
        auto put = [&](const std::string& key, const BlockEstimate& e) {
            j[key] = json_number(e.mean);
            j[key + "_err"] = json_number(e.error);
        };
        const double rate = mean_abs_rate();
        j["shear_rate"] = json_number(rate);
        if (samples_ > 0) {
            BlockEstimate phi = basic_.estimate(0);
            phi.error = plain_error(0);
            put("phi", phi);
        }
        if (on("p_theta")) write_p_theta(dir);
        if (on("order") || on("g_m")) write_order(dir, j);
        if (on("g_m")) write_g(dir, j);
        if (on("c_y")) write_c_y(dir, j);
        if (on("omega")) write_omega(dir, j, rate);
        if (on("c_omega")) write_c_omega(dir, j, rate);
        if (on("fabric")) write_fabric(dir, j);
        if (on("stress")) write_stress(dir, j, rate);
        write_file_atomic(outputs_, dir / "observables.json", j.dump(2) + "\n", true);
    }

    long written() const override { return samples_; }

    // Checkpoints: the trigger's grid, the files' lengths, then every accumulator; a
    // member added to the class must be added here too.
    void save(std::ostream& out) const override {
        using ckpt::put;
        Writer::save(out);
        put(out, file_bytes("samples.csv"));
        put(out, on("stress") ? file_bytes("stress_windows.csv") : 0LL);
        put(out, has_shape_);
        put(out, shape_.A);
        put(out, shape_.drag == DragModel::area);
        put(out, samples_);
        out << '\n';
        for (const BlockSeries* b : {&basic_, &order_, &p_theta_, &rot_, &fabric_, &stress_}) {
            b->save(out);
            out << '\n';
        }
        for (const Curve* c : {&g_[0], &g_[1], &c_y_, &c_w_}) {
            c->save(out);
            out << '\n';
        }
        put(out, window_.open);
        put(out, window_.index);
        put(out, window_.count);
        for (const auto* a : {&window_.sum, &window_.mean, &window_.m2})
            for (double x : *a) put(out, x);
        // Tagged sections after the layout above (the record of staples up to the first
        // shear pass ends there): a checkpoint written before them ends here, and load()
        // reads it (the sections then start afresh).
        out << '\n';
        put(out, std::string("pooled-pairs"));
        for (const Curve* c : {&g_[0], &g_[1], &c_y_, &c_w_}) c->save_pooled(out);
        out << '\n';
        put(out, std::string("angle-increments"));
        put(out, increments_.has_previous);
        put(out, increments_.previous_time);
        put(out, increments_.previous_mean_angle);
    }

    void load(std::istream& in) override {
        using ckpt::get;
        Writer::load(in);
        const long long samples_bytes = ckpt::integer(in, 0, 1LL << 62);
        const long long windows_bytes = ckpt::integer(in, 0, 1LL << 62);
        get(in, has_shape_);
        const double A = ckpt::real(in);
        bool area = false;
        get(in, area);
        if (has_shape_) {
            if (!(A > 0) || !std::isfinite(A) || A > 1e6) throw InputError("checkpoint: observables: bad shape");
            shape_ = StapleShape::make(A, area ? DragModel::area : DragModel::thin_rod);
        }
        get(in, samples_);
        for (BlockSeries* b : {&basic_, &order_, &p_theta_, &rot_, &fabric_, &stress_}) b->load(in);
        for (Curve* c : {&g_[0], &g_[1], &c_y_, &c_w_}) c->load(in);
        get(in, window_.open);
        window_.index = ckpt::integer(in, -(1LL << 62), 1LL << 62);
        get(in, window_.count);
        for (auto* a : {&window_.sum, &window_.mean, &window_.m2})
            for (double& x : *a) x = ckpt::real(in);
        // A record without a section (an older staples' checkpoint): its sums start empty
        // here and cover the samples from now on (observables.json says how many).
        increments_ = AngleIncrements{};
        while ((in >> std::ws) && in.peek() != std::char_traits<char>::eof()) {
            const std::string tag = ckpt::word(in);
            if (tag == "pooled-pairs") {
                for (Curve* c : {&g_[0], &g_[1], &c_y_, &c_w_}) c->load_pooled(in);
            } else if (tag == "angle-increments") {
                get(in, increments_.has_previous);
                increments_.previous_time = ckpt::real(in);
                increments_.previous_mean_angle = ckpt::real(in);
            } else {
                throw InputError("checkpoint: observables: unknown section '" + tag + "'");
            }
        }
        truncate_file(out_dir_ / "samples.csv", samples_bytes);
        if (on("stress")) truncate_file(out_dir_ / "stress_windows.csv", windows_bytes);
    }

private:
    static Trigger make_trigger(const Settings& s) {
        const bool by_time = std::isfinite(s.every);
        const double every = by_time ? s.every : s.every_strain;
        Trigger grid = every > 0 ? Trigger::every(by_time ? Clock::time : Clock::abs_strain, every) : Trigger::always();
        // Not at the run's first instant: samples follow steps.
        return Trigger::all_of({Trigger::none_of(Trigger::at_start()),
                                Trigger::window(Clock::time, s.start_time, s.end_time),
                                Trigger::window(Clock::abs_strain, s.start_strain, s.end_strain), std::move(grid)});
    }
    bool on(const char* name) const { return s_.select.count(name) > 0; }
    double mean_abs_rate() const { return samples_ > 0 ? basic_.estimate(1).mean : nan; }
    static std::string row(std::initializer_list<double> v) {
        std::string r;
        for (double x : v) r += (r.empty() ? "" : ",") + fmt(x);
        return r + "\n";
    }
    // The standard error of independent samples is not kept (it would need every sample);
    // phi_err is the blocked error, as every other.
    double plain_error(std::size_t k) const { return basic_.estimate(k).error; }

    long long file_bytes(const char* name) const {
        std::error_code ec;
        const auto n = std::filesystem::file_size(out_dir_ / name, ec);
        return ec ? 0 : static_cast<long long>(n);
    }
    static void append_file(const std::filesystem::path& path, const std::string& text) {
        std::FILE* f = std::fopen(path.c_str(), "ab");
        if (!f) throw InputError(located(path.string(), 0, "", "cannot append"));
        std::fwrite(text.data(), 1, text.size(), f);
        std::fclose(f);
    }
    static void truncate_file(const std::filesystem::path& path, long long bytes) {
        std::error_code e;
        const auto size = std::filesystem::file_size(path, e);
        if (e || static_cast<long long>(size) < bytes)
            throw InputError(located(path.string(), 0, "", "shorter than the checkpoint says: cannot resume"));
        std::filesystem::resize_file(path, static_cast<std::uintmax_t>(bytes));
    }

    std::string samples_header() const {
        std::string text = "t,strain,phi,rate";
        if (on("order") || on("g_m")) text += ",S1,S2,theta2_deg,S4,theta4_deg";
        if (on("omega") || on("c_omega")) text += ",mean_rate,mean_f";
        if (on("fabric")) text += ",z_fabric,dlambda";
        if (on("stress")) text += ",p,sigma,z,energy";
        return text + "\n";
    }

    void add_to_window(double strain, const std::array<double, 3>& x) {
        const auto k = static_cast<long long>(std::floor(strain / s_.strain_window));
        if (window_.open && window_.index != k) close_window();
        if (!window_.open) {
            window_ = StrainWindowSums{};
            window_.open = true;
            window_.index = k;
        }
        window_.add(x);
    }
    void close_window() {
        if (!window_.open) return;
        const StrainWindowSums& w = window_;
        const double lo = static_cast<double>(w.index) * s_.strain_window, hi = lo + s_.strain_window;
        const double n = static_cast<double>(w.count);
        std::array<double, 3> mean{}, err{};
        for (std::size_t k = 0; k < 3; ++k) {
            mean[k] = w.sum[k] / n;
            err[k] = w.count > 1 ? std::sqrt(w.m2[k] / (n - 1) / n) : nan;
        }
        append_file(out_dir_ / "stress_windows.csv", row({lo, hi, 0.5 * (lo + hi), n, mean[0], err[0], mean[1], err[1],
                                                          mean[2], err[2], mean[1] / mean[0]}));
        window_ = StrainWindowSums{};
    }

    void write_p_theta(const std::filesystem::path& dir) const {
        const int bins = s_.theta_bins;
        const double width = 2 * std::numbers::pi / bins;
        std::vector<double> iso(bins, nan);
        if (has_shape_) iso = isolated_angle_density(shape_, bins);
        std::string text = "theta_lo,theta_hi,theta,P,P_err,P_isolated\n";
        for (int k = 0; k < bins; ++k) {
            const BlockEstimate e = p_theta_.estimate(static_cast<std::size_t>(k));
            text += row({k * width, (k + 1) * width, (k + 0.5) * width, e.mean, e.error, iso[k]});
        }
        write_file_atomic(outputs_, dir / "p_theta.csv", text, true);
    }

    // S_m, theta_m of the complex mean over all samples; errors from per-block values.
    struct OrderResult {
        double S = nan, S_err = nan, angle = nan, angle_err = nan, c = nan, s = nan;
    };
    OrderResult order_result(std::size_t k) const {
        OrderResult r;
        if (samples_ == 0) return r;
        const int m = orders[k];
        const BlockEstimate c = order_.estimate(2 * k), s = order_.estimate(2 * k + 1);
        const OrderParameter o = order_parameter(std::complex<double>{c.mean, s.mean}, m);
        r.S = o.S;
        r.angle = o.angle;
        r.c = c.mean;
        r.s = s.mean;
        const std::vector<double> bc = order_.block_means(2 * k), bs = order_.block_means(2 * k + 1);
        std::vector<double> S, A;
        const double period = 2 * std::numbers::pi / m;
        for (std::size_t b = 0; b < bc.size(); ++b) {
            const OrderParameter ob = order_parameter(std::complex<double>{bc[b], bs[b]}, m);
            S.push_back(ob.S);
            double a = ob.angle - o.angle;  // unwrap around the overall direction
            a -= period * std::round(a / period);
            A.push_back(o.angle + a);
        }
        r.S_err = plain_average(S).error;
        r.angle_err = plain_average(A).error;
        return r;
    }

    void write_order(const std::filesystem::path& dir, nlohmann::json& j) const {
        std::string text = "m,S,S_err,theta_deg,theta_err_deg,cos_mean,sin_mean\n";
        const double deg = 180 / std::numbers::pi;
        for (std::size_t k = 0; k < orders.size(); ++k) {
            const OrderResult r = order_result(k);
            text += row({static_cast<double>(orders[k]), r.S, r.S_err, r.angle * deg, r.angle_err * deg, r.c, r.s});
            const std::string m = std::to_string(orders[k]);
            j["S" + m] = json_number(r.S);
            j["S" + m + "_err"] = json_number(r.S_err);
            j["theta" + m + "_deg"] = json_number(r.angle * deg);
            j["theta" + m + "_deg_err"] = json_number(r.angle_err * deg);
        }
        write_file_atomic(outputs_, dir / "order.csv", text, true);
    }

    // What a curve's bins say about themselves (docs/physics.md, "Pair counts and bounds").
    struct BinFlags {
        std::vector<double> density;
        std::vector<bool> sparse;
        long sparse_bins = 0;
    };
    BinFlags bin_flags(const Curve& c, PairGeometry g) const {
        BinFlags f;
        for (std::size_t k = 0; k < c.bins(); ++k) {
            f.density.push_back(c.pair_density(k, g, s_.strip, s_.min_pair_distance));
            f.sparse.push_back(sparse_bin(c.pairs_in(k), f.density.back(), s_.min_pairs, s_.min_pair_density));
            f.sparse_bins += f.sparse.back();
        }
        return f;
    }
    // The flags' counts and one warning line per kind into observables.json.
    static void report_flags(nlohmann::json& j, const std::string& name, const std::string& axis,
                             const std::vector<double>& x, const BinFlags& f, const std::vector<bool>* out_of_range,
                             const std::string& normalised) {
        j[name + "_sparse_bins"] = f.sparse_bins;
        auto list = [&](const std::vector<bool>& which) {
            std::string xs;
            for (std::size_t k = 0; k < which.size() && k < x.size(); ++k)
                if (which[k]) xs += (xs.empty() ? "" : ", ") + fmt(x[k]);
            return xs;
        };
        if (f.sparse_bins > 0)
            j["warnings"].push_back(name + ": " + std::to_string(f.sparse_bins) + " sparse bin(s) (too few pairs) at " +
                                    axis + " = " + list(f.sparse));
        if (!out_of_range) return;
        long n = 0;
        for (bool b : *out_of_range) n += b;
        j[name + "_out_of_range_bins"] = n;
        if (n > 0)
            j["warnings"].push_back(name + ": " + normalised + " outside [-1, 1] in " + std::to_string(n) +
                                    " bin(s) at " + axis + " = " + list(*out_of_range));
    }

    // Rows: separation 0 (the i = j term), then the bin centres. Appended to the first
    // four columns: pair_density, sparse (0/1).
    std::string curve_text(const Curve& c, const std::string& name, double shift, double scale,
                           const BinFlags& f) const {
        std::string text = "r," + name + "," + name + "_err,pairs,pair_density,sparse\n";
        const BlockEstimate s0 = c.series.estimate(0);
        text +=
            row({0.0, (s0.mean - shift) * scale, s0.error * std::abs(scale), static_cast<double>(samples_), nan, 0.0});
        for (std::size_t k = 0; k < c.bins(); ++k) {
            const BlockEstimate e = c.series.estimate(k + 1);
            text += row({(k + 0.5) * c.width, (e.mean - shift) * scale, e.error * std::abs(scale),
                         static_cast<double>(c.pairs_in(k)), f.density[k], f.sparse[k] ? 1.0 : 0.0});
        }
        return text;
    }

    std::vector<double> bin_centres(const Curve& c) const {
        std::vector<double> x;
        for (std::size_t k = 0; k < c.bins(); ++k) x.push_back((k + 0.5) * c.width);
        return x;
    }

    void write_g(const std::filesystem::path& dir, nlohmann::json& j) const {
        for (int k = 0; k < 2; ++k) {
            const OrderResult r = order_result(k + 1);  // m = 2, 4
            const double S2 = r.S * r.S;
            const std::string name = k == 0 ? "g2" : "g4";
            const BinFlags f = bin_flags(g_[k], PairGeometry::radial);
            write_file_atomic(outputs_, dir / (name + ".csv"), curve_text(g_[k], "G", S2, 1.0, f), true);
            j[name + "_S_squared"] = json_number(S2);
            report_flags(j, name, "r", bin_centres(g_[k]), f, nullptr, "");
        }
    }

    void write_c_y(const std::filesystem::path& dir, nlohmann::json& j) const {
        // Appended to the first five columns: pair_density, sparse, out_of_range (0/1:
        // |C_y_norm| > 1), C_y_pair_norm (normalised by the same pairs' variance).
        std::string text = "x,C_y,C_y_err,C_y_norm,pairs,pair_density,sparse,out_of_range,C_y_pair_norm\n";
        const BlockSeries& c = c_y_.series;
        const BlockEstimate s0 = c.estimate(0);
        const BinFlags f = bin_flags(c_y_, PairGeometry::along_flow);
        text += row({0.0, s0.mean, s0.error, 1.0, static_cast<double>(samples_), nan, 0.0, 0.0, 1.0});
        std::vector<double> x, y;
        std::vector<bool> out_of_range, flagged;
        for (std::size_t k = 0; k < c_y_.bins(); ++k) {
            const BlockEstimate e = c.estimate(k + 1);
            x.push_back((k + 0.5) * c_y_.width);
            y.push_back(e.mean);
            const double norm = e.mean / s0.mean;
            out_of_range.push_back(out_of_unit_range(norm));
            flagged.push_back(f.sparse[k]);
            text += row({x.back(), e.mean, e.error, norm, static_cast<double>(c_y_.pairs_in(k)), f.density[k],
                         f.sparse[k] ? 1.0 : 0.0, out_of_range.back() ? 1.0 : 0.0, c_y_.pair_normalised(k, {})});
        }
        write_file_atomic(outputs_, dir / "c_y.csv", text, true);
        report_flags(j, "c_y", "x", x, f, &out_of_range, "C_y_norm = C_y(x)/C_y(0)");
        j["c_y_pair_norm_samples"] = c_y_.pooled_samples;
        // xi: the minimum of the mean curve over the bins not sparse; its error from the
        // minima of block curves over the same bins.
        const double xi = minimum_position(x, y, flagged);
        std::vector<double> block_xi;
        const std::size_t nb = c.block_means(0).size();
        std::vector<std::vector<double>> columns;
        for (std::size_t k = 0; k < c_y_.bins(); ++k) columns.push_back(c.block_means(k + 1));
        for (std::size_t b = 0; b < nb; ++b) {
            std::vector<double> yb;
            for (const auto& col : columns) yb.push_back(b < col.size() ? col[b] : nan);
            block_xi.push_back(minimum_position(x, yb, flagged));
        }
        const BlockEstimate xe = plain_average(block_xi);
        write_file_atomic(outputs_, dir / "xi.csv",
                          "xi,xi_err,blocks\n" + row({xi, xe.error, static_cast<double>(xe.samples)}), true);
        j["xi"] = json_number(xi);
        j["xi_err"] = json_number(xe.error);
    }

    void write_omega(const std::filesystem::path& dir, nlohmann::json& j, double rate) const {
        const double g = rate > 0 ? rate : nan;
        const BlockEstimate w = rot_.estimate(w_mean), a = rot_.estimate(w_abs), f = rot_.estimate(f_mean),
                            el = rot_.estimate(w_elastic), sq = rot_.estimate(w_sq);
        // <w^2> - <w>^2; its error is that of <w^2> (a constant shift of every sample).
        const double var = sq.mean - w.mean * w.mean, var_err = sq.error;
        std::string text = "quantity,mean,error\n";
        auto line = [&](const std::string& q, double m, double e) {
            text += q + "," + fmt(m) + "," + fmt(e) + "\n";
            j[q] = json_number(m);
            j[q + "_err"] = json_number(e);
        };
        line("omega_bar_over_rate", std::abs(w.mean) / g, w.error / g);
        line("mean_f", f.mean, f.error);
        line("elastic_over_rate", -el.mean / g, el.error / g);
        line("mean_abs_rate_over_rate", a.mean / g, a.error / g);
        line("variance_over_rate2", var / (g * g), var_err / (g * g));
        line("mean_rate", w.mean, w.error);
        line("isolated_ratio", has_shape_ ? shape_.isolated_rotation_ratio() : nan, 0.0);
        // Cross-checks (docs/physics.md): omega-bar from the unwrapped change of theta over
        // the sampled window, and the collision part from the antisymmetric stress.
        const BlockEstimate u = rot_.ratio(w_dtheta, w_dt), st = rot_.estimate(w_stress);
        line("omega_bar_unwrapped_over_rate", std::abs(u.mean) / g, u.error / g);
        line("mean_rate_unwrapped", u.mean, u.error);
        line("elastic_from_stress_over_rate", st.mean / g, st.error / g);
        const BlockEstimate dt = rot_.estimate(w_dt);
        j["unwrapped_time"] = json_number(dt.samples > 0 ? dt.mean * static_cast<double>(dt.samples) : 0.0);
        j["unwrapped_intervals"] = dt.samples;
        write_file_atomic(outputs_, dir / "omega.csv", text, true);
    }

    void write_c_omega(const std::filesystem::path& dir, nlohmann::json& j, double rate) const {
        const BlockEstimate w = rot_.estimate(w_mean);
        const double scale = rate > 0 ? 1.0 / (rate * rate) : 1.0;
        const BinFlags f = bin_flags(c_w_, PairGeometry::radial);
        // Appended to curve_text's columns: C_omega_norm (C~_w(r)/C~_w(0)), out_of_range
        // (0/1: |C_omega_norm| > 1), C_omega_pair_norm (centred on <w>, normalised by the
        // same pairs' variance).
        std::string text = curve_text(c_w_, "C_omega", w.mean * w.mean, scale, f);
        const BlockEstimate s0 = c_w_.series.estimate(0);
        const double var = s0.mean - w.mean * w.mean;
        std::vector<std::string> lines;
        for (std::size_t at = 0, next; (next = text.find('\n', at)) != std::string::npos; at = next + 1)
            lines.push_back(text.substr(at, next - at));
        std::string out = lines[0] + ",C_omega_norm,out_of_range,C_omega_pair_norm\n";
        out += lines[1] + "," + fmt(1.0) + ",0," + fmt(1.0) + "\n";
        std::vector<bool> out_of_range;
        for (std::size_t k = 0; k < c_w_.bins(); ++k) {
            const double norm = (c_w_.series.estimate(k + 1).mean - w.mean * w.mean) / var;
            out_of_range.push_back(out_of_unit_range(norm));
            out += lines[k + 2] + "," + fmt(norm) + "," + (out_of_range.back() ? "1" : "0") + "," +
                   fmt(c_w_.pair_normalised(k, {w.mean})) + "\n";
        }
        write_file_atomic(outputs_, dir / "c_omega.csv", out, true);
        report_flags(j, "c_omega", "r", bin_centres(c_w_), f, &out_of_range, "C_omega_norm = C~_omega(r)/C~_omega(0)");
        j["c_omega_pair_norm_samples"] = c_w_.pooled_samples;
        j["c_omega_0"] = json_number((s0.mean - w.mean * w.mean) * scale);
        j["c_omega_0_err"] = json_number(s0.error * scale);
        j["c_omega_scaled_by_rate"] = rate > 0;
    }

    void write_fabric(const std::filesystem::path& dir, nlohmann::json& j) const {
        std::string text = "quantity,mean,error\n";
        auto line = [&](const std::string& q, double m, double e) {
            text += q + "," + fmt(m) + "," + fmt(e) + "\n";
            j["fabric_" + q] = json_number(m);
            j["fabric_" + q + "_err"] = json_number(e);
        };
        const char* prefix[2] = {"Rhat_", "R_"};
        for (std::size_t k = 0; k < 2; ++k) {
            const std::size_t o = k * fabric_stride;
            const BlockEstimate xx = fabric_.estimate(o), xy = fabric_.estimate(o + 1), yy = fabric_.estimate(o + 2);
            const std::string p = prefix[k];
            line(p + "xx", xx.mean, xx.error);
            line(p + "xy", xy.mean, xy.error);
            line(p + "yy", yy.mean, yy.error);
            const BlockEstimate t = fabric_.estimate(o + 3);
            line(p + "trace", t.mean, t.error);
            const BlockEstimate d = fabric_.estimate(o + 4);
            line(p + "dlambda", d.mean, d.error);
            // Anisotropy and direction of the mean tensor; errors from block tensors.
            Eigen::Matrix2d R;
            R << xx.mean, xy.mean, xy.mean, yy.mean;
            const FabricAnisotropy a = samples_ > 0 ? fabric_anisotropy(R) : FabricAnisotropy{nan, nan, nan, nan};
            const auto bxx = fabric_.block_means(o), bxy = fabric_.block_means(o + 1), byy = fabric_.block_means(o + 2);
            std::vector<double> bd, ba;
            for (std::size_t b = 0; b < bxx.size(); ++b) {
                Eigen::Matrix2d Rb;
                Rb << bxx[b], bxy[b], bxy[b], byy[b];
                const FabricAnisotropy ab = fabric_anisotropy(Rb);
                bd.push_back(ab.delta);
                double da = ab.angle - a.angle;
                da -= std::numbers::pi * std::round(da / std::numbers::pi);
                ba.push_back(a.angle + da);
            }
            line(p + "dlambda_of_mean", a.delta, plain_average(bd).error);
            line(p + "angle_deg", a.angle * 180 / std::numbers::pi, plain_average(ba).error * 180 / std::numbers::pi);
        }
        const BlockEstimate z = fabric_.estimate(2 * fabric_stride);
        line("z", z.mean, z.error);
        write_fabric_split(line, j);
        write_file_atomic(outputs_, dir / "fabric.csv", text, true);
    }

    // R-hat's shape part and the rest (observables_fabric.hpp): Delta-lambda and lambda1's
    // angle of each mean amplitude, errors from the block amplitudes; the total of the
    // same samples beside them, and <b> in the body frame.
    template <class Line>
    void write_fabric_split(Line& line, nlohmann::json& j) const {
        const char* names[4] = {"split_total_", "shape_", "rest_", "body_"};
        const double deg = 180 / std::numbers::pi;
        for (std::size_t k = 0; k < 4; ++k) {
            const std::size_t o = split_offset + 2 * k;
            const BlockEstimate re = fabric_.estimate(o), im = fabric_.estimate(o + 1);
            const FabricAnisotropy a =
                re.samples > 0 ? amplitude_anisotropy({re.mean, im.mean}) : FabricAnisotropy{nan, nan, nan, nan};
            const auto bre = fabric_.block_means(o), bim = fabric_.block_means(o + 1);
            std::vector<double> bd, ba;
            for (std::size_t b = 0; b < bre.size() && b < bim.size(); ++b) {
                if (!std::isfinite(bre[b]) || !std::isfinite(bim[b])) continue;
                const FabricAnisotropy ab = amplitude_anisotropy({bre[b], bim[b]});
                bd.push_back(ab.delta);
                double da = ab.angle - a.angle;
                da -= std::numbers::pi * std::round(da / std::numbers::pi);
                ba.push_back(a.angle + da);
            }
            line(std::string(names[k]) + "dlambda", a.delta, plain_average(bd).error);
            line(std::string(names[k]) + "angle_deg", a.angle * deg, plain_average(ba).error * deg);
        }
        j["fabric_split_samples"] = fabric_.estimate(split_offset).samples;
    }

    void write_stress(const std::filesystem::path& dir, nlohmann::json& j, double rate) const {
        std::string text = "quantity,mean,error\n";
        auto line = [&](const std::string& q, const BlockEstimate& e, double scale = 1.0) {
            text += q + "," + fmt(e.mean * scale) + "," + fmt(e.error * scale) + "\n";
            j[q] = json_number(e.mean * scale);
            j[q + "_err"] = json_number(e.error * scale);
        };
        const BlockEstimate p = stress_.estimate(s_p);
        line("p", p);
        line("sigma", stress_.estimate(s_sigma));
        line("mu", stress_.ratio(s_sigma, s_p));
        line("p_over_rate", p, rate > 0 ? 1.0 / rate : nan);
        line("z", stress_.estimate(s_z));
        line("energy", stress_.estimate(s_energy));
        line("Pxx", stress_.estimate(s_pxx));
        line("Pxy", stress_.estimate(s_pxy));
        line("Pyx", stress_.estimate(s_pyx));
        line("Pyy", stress_.estimate(s_pyy));
        write_file_atomic(outputs_, dir / "stress.csv", text, true);
    }

    Settings s_;
    std::filesystem::path out_dir_;
    std::unique_ptr<OutputSet> own_outputs_;  // without a run
    OutputSet& outputs_;                      // the run's files
    StapleShape shape_;
    bool has_shape_ = false;
    long samples_ = 0;
    BlockSeries basic_;    // phi, |shear rate|
    BlockSeries order_;    // cos, sin of m theta for m = 1, 2, 4
    BlockSeries p_theta_;  // the histogram's bins
    std::array<Curve, 2> g_;
    Curve c_y_, c_w_;
    BlockSeries rot_;     // Rot
    BlockSeries fabric_;  // two tensors of fabric_stride components, then z
    BlockSeries stress_;  // Str
    StrainWindowSums window_;
    AngleIncrements increments_;  // omega-bar from the unwrapped angles
};

}  // namespace

std::unique_ptr<Writer> make_observables(const toml::table& table, const Scene& scene, OutputSet* outputs) {
    return std::make_unique<PaperObservables>(read_settings(table, scene), scene, outputs);
}

}  // namespace staples
