#include "budget.hpp"

#include "error.hpp"
#include "run.hpp"

#include <sys/statvfs.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace staples {

namespace {

// Memory, fitted to the peak resident size of `staples run` compressing N = 1e4 and 4e4
// staples to phi = 0.6 (120 MB and 246 MB: 4.2 kB a staple and 78 MB; docs/outputs.md,
// "Resource estimate"), in bytes: per particle (state, integrator stages,
// forces, orders and ranks), per rod (rod arrays, cells), per listed rod pair at the
// densest packing fraction of the run, and the constant part (the program, its threads).
constexpr double bytes_per_particle = 1200.0;
constexpr double bytes_per_rod = 260.0;
constexpr double bytes_per_pair = 56.0;
constexpr double bytes_fixed = 80.0e6;
// Text of one number in a trajectory line (%.17g and a space: 19 bytes on average in a
// sheared run of 2000 staples, 25 at most), a measurement field (%.12g and a comma), a
// checkpoint number (hex float).
constexpr double trajectory_number = 19.0, measurement_number = 20.0, checkpoint_number = 25.0;

// Rod pairs within the list cutoff, per rod: the rods whose centres lie within
// (rod length + cutoff) of a rod's, at the area fraction phi of bodies of the given area
// and rod count (an upper estimate: every rod of a body near another counts).
double pairs_per_rod(const StapleShape& shape, double phi, double skin) {
    const double reach = shape.max_len + shape.max_D + skin;
    const double rods_per_area = phi / std::max(shape.area, 1e-12) * shape.rods;
    return std::max(1.0, 3.141592653589793 * reach * reach * rods_per_area);
}

double env_bytes(const char* name, bool& given) {
    given = false;
    const char* v = std::getenv(name);
    if (!v || !*v) return 0.0;
    char* end = nullptr;
    const double x = std::strtod(v, &end);
    if (end == v || *end != '\0' || !(x >= 0))
        throw InputError(located(name, 0, "", std::string("expected a number of bytes, got '") + v + "'"));
    given = true;
    return x;
}

// A number from the first line of a cgroup file; "max" or no file: nothing.
bool cgroup_value(const char* path, double& out) {
    std::ifstream in(path);
    std::string word;
    if (!(in >> word) || word == "max") return false;
    char* end = nullptr;
    out = std::strtod(word.c_str(), &end);
    return end != word.c_str();
}

}  // namespace

double RunEstimate::memory_bytes() const {
    double s = 0.0;
    for (const auto& m : memory) s += m.bytes;
    return s;
}

double RunEstimate::output_bytes() const {
    double s = 0.0;
    for (const auto& o : outputs) s += o.bytes;
    return s;
}

std::string human_bytes(double b) {
    char buf[32];
    const char* unit = "B";
    double x = b;
    for (const char* u : {"kB", "MB", "GB", "TB", "PB"}) {
        if (x < 1000) break;
        x /= 1000;
        unit = u;
    }
    std::snprintf(buf, sizeof buf, x < 10 && unit[0] != 'B' ? "%.1f %s" : "%.0f %s", x, unit);
    return buf;
}

RunEstimate estimate_run(const Scene& scene, const StapleShape& shape, int N, double L, const std::vector<Leg>& legs,
                         const std::vector<FrameBudget>& frames) {
    RunEstimate e;
    const double n = N;
    // The protocol's extent: time, strain, packing fraction travelled, densest phi.
    double T = 0.0, strain = 0.0, dphi = 0.0;
    double phi = shape.packing_fraction(N, L), phi_max = phi;
    bool sheared = false;
    for (const Leg& leg : legs) {
        if (!(leg.duration > 0) || !std::isfinite(leg.duration)) continue;
        T += leg.duration;
        strain += std::abs(leg.shear_rate) * leg.duration;
        sheared = sheared || leg.shear_rate != 0.0;
        if (leg.compression_rate != 0.0) {
            const double next = phi * std::exp(2.0 * leg.compression_rate * leg.duration);
            dphi += std::abs(next - phi);
            phi = next;
            phi_max = std::max(phi_max, phi);
        }
    }
    const double rods = n * shape.rods;
    const double pairs = rods * pairs_per_rod(shape, std::min(phi_max, 1.0), scene.skin);
    e.memory.push_back({"staples", "system.N", n * bytes_per_particle + bytes_fixed});
    e.memory.push_back({"rods", "system.N", rods * bytes_per_rod});
    e.memory.push_back({"neighbour list", "system.N", pairs * bytes_per_pair});

    // Files. A trajectory line: species, pos (3), theta, [diameter], [x_le], [omega].
    const double numbers_per_line = 4 + (shape.sized() ? 1 : 0) + (sheared ? 1 : 0) + (scene.trajectory_omega ? 1 : 0);
    const double frame_bytes = 400.0 + n * (2.0 + numbers_per_line * trajectory_number);
    if (scene.trajectory_every > 0) {
        const double count = std::floor(T / scene.trajectory_every) + 2;
        std::ostringstream what;
        what << "trajectory.xyz (" << static_cast<long long>(count) << " frames of " << human_bytes(frame_bytes) << ")";
        e.outputs.push_back({what.str(), "output.trajectory_every", count * frame_bytes});
        for (const std::string& f : scene.trajectory_formats) {
            const double per = f == "gsd" ? 200.0 + n * 40.0 : 400.0 + n * shape.rods * 4.0 * trajectory_number;
            e.outputs.push_back({"trajectory." + std::string(f == "gsd" ? "gsd" : "ovito.xyz"),
                                 "output.trajectory_format", count * per});
        }
        e.memory.push_back({"output buffers", "output.trajectory_every", frame_bytes});
    }
    const double rows = (scene.every > 0 ? std::floor(T / scene.every) + 1 : 1) + static_cast<double>(legs.size()) + 1;
    const double columns = std::max<std::size_t>(scene.columns.size(), 1);
    {
        std::ostringstream what;
        what << "measurements.csv (" << static_cast<long long>(rows) << " rows)";
        e.outputs.push_back({what.str(), "output.every", 200.0 + rows * columns * measurement_number});
    }
    // final.xyz, the checkpoint and checkpoint.prev (the state and the list's origin).
    e.outputs.push_back({"final.xyz", "system.N", frame_bytes});
    const double checkpoint_bytes = 4000.0 + n * 6 * checkpoint_number;
    e.outputs.push_back({"checkpoint, checkpoint.prev", "system.N", 2 * checkpoint_bytes});
    e.memory.push_back({"checkpoint text", "system.N", checkpoint_bytes});
    if (scene.observables) {
        // Per sample a few dozen numbers of each series; per pass the per-particle work.
        double samples = 1.0;
        if (const auto* every = scene.observables->get("every"); every && every->value<double>())
            samples += *every->value<double>() > 0 ? std::floor(T / *every->value<double>()) : 0.0;
        else if (const auto* es = scene.observables->get("every_strain"); es && es->value<double>())
            samples += *es->value<double>() > 0 ? std::floor(strain / *es->value<double>()) : 0.0;
        e.memory.push_back({"observables", "observables.every", samples * 512.0 + n * 400.0});
        e.outputs.push_back({"observables", "observables.every", samples * 200.0 + 1e5});
    }
    for (const FrameBudget& f : frames) {
        const double extent = f.clock == Clock::time ? T : f.clock == Clock::strain ? strain : dphi;
        const double count = f.interval > 0 ? std::floor(extent / f.interval) + 2 : 0.0;
        std::ostringstream what;
        what << f.what << " (" << static_cast<long long>(count) << " frames)";
        e.outputs.push_back({what.str(), f.key, count * f.bytes_per_frame});
    }
    return e;
}

