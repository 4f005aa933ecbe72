#include "scene_keys.hpp"

#include <span>
#include <stdexcept>

namespace staples {

namespace {

// The top-level keys.
const SceneKey top_level_keys[] = {
    {"", "title", "string", "none", "", "what the scene is (checked for type only)"},
    {"", "description", "string", "none", "", "a longer description (checked for type only)"},
    {"", "system", "table", "required", "", "the staples: [system]"},
    {"", "integrator", "table", "defaults below", "", "the time stepping: [integrator]"},
    {"", "neighbours", "table", "defaults below", "", "the neighbour list: [neighbours]"},
    {"", "stage", "array of tables", "required", "", "the protocol, one [[stage]] after another"},
    {"", "output", "table", "defaults below", "", "what is written where: [output]"},
    {"", "minimizer", "table", "defaults below", "",
     "FIRE energy minimisation, for a `minimize` or `quasistatic` stage: [minimizer]"},
    {"", "render", "table", "none (nothing rendered, no GL context)", "",
     "frames and video while simulating: [render]"},
    {"", "observables", "table", "none", "", "the paper's measurements: [observables]"},
    {"", "view", "table", "none", "", "how `staples view` shows the scene at first: [view] (ignored by `staples run`)"},
};

// The keys of [system].
const SceneKey system_keys[] = {
    {"system", "N", "integer", "required unless `state`", "staples", "number of staples, 1 .. 5e7"},
    {"system", "shape", "string", "\"staple\"", "",
     "particle shape: `staple`, `rod` (one spherocylinder of axis length A), `disk` (diameters, fractions) or "
     "`composite` (rods); docs/physics.md, \"Other shapes\""},
    {"system", "A", "number", "4.0", "D",
     "rod axis length A of each of the three rods (spine and barbs); of the rod for shape = \"rod\""},
    {"system", "diameters", "array of numbers", "[1.0]", "D",
     "shape = \"disk\" or \"rod\": the species' diameters, each in (0, 100]; contact distance (D_i + D_j)/2; a rod "
     "of diameter d has axis A d (one aspect ratio A/D)"},
    {"system", "fractions", "array of numbers", "[1.0]", "1",
     "shape = \"disk\" or \"rod\": number fraction of each species (as many as diameters, summing to 1); sizes "
     "assigned from the seed"},
    {"system", "rods", "array of [x0, y0, x1, y1]", "required for composite", "D",
     "shape = \"composite\": 1 to 8 rod axes (diameter 1) in any body frame; centred and turned onto the drag's "
     "principal axes"},
    {"system", "drag", "string", "\"thin_rod\"", "",
     "drag model defining the reference point r_i: `thin_rod` or `area`"},
    {"system", "phi0", "number", "0.2", "1",
     "packing fraction of the random sequential addition, in (0, 0.6] (0.75 for bodies of several sizes; "
     "docs/outputs.md, \"Limits\"); not with `state`"},
    {"system", "seed", "integer", "1", "", "seed of the random sequential addition, >= 0"},
    {"system", "state", "string (path)", "none", "",
     "start from this state file (extended XYZ, relative to the scene file) instead of N and phi0"},
};

// The keys of [integrator].
const SceneKey integrator_keys[] = {
    {"integrator", "method", "string", "\"heun\"", "", "`euler`, `heun`, `rk4` or `heun_adaptive`"},
    {"integrator", "dt", "number", "0.02", "time", "fixed step (heun_adaptive: the first step), > 0"},
    {"integrator", "max_displacement", "number", "1.0", "D",
     "safety bound: largest non-affine rod-end move in one step before the run stops (exit 3)"},
    {"integrator", "tolerance", "number", "1e-4", "D", "heun_adaptive only: RMS local rod-end error per step"},
    {"integrator", "dt_min", "number", "1e-9", "time", "heun_adaptive only: smallest step before the run stops"},
    {"integrator", "dt_max", "number", "1.0", "time", "heun_adaptive only: largest step, >= dt_min"},
};

// The keys of [neighbours].
const SceneKey neighbours_keys[] = {
    {"neighbours", "skin", "number", "0.5", "D", "Verlet skin of the neighbour list, in (0, 100]"},
};

// The keys of each [[stage]].
const SceneKey stage_keys[] = {
    {"stage", "protocol", "string", "required", "",
     "`relax`, `compress`, `decompress` (a compress stage with negative rate) or `shear`; or, as the scene's only "
     "stage, `minimize` (FIRE to an energy minimum) or `quasistatic` (compression by steps with FIRE after each "
     "and a bisection for φ_J; docs/physics.md)"},
    {"stage", "rate", "number", "required (not for relax)", "1/time",
     "compression rate ε (negative: decompress) or shear rate γ̇ (either sign); |rate| <= 10"},
    {"stage", "until_phi", "number", "none (quasistatic: 0.95)", "1",
     "compress until this packing fraction (one of until_phi, strain, duration); quasistatic: the densest φ tried "
     "before giving up"},
    {"stage", "strain", "number", "none", "1",
     "shear for this much strain (magnitude; one of until_phi, strain, duration)"},
    {"stage", "duration", "number", "none", "time", "run the stage for this long (one of until_phi, strain, duration)"},
    {"stage", "phi_step", "number", "0.01", "1",
     "quasistatic only: Δφ of the affine compression steps until the first jammed state, in (0, 0.1]; the "
     "bisection halves it from there"},
    {"stage", "phi_tolerance", "number", "1e-5", "1",
     "quasistatic only: the bisection stops when the jammed and unjammed φ are at most this apart, in [1e-12, "
     "phi_step]"},
    {"stage", "dof", "integer", "from the shape (3 for staples)", "",
     "minimize, quasistatic: degrees of freedom per particle; a particle with fewer than dof + 1 contacts is a "
     "rattler (2: disks, 3: bodies that turn)"},
};

// The keys of [output].
const SceneKey output_keys[] = {
    {"output", "dir", "string (path)", "\"out\"", "",
     "output directory, relative to the scene file (`--out DIR` overrides it, relative to the shell)"},
    {"output", "every", "number", "0", "time",
     "time between rows of measurements.csv (0: the first row and a row at each stage end)"},
    {"output", "trajectory_every", "number", "0", "time", "time between frames of trajectory.xyz (0: no trajectory)"},
    {"output", "trajectory_omega", "boolean", "false", "1/time",
     "trajectory frames carry θ̇_i = τ_i/I − γ̇ f(θ_i) as an `omega` column, so that `staples render --color omega` "
     "draws what the in-run renderer draws"},
    {"output", "columns", "array of strings", "all", "", "the columns of measurements.csv, in order (docs/outputs.md)"},
    {"output", "checkpoint_every", "number", "600", "wall-clock seconds",
     "seconds between checkpoints (0: none besides start, stop signal and end)"},
    {"output", "checkpoint_every_time", "number", "0", "time", "simulation time between checkpoints (0: none)"},
    {"output", "trajectory_format", "string or array of strings", "\"xyz\"", "",
     "trajectory formats besides trajectory.xyz: \"gsd\" (trajectory.gsd), \"ovito\" (trajectory.ovito.xyz, rods "
     "as spherocylinders), written at the end"},
};

// The keys of [minimizer].
const SceneKey minimizer_keys[] = {
    {"minimizer", "dt", "number", "0.02", "time",
     "FIRE's first step (fictitious dynamics of unit mass and moment I), <= dt_max"},
    {"minimizer", "dt_max", "number", "0.2", "time", "FIRE's largest step"},
    {"minimizer", "dt_min", "number", "2e-3", "time", "FIRE never cuts its step below this"},
    {"minimizer", "alpha_start", "number", "0.1", "1", "FIRE's velocity mixing after a restart, in (0, 1]"},
    {"minimizer", "f_alpha", "number", "0.99", "1",
     "alpha shrinks by this after each downhill step past n_min, in (0, 1)"},
    {"minimizer", "f_inc", "number", "1.1", "1", "dt grows by this after each downhill step past n_min, in [1, 2]"},
    {"minimizer", "f_dec", "number", "0.5", "1",
     "dt shrinks by this at an uphill step (F · v <= 0), where the velocities are zeroed, in (0, 1)"},
    {"minimizer", "n_min", "integer", "5", "steps", "downhill steps before dt may grow"},
    {"minimizer", "max_move", "number", "0.1", "D",
     "largest move of any rod end in one step (longer steps are scaled down)"},
    {"minimizer", "force_tolerance", "number", "1e-12", "k_e/D",
     "stop when every particle's sqrt(|F_i|² + (τ_i/√I)²) is below this"},
    {"minimizer", "energy_tolerance", "number", "1e-16", "k_e",
     "E/N below this counts as zero: stop; quasistatic calls a minimised state jammed at E/N >= this"},
    {"minimizer", "energy_change_tolerance", "number", "1e-24", "k_e",
     "stop when E/N changed by less than this over check_every steps"},
    {"minimizer", "check_every", "integer", "50", "steps",
     "steps between evaluations of the energy for the two energy rules"},
    {"minimizer", "max_iterations", "integer", "1000000", "steps",
     "stop a minimisation after this many steps (reported in measurements.csv's `stop`)"},
};

// The keys of [render].
const SceneKey render_keys[] = {
    {"render", "every", "number", "one cadence required", "time",
     "take a frame each time t advanced by this since the first frame"},
    {"render", "every_strain", "number", "", "1", "... or each time the strain advanced by this"},
    {"render", "every_phi", "number", "", "1",
     "... or each time φ changed by this (exactly one of every, every_strain, every_phi)"},
    {"render", "width", "integer", "1024", "pixels", "image width, 16 .. 8192 (even for .mp4)"},
    {"render", "height", "integer", "1024", "pixels", "image height, 16 .. 8192 (even for .mp4)"},
    {"render", "color", "string", "\"distinct\"", "",
     "`distinct`, `orientation` (θ), `contacts` (z_i), `omega` (θ̇_i) or `energy`"},
    {"render", "color_range", "array of 2 numbers", "each frame's own range", "",
     "fixed colour scale [lo, hi] of omega or energy"},
    {"render", "contacts", "boolean", "false", "", "draw the contact network (width ∝ |F|)"},
    {"render", "images", "boolean", "true", "",
     "draw the periodic (Lees-Edwards) images of staples crossing the box edge"},
    {"render", "overlay", "boolean", "true", "", "t, φ, γ, p, ⟨z⟩ and a colour bar or legend"},
    {"render", "window", "array of 3 numbers", "the whole box", "D",
     "[cx, cy, w]: show a window of width w centred at (cx, cy)"},
    {"render", "png", "string (pattern)", "none", "",
     "numbered PNG files relative to the output directory, e.g. \"frames/f_%05d.png\""},
    {"render", "video", "string (path)", "none", "",
     "video file relative to the output directory: .mp4 (H.264) or .mpg (MPEG-1); png and/or video required"},
    {"render", "fps", "number", "30", "frames/s",
     "video frame rate (MPEG-1 takes only 23.976, 24, 25, 29.97, 30, 50, 59.94, 60)"},
    {"render", "crf", "integer", "20", "", "H.264 quality, 0 (lossless) .. 51 (worst)"},
    {"render", "preset", "string", "\"veryfast\"", "",
     "x264 speed preset (ultrafast, superfast, veryfast, faster, fast, medium, ...)"},
    {"render", "tune", "string", "\"none\"", "",
     "x264 tuning: \"none\", \"animation\" (crisper, larger, slower), \"film\", ..."},
    {"render", "bitrate", "integer", "from size and fps", "kbit/s", "MPEG-1 bit rate, 100 .. 1000000"},
    {"render", "gl", "string", "\"auto\"", "",
     "GL context: `auto` (EGL, then OSMesa), `egl` or `osmesa` (`--gl` overrides it)"},
};

// The keys of [observables].
const SceneKey observables_keys[] = {
    {"observables", "select", "array of strings", "all", "",
     "`p_theta`, `order`, `g_m`, `c_y`, `omega`, `c_omega`, `fabric`, `stress`"},
    {"observables", "every", "number", "one of every, every_strain required", "time",
     "time between samples (0: every step)"},
    {"observables", "every_strain", "number", "", "1", "|strain| between samples (0: every step)"},
    {"observables", "start_time", "number", "-inf", "time", "sampling window start in time"},
    {"observables", "end_time", "number", "inf", "time", "sampling window end in time"},
    {"observables", "start_strain", "number", "0", "1", "sampling window start in |strain| (accumulated, unreduced)"},
    {"observables", "end_strain", "number", "inf", "1", "sampling window end in |strain|"},
    {"observables", "during", "string", "\"any\"", "",
     "`shear`, `compress`, `relax` or `any`: samples taken while another protocol runs are dropped"},
    {"observables", "theta_dot", "string", "\"state\"", "",
     "what θ̇_i the rotation observables (`omega`, `c_omega`) use: `state`, the rate from the forces at the sampled "
     "state (the equation of motion); `step`, the change of θ_i over the step that reached the sample divided by "
     "the step, free of the step's error in the instantaneous rates (docs/physics.md, cross-checks)"},
    {"observables", "block", "integer", "0 (one)", "samples",
     "the smallest block of the error bars (blocks double to keep at most 40; docs/outputs.md)"},
    {"observables", "theta_bins", "integer", "72", "bins", "bins of P(θ) on [0, 2π)"},
    {"observables", "bin_width", "number", "2", "D", "width of the correlation bins"},
    {"observables", "r_max", "number", "0 (L/2)", "D", "largest separation of the correlations"},
    {"observables", "strip", "number", "1", "D", "half-width in y of the pairs C_y(x) uses"},
    {"observables", "strain_window", "number", "5", "1", "width of the p(γ) windows"},
    {"observables", "min_pairs", "integer", "100", "pairs",
     "a correlation bin (g_m, c_y, c_omega) with fewer pairs over all samples is flagged `sparse` and left out of "
     "ξ"},
    {"observables", "min_pair_density", "number", "0.1", "1",
     "a correlation bin with fewer than this fraction of the pairs uniformly placed centres give is flagged "
     "`sparse` and left out of ξ"},
    {"observables", "min_pair_distance", "number", "0 (none)", "D",
     "pairs of centres closer than this are left out of g_m, c_y and c_omega (e.g. 2: no deeply overlapping or "
     "interlocked pairs)"},
};

// The keys of [view].
const SceneKey view_keys[] = {
    {"view", "color", "string", "the viewer's", "",
     "colour mode the viewer starts in: `distinct`, `orientation`, `contacts`, `omega` or `energy`"},
    {"view", "contacts", "boolean", "false", "", "the viewer draws the contact network"},
};

}  // namespace

const std::vector<SceneKey>& scene_keys() {
    static const std::vector<SceneKey> keys = [] {
        std::vector<SceneKey> all;
        for (const std::span<const SceneKey> section :
             {std::span<const SceneKey>(top_level_keys), std::span<const SceneKey>(system_keys),
              std::span<const SceneKey>(integrator_keys), std::span<const SceneKey>(neighbours_keys),
              std::span<const SceneKey>(stage_keys), std::span<const SceneKey>(output_keys),
              std::span<const SceneKey>(minimizer_keys), std::span<const SceneKey>(render_keys),
              std::span<const SceneKey>(observables_keys), std::span<const SceneKey>(view_keys)})
            all.insert(all.end(), section.begin(), section.end());
        return all;
    }();
    return keys;
}

double key_default(const std::string& dotted_key) {
    const std::size_t dot = dotted_key.find('.');
    const std::string section = dot == std::string::npos ? std::string() : dotted_key.substr(0, dot);
    const std::string name = dot == std::string::npos ? dotted_key : dotted_key.substr(dot + 1);
    for (const SceneKey& k : scene_keys()) {
        if (section != k.section || name != k.name) continue;
        const std::string text = k.default_value;
        std::size_t used = 0;
        double value = 0;
        try {
            value = std::stod(text, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used == 0 || used != text.size())
            throw std::logic_error("scene key " + dotted_key + " has no numeric default (\"" + text + "\")");
        return value;
    }
    throw std::logic_error("no scene key " + dotted_key);
}

std::vector<std::string> section_keys(const std::string& section) {
    std::vector<std::string> out;
    for (const SceneKey& k : scene_keys())
        if (section == k.section) out.emplace_back(k.name);
    return out;
}

std::string scene_keys_markdown() {
    std::string md =
        "# Scene keys\n\n"
        "Generated by `staples keys --markdown` from the table the scene parser uses (src/scene_keys.cpp);\n"
        "a test checks that this file is its output. Units: lengths in D (the rod diameter), time in\n"
        "D² k_d 𝒜 / k_e (docs/physics.md, \"Units\"); `1` means dimensionless. Any key can be set from the\n"
        "command line with `--set section.key=value` (`--set stage.0.rate=1e-4` for the first [[stage]]).\n"
        "An unknown key is an error that names the nearest valid one.\n";
    const char* sections[] = {"",          "system", "integrator", "neighbours",  "stage",
                              "minimizer", "output", "render",     "observables", "view"};
    for (const char* s : sections) {
        const std::string name = s;
        md += "\n## " +
              (name.empty()      ? std::string("Top level")
               : name == "stage" ? std::string("[[stage]]")
                                 : "[" + name + "]") +
              "\n\n";
        md += "| key | type | default | unit | meaning |\n| --- | --- | --- | --- | --- |\n";
        for (const SceneKey& k : scene_keys()) {
            if (name != k.section) continue;
            md += "| `" + std::string(k.name) + "` | " + k.type + " | " + k.default_value + " | " + k.unit + " | " +
                  k.meaning + " |\n";
        }
    }
    return md;
}

}  // namespace staples
