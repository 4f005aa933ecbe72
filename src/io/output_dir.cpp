#include "output_dir.hpp"

#include "error.hpp"
#include "io.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace staples {
namespace fs = std::filesystem;

namespace {

// A manifest entry is safe to remove when it is a plain relative path inside DIR.
bool inside(const std::string& relative) {
    const fs::path p(relative);
    if (relative.empty() || p.is_absolute() || p.has_root_name()) return false;
    for (const auto& part : p)
        if (part == "..") return false;
    return true;
}

// The files of a run written by a staples older than the manifest: refused as another
// run's, removed by --overwrite.
const std::vector<std::string>& legacy_outputs() {
    static const std::vector<std::string> names = {"summary.json",     "checkpoint",  "measurements.csv",
                                                   "trajectory.xyz",   "final.xyz",   "last_good.xyz",
                                                   "observables.json", "samples.csv", "checkpoint.prev"};
    return names;
}

std::string describe(const RunIdentity& id) {
    return "scene " + id.scene + ", seed " + std::to_string(id.seed) + ", scene hash " + id.hash;
}

}  // namespace

void OutputSet::note(const fs::path& path) {
    const std::lock_guard<std::mutex> lock(mutex_);
    paths_.insert(path.lexically_normal().string());
}

std::vector<std::string> OutputSet::take(const fs::path& dir) {
    const std::lock_guard<std::mutex> lock(mutex_);
    const fs::path base = dir.lexically_normal();
    std::vector<std::string> out;
    for (auto it = paths_.begin(); it != paths_.end();) {
        const std::string rel = fs::path(*it).lexically_relative(base).string();
        if (!rel.empty() && rel != "." && inside(rel)) {
            out.push_back(rel);
            it = paths_.erase(it);
        } else {
            ++it;
        }
    }
    return out;
}

std::optional<Manifest> read_manifest(const fs::path& dir) {
    const fs::path path = dir / manifest_name;
    std::error_code ec;
    if (!fs::exists(path, ec)) return std::nullopt;
    const nlohmann::json j = nlohmann::json::parse(read_file(path), nullptr, false);
    auto bad = [&](const std::string& what) -> InputError {
        return InputError(located(path.string(), 0, "", "not a staples manifest (" + what + ")"));
    };
    if (!j.is_object()) throw bad("not a JSON object");
    Manifest m;
    try {
        m.version = j.value("version", "");
        m.identity.hash = j.at("scene_hash").get<std::string>();
        m.identity.seed = j.at("seed").get<std::uint64_t>();
        m.identity.scene = j.value("scene", "");
        m.complete = j.at("complete").get<bool>();
        m.files = j.at("files").get<std::vector<std::string>>();
        m.patterns = j.value("patterns", std::vector<std::string>{});
    } catch (const nlohmann::json::exception& e) {
        throw bad(e.what());
    }
    return m;
}

void write_manifest(const fs::path& dir, const Manifest& m) {
    nlohmann::json j;
    j["about"] = "files written by this run of staples; `staples run --overwrite` removes exactly these";
    j["version"] = m.version;
    j["scene"] = m.identity.scene;
    j["scene_hash"] = m.identity.hash;
    j["seed"] = m.identity.seed;
    j["complete"] = m.complete;
    std::vector<std::string> files = m.files;
    std::sort(files.begin(), files.end());
    files.erase(std::unique(files.begin(), files.end()), files.end());
    j["files"] = files;
    j["patterns"] = m.patterns;
    write_file_atomic(dir / manifest_name, j.dump(2) + "\n", true);
}

bool matches_pattern(const std::string& pattern, const std::string& name) {
    const std::string file = fs::path(pattern).filename().string();
    const auto percent = file.find('%');
    if (percent == std::string::npos) return false;
    auto d = file.find('d', percent);
    if (d == std::string::npos) return false;
    for (auto k = percent + 1; k < d; ++k)
        if (!std::isdigit(static_cast<unsigned char>(file[k]))) return false;
    const std::string prefix = file.substr(0, percent), suffix = file.substr(d + 1);
    if (name.size() <= prefix.size() + suffix.size()) return false;
    if (name.compare(0, prefix.size(), prefix) != 0) return false;
    if (name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) return false;
    const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    if (digits.front() == '-')
        return digits.size() > 1 && digits.find_first_not_of("0123456789", 1) == std::string::npos;
    return digits.find_first_not_of("0123456789") == std::string::npos;
}

