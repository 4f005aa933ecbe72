#pragma once
/// \file output_dir.hpp
/// An output directory belongs to one run. Every file a run writes into its directory is
/// noted in the run's own OutputSet; the run lists them in DIR/manifest.json together
/// with the run's identity (a hash of the scene as run and of its state file, and the
/// seed). A new run into a directory that holds another run's outputs is refused unless
/// it is given --overwrite, which first removes exactly the files the manifest lists (and
/// the numbered PNG frames of its patterns), so nothing stale stays behind.
///
/// One writer per directory: a run (and `staples sweep` for a point's directory) holds an
/// exclusive advisory lock on DIR/.lock (DirLock) from before its first write to its end.
/// The kernel drops the lock when the process dies, so a killed run never leaves a stale
/// lock; a second writer is refused with the holder's pid and host.

#include "error.hpp"

#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace staples {

/// The files one run has written (owned by the run, handed to everything that writes
/// for it: the writers, the frame sinks, write_file_atomic's and append_frame's noting
/// forms). Thread-safe; each path is kept once.
class OutputSet {
public:
    /// Records that `path` was written.
    void note(const std::filesystem::path& path);
    /// The noted paths that lie inside `dir`, relative to it, in order (and forgets them).
    std::vector<std::string> take(const std::filesystem::path& dir);

private:
    std::mutex mutex_;
    std::set<std::string> paths_;
};

/// What makes two runs the same run.
struct RunIdentity {
    std::string hash;        ///< FNV-1a-64 of the scene as run (after --set) and its state file
    std::uint64_t seed = 1;  ///< the scene's seed
    std::string scene;       ///< the scene file, for messages
};

/// DIR/manifest.json.
struct Manifest {
    std::string version;                ///< staples version that wrote it
    RunIdentity identity;               ///< the run it holds
    bool complete = false;              ///< the run finished
    std::vector<std::string> files;     ///< relative to DIR
    std::vector<std::string> patterns;  ///< numbered files ("frames/f_%05d.png"), relative to DIR
};

/// The manifest's file name in a run directory.
inline constexpr const char* manifest_name = "manifest.json";

/// Reads DIR/manifest.json; nullopt when there is none. Throws InputError when it is
/// not a manifest.
std::optional<Manifest> read_manifest(const std::filesystem::path& dir);

/// Writes DIR/manifest.json (atomically, fsync'd).
void write_manifest(const std::filesystem::path& dir, const Manifest& manifest);

/// What claim_output_dir found.
enum class Claim {
    fresh,          ///< nothing of another run is there (once `remove` is removed): the run may write
    same_complete,  ///< the same run, finished: nothing to do
};

/// claim_output_dir's answer: what it found, and the earlier run's files to remove
/// (with remove_run_files) before the run writes its first file.
struct ClaimResult {
    Claim claim = Claim::fresh;      ///< what the directory holds
    std::optional<Manifest> remove;  ///< the earlier run's files to remove; nullopt: none
};

/// Decides whether a run with `identity` may write into `dir`; writes and removes nothing
/// (the removals --overwrite asks for come back in `remove`). `key` names what gave the directory in messages
/// ("--out" or "output.dir"). Throws InputError (exit 1) when the directory holds another
/// run's outputs (or an unfinished run of this scene) and `overwrite` is false, or when
/// it cannot be created or written. An unfinished run of the same scene without any
/// checkpoint (killed before its first) cannot be resumed: its files are to be removed and
/// the run starts again.
ClaimResult claim_output_dir(const std::filesystem::path& dir, const RunIdentity& identity, bool overwrite,
                             const std::string& key);

/// Removes the files of the manifest in `dir` (only regular files inside `dir`), the
/// numbered files of its patterns, directories left empty by that, and the manifest;
/// keeps the files in `keep` and the directories holding them or the files of
/// `keep_patterns` (what the new run has already opened). Returns how many files were
/// removed.
long remove_run_files(const std::filesystem::path& dir, const Manifest& manifest,
                      const std::vector<std::string>& keep = {}, const std::vector<std::string>& keep_patterns = {});

/// The lock file in every run directory (never listed in a manifest, never another run's output).
inline constexpr const char* lock_name = ".lock";

/// The environment variable that hands a held DirLock to a child process: the number of
/// an inherited descriptor of DIR/.lock (the open file description holds the lock).
inline constexpr const char* lock_fd_env = "STAPLES_LOCK_FD";

/// Refusal because another live process holds a directory's lock (an InputError: exit 1).
class DirLocked : public InputError {
public:
    using InputError::InputError;  ///< InputError's constructors
};

/// An exclusive advisory lock on DIR/.lock: an open-file-description lock (fcntl
/// F_OFD_SETLK, Linux 3.15 and later; classic fcntl F_SETLK where the kernel has none),
/// released by the kernel when the process dies. The file holds the holder's pid and
/// host; it is removed when the lock is released normally (a killed holder leaves it
/// behind, harmless: nobody holds its lock).
class DirLock {
public:
    /// A lock that holds nothing.
    DirLock() = default;
    /// Not copyable: one owner per lock.
    DirLock(const DirLock&) = delete;
    /// Not copyable.
    DirLock& operator=(const DirLock&) = delete;
    /// Takes o's lock over (o holds nothing after).
    DirLock(DirLock&& o) noexcept;
    /// Releases this lock, then takes o's over.
    DirLock& operator=(DirLock&& o) noexcept;
    /// Releases the lock (release()).
    ~DirLock();

    /// Takes the lock of `dir` (an existing directory). When the environment's
    /// STAPLES_LOCK_FD names an inherited descriptor of this very DIR/.lock (a parent
    /// holding the lock started this process to write there), that lock is taken over
    /// instead. Throws DirLocked naming the holder's pid and host when another process
    /// holds it, InputError when the lock file cannot be made; `key` names what gave
    /// the directory in messages.
    static DirLock acquire(const std::filesystem::path& dir, const std::string& key);

    /// Whether it holds a lock.
    bool held() const { return fd_ >= 0; }
    /// The lock file's descriptor; -1 when none is held.
    int fd() const { return fd_; }
    /// The locked directory.
    const std::filesystem::path& dir() const { return dir_; }
    /// Drops the lock (and removes the lock file unless it was inherited).
    void release();

private:
    int fd_ = -1;                ///< DIR/.lock's descriptor; -1: none held
    bool inherited_ = false;     ///< taken over from a parent (STAPLES_LOCK_FD): its file is left in place
    std::filesystem::path dir_;  ///< the locked directory
};

/// Whether `name` is a file name of `pattern`'s numbering ("f_%05d.png" matches
/// "f_00012.png"); only the file name part of the pattern is compared.
bool matches_pattern(const std::string& pattern, const std::string& name);

}  // namespace staples