Resources available_resources(const std::filesystem::path& out_dir) {
    Resources r;
    bool given = false;
    r.memory = env_bytes("STAPLES_MEMORY_AVAILABLE", given);
    if (given) {
        r.memory_source = "STAPLES_MEMORY_AVAILABLE";
    } else {
        r.memory = INFINITY;
        std::ifstream in("/proc/meminfo");
        std::string key;
        double kb = 0;
        std::string unit;
        while (in >> key >> kb) {
            std::getline(in, unit);
            if (key == "MemAvailable:") {
                r.memory = kb * 1024.0;
                r.memory_source = "MemAvailable";
                break;
            }
        }
        double max = 0, current = 0;
        if (cgroup_value("/sys/fs/cgroup/memory.max", max)) {
            cgroup_value("/sys/fs/cgroup/memory.current", current);
            if (max - current < r.memory) {
                r.memory = std::max(0.0, max - current);
                r.memory_source = "the cgroup's memory.max";
            }
        }
    }
    r.disk = env_bytes("STAPLES_DISK_AVAILABLE", given);
    if (given) {
        r.disk_source = "STAPLES_DISK_AVAILABLE";
    } else {
        r.disk = INFINITY;
        std::error_code ec;
        std::filesystem::path p = std::filesystem::absolute(out_dir, ec);
        while (!p.empty() && !std::filesystem::exists(p, ec) && p != p.parent_path()) p = p.parent_path();
        struct statvfs st;
        if (!p.empty() && ::statvfs(p.c_str(), &st) == 0) {
            r.disk = static_cast<double>(st.f_bavail) * static_cast<double>(st.f_frsize);
            r.disk_source = p.string();
        }
    }
    return r;
}

void check_budget(const Scene& scene, const RunEstimate& e, const Resources& r) {
    auto biggest = [](const std::vector<BudgetItem>& items) {
        return *std::max_element(items.begin(), items.end(),
                                 [](const BudgetItem& a, const BudgetItem& b) { return a.bytes < b.bytes; });
    };
    auto list = [](std::vector<BudgetItem> items) {
        std::sort(items.begin(), items.end(),
                  [](const BudgetItem& a, const BudgetItem& b) { return a.bytes > b.bytes; });
        std::string s;
        for (std::size_t k = 0; k < items.size() && k < 4; ++k)
            if (items[k].bytes >= 1e3) s += (s.empty() ? "" : ", ") + items[k].what + " " + human_bytes(items[k].bytes);
        return s;
    };
    auto fail = [&](const std::string& key, const std::string& message) {
        const std::string file = scene.origin(key);
        throw InputError(located(file, file == scene.file ? scene_line(scene, key) : 0, key,
                                 message + "; --force runs it anyway (docs/outputs.md, \"Resource estimate\")"));
    };
    const double mem = e.memory_bytes();
    if (mem > r.memory) {
        std::ostringstream msg;
        msg << "the run needs about " << human_bytes(mem) << " of memory (" << list(e.memory) << ") but "
            << human_bytes(r.memory) << " is available (" << r.memory_source << ")";
        fail(biggest(e.memory).key, msg.str());
    }
    const double out = e.output_bytes();
    if (out > r.disk || out > output_cap_bytes) {
        std::ostringstream msg;
        msg << "the run would write about " << human_bytes(out) << " (" << list(e.outputs) << ") but ";
        if (out > r.disk)
            msg << human_bytes(r.disk) << " is free (" << r.disk_source << ")";
        else
            msg << "runs are limited to " << human_bytes(output_cap_bytes) << " of outputs";
        fail(biggest(e.outputs).key, msg.str());
    }
}

}  // namespace staples
