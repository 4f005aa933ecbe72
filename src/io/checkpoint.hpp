#pragma once
/// \file checkpoint.hpp
/// Checkpoints of a run (`staples run` writes DIR/checkpoint; `staples run --resume DIR`
/// continues from it) and the text primitives the samplers use to save themselves.
///
/// A checkpoint is a text file of whitespace-separated tokens, written to a temporary
/// file and renamed into place. Every double is a C99 hexfloat ("%a", e.g. 0x1.47ae147ae147bp-6,
/// or inf / -inf / nan), so it reloads bit for bit. The layout, in order:
///
///     staples-checkpoint 4            (3, 2, 1: older layouts, read for `complete` only)
///     version <git describe>          scene_hash <FNV-1a-64 of DIR/scene.toml, 16 hex>
///     complete <0|1>                  (1: the run finished; resuming does nothing)
///     stage <k> <n>                   (n steps of stage k done; n = 0: stage k not begun)
///     flow <t0> <L0> <strain0>        (stage k's anchor; meaningful when n > 0)
///     durations <count> <T_0> ...     (stage lengths fixed when the run began)
///     steps <total steps> evaluations <force evaluations so far>
///     integrator <method> <count> <values...>   (heun_adaptive: next step size, last error)
///     shape <A> <drag>
///     state <N> <L> <strain> <time>, then N lines <x> <y> <theta unwrapped>
///     list <built> <rebuilds> <L> <strain> <N>, then N lines <x> <y> <theta>: the
///           configuration the neighbour list was built from, so that it is rebuilt
///           identically (same pairs, same rebuild schedule, same `rebuilds` column)
///     writers <count> { writer <name> <the writer's own tokens> end-writer } ...
///           (writer.hpp: each writer's save(), its trigger's grid and the lengths of
///           the files it appends to included; they are truncated back on resume)
///     end
///     checksum <FNV-1a-64 of every byte before this line, 16 hex>
///
/// A truncated or altered checkpoint fails the checksum and is refused. The run keeps the
/// checkpoint before the current one as `checkpoint.prev` (`--resume DIR --from-previous`).

#include "checkpoint_info.hpp"
#include "state.hpp"

#include <cstdint>
#include <filesystem>
#include <istream>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace staples {

/// Token writers and readers for checkpoints. Writers put a space before each token;
/// readers throw InputError("checkpoint: ...") on a missing or malformed token and never
/// allocate more than the input holds.
namespace ckpt {
void put(std::ostream& out, double x);
void put(std::ostream& out, long long x);
inline void put(std::ostream& out, long x) { put(out, static_cast<long long>(x)); }
inline void put(std::ostream& out, int x) { put(out, static_cast<long long>(x)); }
inline void put(std::ostream& out, bool x) { put(out, static_cast<long long>(x ? 1 : 0)); }
void put(std::ostream& out, const std::string& word);  ///< a word without whitespace
void put(std::ostream& out, const std::vector<double>& v);
void put(std::ostream& out, const std::vector<long>& v);
void put(std::ostream& out, const std::vector<std::vector<double>>& v);

std::string word(std::istream& in);
void expect(std::istream& in, const std::string& w);
double real(std::istream& in);
long long integer(std::istream& in, long long lo, long long hi);
void get(std::istream& in, double& x);
void get(std::istream& in, long& x);
void get(std::istream& in, int& x);
void get(std::istream& in, bool& x);
void get(std::istream& in, std::vector<double>& v);
void get(std::istream& in, std::vector<long>& v);
void get(std::istream& in, std::vector<std::vector<double>>& v);
}  // namespace ckpt

/// Everything a run needs to continue where it stopped (see the file comment).
struct Checkpoint {
    std::string version;
    std::string scene_hash;
    bool complete = false;
    long long stage = 0;
    long long step = 0;
    double flow_t0 = 0.0, flow_L0 = 0.0, flow_strain0 = 0.0;
    std::vector<double> durations;
    long long steps = 0;
    long long evaluations = 0;
    long long format = 4;  ///< older formats are read, not resumed
    std::string method;
    std::vector<double> integrator;
    State state;
    bool list_built = false;
    long long list_rebuilds = 0;
    double list_L = 0.0, list_strain = 0.0;
    std::vector<Eigen::Vector2d> list_position;
    std::vector<double> list_theta;
    /// Each writer's name and tokens, as it wrote them (writer.hpp).
    std::vector<std::pair<std::string, std::string>> writers;
};

/// The checkpoint as text.
std::string format_checkpoint(const Checkpoint& c);
/// Parses a checkpoint; throws InputError naming `name` on anything malformed or damaged.
Checkpoint parse_checkpoint(const std::string& text, const std::string& name);

}  // namespace staples