long remove_run_files(const fs::path& dir, const Manifest& m, const std::vector<std::string>& keep,
                      const std::vector<std::string>& keep_patterns) {
    long removed = 0;
    std::set<fs::path> parents;
    std::set<fs::path> kept, kept_dirs;
    for (const std::string& k : keep) {
        kept.insert((dir / k).lexically_normal());
        kept_dirs.insert((dir / k).lexically_normal().parent_path());
    }
    for (const std::string& k : keep_patterns) kept_dirs.insert((dir / k).lexically_normal().parent_path());
    auto remove_file = [&](const fs::path& p) {
        std::error_code ec;
        if (kept.count(p.lexically_normal())) return;
        if (!fs::is_regular_file(fs::symlink_status(p, ec))) return;
        if (fs::remove(p, ec)) {
            ++removed;
            parents.insert(p.parent_path());
        }
    };
    for (const std::string& f : m.files) {
        if (!inside(f)) continue;
        remove_file(dir / f);
        remove_file(dir / (f + ".tmp"));  // a write cut short
    }
    for (const std::string& pattern : m.patterns) {
        if (!inside(pattern)) continue;
        const fs::path folder = (dir / pattern).parent_path();
        std::error_code ec;
        if (!fs::is_directory(folder, ec)) continue;
        std::vector<fs::path> matches;
        for (const auto& entry : fs::directory_iterator(folder, ec))
            if (matches_pattern(pattern, entry.path().filename().string()) ||
                matches_pattern(pattern + ".tmp", entry.path().filename().string()))
                matches.push_back(entry.path());
        for (const auto& p : matches) remove_file(p);
    }
    // Directories the run made and left empty now (frames/), up to DIR itself.
    const fs::path top = dir.lexically_normal();
    for (fs::path p : parents) {
        std::error_code ec;
        while (!p.empty() && p.lexically_normal() != top && !kept_dirs.count(p.lexically_normal()) &&
               fs::is_directory(p, ec) && fs::is_empty(p, ec)) {
            fs::remove(p, ec);
            p = p.parent_path();
        }
    }
    std::error_code ec;
    if (fs::remove(dir / manifest_name, ec)) ++removed;
    return removed;
}

ClaimResult claim_output_dir(const fs::path& dir, const RunIdentity& id, bool overwrite, const std::string& key) {
    std::error_code ec;
    const std::string where = dir.string();
    auto fail = [&](const std::string& message) { throw InputError(located(key, 0, "", where + ": " + message)); };
    if (!fs::exists(dir, ec)) {
        // It will be created: its nearest existing ancestor must be a writable directory.
        fs::path up = dir.has_parent_path() ? dir.parent_path() : fs::path(".");
        while (!up.empty() && !fs::exists(up, ec)) up = up.parent_path();
        if (up.empty()) up = ".";
        if (!fs::is_directory(up, ec)) fail("cannot be created: " + up.string() + " is not a directory");
        if (::access(up.c_str(), W_OK | X_OK) != 0) fail("cannot be created in " + up.string() + ": " + os_reason());
        return {};
    }
    if (!fs::is_directory(dir, ec)) fail("exists and is not a directory");
    if (::access(dir.c_str(), W_OK | X_OK) != 0) fail("cannot write there: " + os_reason());

    if (const std::optional<Manifest> m = read_manifest(dir)) {
        const bool same = m->identity.hash == id.hash && m->identity.seed == id.seed;
        if (overwrite) return {Claim::fresh, m};
        if (same && m->complete) return {Claim::same_complete, std::nullopt};
        // Stopped before its first checkpoint: there is nothing to resume, so it starts
        // again (its files removed first).
        if (same && !fs::exists(dir / "checkpoint", ec) && !fs::exists(dir / "checkpoint.prev", ec))
            return {Claim::fresh, m};
        if (same)
            fail("holds an unfinished run of this scene (seed " + std::to_string(id.seed) +
                 "); continue it with: staples run --resume " + where + " (or start it again with --overwrite)");
        fail("holds the outputs of another run (" + describe(m->identity) + "; this run: " + describe(id) +
             "); give another --out, or --overwrite to remove that run's files first");
    }
    std::vector<std::string> found;
    for (const std::string& name : legacy_outputs())
        if (fs::exists(dir / name, ec)) found.push_back(name);
    if (found.empty()) return {};
    if (!overwrite)
        fail("holds the outputs of an earlier run without a manifest (" + found.front() +
             (found.size() > 1 ? ", ..." : "") + "); give another --out, or --overwrite to remove them first");
    Manifest legacy;
    legacy.files = legacy_outputs();
    legacy.files.push_back("scene.toml");
    return {Claim::fresh, legacy};
}

