#include "paper_settings.hpp"

#include "error.hpp"
#include "scene_keys.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

namespace staples::paper {
namespace {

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

// The table's values by type, each error thrown with the file, line and key.
class TableReader {
public:
    TableReader(const toml::table& table, const Scene& scene) : table_(table), scene_(scene) {}

    const toml::node* get(const char* key) const { return table_.get(key); }

    [[noreturn]] void fail(const toml::node* node, const std::string& key, const std::string& msg) const {
        const std::string full = "observables." + key;
        const std::string origin = scene_.origin(full);
        const bool from_set = origin != scene_.file;
        int line = from_set ? 0 : static_cast<int>((node ? node->source() : table_.source()).begin.line);
        if (!from_set && line == 0) line = line_in_file(scene_.file, key, node);
        throw InputError(located(origin, line, full, msg));
    }
    std::optional<double> number(const char* key) const {
        const toml::node* n = table_.get(key);
        if (!n) return std::nullopt;
        double x = 0.0;
        if (auto i = n->as_integer())
            x = static_cast<double>(i->get());
        else if (auto f = n->as_floating_point())
            x = f->get();
        else
            fail(n, key, "expected a number");
        if (!std::isfinite(x)) fail(n, key, "must be finite");
        return x;
    }
    std::optional<double> positive(const char* key, bool allow_zero) const {
        auto x = number(key);
        if (x && (allow_zero ? *x < 0 : *x <= 0))
            fail(table_.get(key), key, allow_zero ? "must be >= 0" : "must be > 0");
        return x;
    }
    std::optional<long long> integer(const char* key, long long lo, long long hi) const {
        const toml::node* n = table_.get(key);
        if (!n) return std::nullopt;
        auto i = n->as_integer();
        if (!i) fail(n, key, "expected an integer");
        if (i->get() < lo || i->get() > hi)
            fail(n, key, "must be between " + std::to_string(lo) + " and " + std::to_string(hi));
        return i->get();
    }
    void check_keys() const {
        const std::vector<std::string> known = section_keys("observables");  // scene_keys.hpp
        for (auto&& [k, v] : table_)
            if (std::find(known.begin(), known.end(), std::string(k.str())) == known.end())
                fail(&v, std::string(k.str()), "unknown key" + did_you_mean(std::string(k.str()), known));
    }

private:
    const toml::table& table_;
    const Scene& scene_;
};

// `select` (default: every observable); for disks without the angle observables.
std::set<std::string> read_select(const TableReader& t, ShapeKind shape) {
    std::set<std::string> select;
    if (const toml::node* n = t.get("select")) {
        const toml::array* a = n->as_array();
        if (!a) t.fail(n, "select", "expected an array of observable names");
        for (const auto& e : *a) {
            auto name = e.as_string();
            if (!name) t.fail(&e, "select", "expected observable names as strings");
            bool ok = false;
            for (const char* o : observable_names) ok = ok || name->get() == o;
            if (!ok) {
                std::string list;
                for (const char* o : observable_names) list += (list.empty() ? "" : ", ") + std::string(o);
                t.fail(&e, "select", "unknown observable '" + name->get() + "' (known: " + list + ")");
            }
            select.insert(name->get());
        }
    } else {
        for (const char* o : observable_names) select.insert(o);
    }
    // Disks have no orientation: the angle observables would be about an arbitrary
    // label. Asked for by name, that is an error; by default they are left out.
    if (shape != ShapeKind::disk) return select;
    for (const char* o : {"p_theta", "order", "g_m", "omega", "c_omega"}) {
        if (!select.count(o)) continue;
        if (const toml::node* n = t.get("select")) {
            for (const auto& e : *n->as_array())
                if (e.as_string() && e.as_string()->get() == o)
                    t.fail(&e, "select",
                           "'" + std::string(o) + "' needs particles with an orientation; disks have none");
        }
        select.erase(o);
    }
    return select;
}

// The cadence and the sampling window in time and strain.
void read_cadence(const TableReader& t, Settings& s) {
    if (auto x = t.positive("every", true)) s.every = *x;
    if (auto x = t.positive("every_strain", true)) s.every_strain = *x;
    if (t.get("every") && t.get("every_strain"))
        t.fail(t.get("every_strain"), "every_strain", "give either every or every_strain, not both");
    if (!t.get("every") && !t.get("every_strain"))
        t.fail(nullptr, "every", "missing: give every (time) or every_strain (strain) between samples");
    if (auto x = t.number("start_time")) s.start_time = *x;
    if (auto x = t.number("end_time")) s.end_time = *x;
    if (s.end_time <= s.start_time) t.fail(t.get("end_time"), "end_time", "must be greater than start_time");
    if (auto x = t.positive("start_strain", true)) s.start_strain = *x;
    if (auto x = t.positive("end_strain", false)) s.end_strain = *x;
    if (s.end_strain <= s.start_strain) t.fail(t.get("end_strain"), "end_strain", "must be greater than start_strain");
    if (const toml::node* n = t.get("during")) {
        auto d = n->as_string();
        if (!d) t.fail(n, "during", "expected a string");
        const std::string v = d->get();
        if (v != "shear" && v != "compress" && v != "relax" && v != "any")
            t.fail(n, "during", "must be \"shear\", \"compress\", \"relax\" or \"any\"");
        s.during = v;
    }
    if (const toml::node* n = t.get("theta_dot")) {
        auto d = n->as_string();
        if (!d) t.fail(n, "theta_dot", "expected a string");
        const std::string v = d->get();
        if (v != "state" && v != "step") t.fail(n, "theta_dot", "must be \"state\" or \"step\"");
        s.step_rates = v == "step";
    }
}

// Blocks, bins and the correlations' limits.
void read_binning(const TableReader& t, Settings& s) {
    if (auto b = t.integer("block", 0, 1LL << 40)) s.block = static_cast<long>(*b);
    if (auto b = t.integer("theta_bins", 1, 100000)) s.theta_bins = static_cast<int>(*b);
    if (auto x = t.positive("bin_width", false)) s.bin_width = *x;
    if (auto x = t.positive("r_max", true)) s.r_max = *x;
    if (auto x = t.positive("strip", false)) s.strip = *x;
    if (auto x = t.positive("strain_window", false)) s.strain_window = *x;
    if (auto b = t.integer("min_pairs", 0, 1LL << 40)) s.min_pairs = static_cast<long>(*b);
    if (auto x = t.positive("min_pair_density", true)) s.min_pair_density = *x;
    if (auto x = t.positive("min_pair_distance", true)) s.min_pair_distance = *x;
}

}  // namespace

Settings read_settings(const toml::table& table, const Scene& scene) {
    const TableReader t(table, scene);
    t.check_keys();
    Settings s;
    s.select = read_select(t, scene.shape);
    read_cadence(t, s);
    read_binning(t, s);
    return s;
}

}  // namespace staples::paper