namespace {

// An exclusive lock on the whole file: an open-file-description lock where the kernel has
// them (owned by the descriptor, so it is inherited by a child and not dropped by closing
// another descriptor of the file), else a classic process-owned fcntl lock.
bool try_lock(int fd) {
    struct flock fl {};
    fl.l_type = F_WRLCK;
    fl.l_whence = SEEK_SET;
    fl.l_start = 0;
    fl.l_len = 0;
#ifdef F_OFD_SETLK
    if (::fcntl(fd, F_OFD_SETLK, &fl) == 0) return true;
    if (errno != EINVAL) return false;
    fl = {};
    fl.l_type = F_WRLCK;
    fl.l_whence = SEEK_SET;
#endif
    return ::fcntl(fd, F_SETLK, &fl) == 0;
}

std::string holder_of(int fd) {
    char buf[512];
    const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
    if (n <= 0) return "its pid and host not yet written";
    const nlohmann::json j = nlohmann::json::parse(std::string(buf, static_cast<std::size_t>(n)), nullptr, false);
    if (!j.is_object()) return "its pid and host unreadable";
    std::string who = "pid " + (j.contains("pid") ? j["pid"].dump() : std::string("?"));
    who += " on host " + j.value("host", std::string("?"));
    return who;
}

bool same_file(int fd, const fs::path& path) {
    struct stat a {
    }, b{};
    if (::fstat(fd, &a) != 0 || ::stat(path.c_str(), &b) != 0) return false;
    return a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

}  // namespace

DirLock::DirLock(DirLock&& o) noexcept : fd_(o.fd_), inherited_(o.inherited_), dir_(std::move(o.dir_)) { o.fd_ = -1; }

DirLock& DirLock::operator=(DirLock&& o) noexcept {
    if (this != &o) {
        release();
        fd_ = o.fd_;
        inherited_ = o.inherited_;
        dir_ = std::move(o.dir_);
        o.fd_ = -1;
    }
    return *this;
}

DirLock::~DirLock() { release(); }

void DirLock::release() {
    if (fd_ < 0) return;
    // Removed while still held, and only if it is still this lock's file: a process that
    // opened it meanwhile finds, once it has the lock, that the name is gone, and retries.
    if (!inherited_ && same_file(fd_, dir_ / lock_name)) ::unlink((dir_ / lock_name).c_str());
    ::close(fd_);
    fd_ = -1;
}

DirLock DirLock::acquire(const fs::path& dir, const std::string& key) {
    const fs::path path = dir / lock_name;
    DirLock lock;
    lock.dir_ = dir;
    if (const char* env = std::getenv(lock_fd_env)) {
        char* end = nullptr;
        const long fd = std::strtol(env, &end, 10);
        if (end != env && *end == 0 && fd >= 0 && fd < 1 << 20 && same_file(static_cast<int>(fd), path)) {
            ::unsetenv(lock_fd_env);
            ::fcntl(static_cast<int>(fd), F_SETFD, FD_CLOEXEC);
            lock.fd_ = static_cast<int>(fd);
            lock.inherited_ = true;
            return lock;
        }
    }
    for (int attempt = 0;; ++attempt) {
        const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        if (fd < 0)
            throw InputError(located(
                key, 0, "", dir.string() + ": cannot open its lock file " + path.string() + ": " + os_reason()));
        if (!try_lock(fd)) {
            const int err = errno;
            const std::string who = holder_of(fd);
            ::close(fd);
            if (err == EAGAIN || err == EACCES)
                throw DirLocked(located(
                    key, 0, "",
                    dir.string() + ": another staples is writing there (" + who + "); wait for it to end or stop it"));
            errno = err;
            throw InputError(located(key, 0, "",
                                     dir.string() + ": cannot lock " + path.string() + ": " + os_reason() +
                                         " (docs/sweeps.md: file systems without locks)"));
        }
        // The previous holder may have removed the name between our open and our lock.
        if (!same_file(fd, path)) {
            ::close(fd);
            if (attempt > 100) throw InputError(located(key, 0, "", dir.string() + ": its lock file keeps changing"));
            continue;
        }
        char host[256] = "?";
        if (::gethostname(host, sizeof host - 1) != 0) std::strcpy(host, "?");
        host[sizeof host - 1] = 0;
        const std::string text =
            nlohmann::json({{"pid", static_cast<long>(::getpid())}, {"host", std::string(host)}}).dump() + "\n";
        if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size())) {
            // The lock holds all the same; only the message of a refused writer is poorer.
        }
        lock.fd_ = fd;
        return lock;
    }
}

}  // namespace staples
