// SPDX-License-Identifier: MIT
#include "bdd/sim/output_files.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>

namespace bdd::sim {
namespace {

// The temporaries a signal handler removes. A handler may not allocate or take a lock, so this is a
// fixed table of paths, each published by an atomic state: the handler reads a path only once its
// state says it is complete, and an entry is released only after its file is renamed or removed (a
// handler that runs between the two unlinks a name that no longer exists, harmlessly: the name holds
// this process's pid, so no other file has it).
constexpr std::size_t max_path_bytes = 4096;  // PATH_MAX on Linux: open() refuses a longer name
constexpr std::size_t no_slot = max_signal_cleaned_temporaries;
enum slot_state : int { slot_free = 0, slot_writing = 1, slot_live = 2 };
struct signal_slot {
  std::atomic<int> state{slot_free};
  char path[max_path_bytes];
};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads the states without a lock");
std::array<signal_slot, max_signal_cleaned_temporaries> signal_slots;

extern "C" void remove_temporaries_and_die(int signal_number) {
  for (auto& slot : signal_slots) {
    if (slot.state.load(std::memory_order_acquire) == slot_live) ::unlink(slot.path);
  }
  // Die of the signal as the default action would: the parent sees the same status.
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}

// Installed once, for the signals that end a run by default. A signal the caller ignores (nohup) or
// handles itself is left as it is.
void install_signal_cleanup() {
  static const bool installed = [] {
    for (int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction old {};
      if (::sigaction(signal_number, nullptr, &old) != 0 || old.sa_handler != SIG_DFL) continue;
      struct sigaction cleanup {};
      cleanup.sa_handler = remove_temporaries_and_die;
      ::sigemptyset(&cleanup.sa_mask);
      ::sigaction(signal_number, &cleanup, nullptr);
    }
    return true;
  }();
  (void)installed;
}

std::size_t register_temporary(const std::string& temporary) {
  install_signal_cleanup();
  if (temporary.size() >= max_path_bytes) return no_slot;
  for (std::size_t i = 0; i < signal_slots.size(); ++i) {
    int expected = slot_free;
    if (!signal_slots[i].state.compare_exchange_strong(expected, slot_writing, std::memory_order_acquire)) continue;
    std::memcpy(signal_slots[i].path, temporary.c_str(), temporary.size() + 1);
    signal_slots[i].state.store(slot_live, std::memory_order_release);
    return i;
  }
  return no_slot;  // full: the next run's sweep removes what a signal leaves
}

void release_temporary(std::size_t slot) {
  if (slot != no_slot) signal_slots[slot].state.store(slot_free, std::memory_order_release);
}

// Temporaries are named "<target>.tmp-<pid>-<n>": beside their target, and telling which process
// wrote them, so that a run killed before it could remove its own (SIGKILL, a power cut) leaves
// files that a later run writing the same target recognises and removes.
constexpr const char* temporary_infix = ".tmp-";

// Removes "<target>.tmp-<pid>-<n>" files of processes that no longer run. Only regular files of
// exactly that form: anything else in the folder, or a temporary of a live run, stays.
void remove_stale_temporaries(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  const std::string folder = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const std::string prefix = (slash == std::string::npos ? path : path.substr(slash + 1)) + temporary_infix;
  DIR* dir = ::opendir(folder.c_str());
  if (dir == nullptr) return;
  while (const dirent* entry = ::readdir(dir)) {
    const std::string name = entry->d_name;
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = name.substr(prefix.size());  // "<pid>-<n>"
    const std::size_t dash = rest.find('-');
    if (dash == std::string::npos || dash == 0 || dash + 1 == rest.size() || dash > 10 ||
        rest.find_first_not_of("0123456789-") != std::string::npos || rest.find('-', dash + 1) != std::string::npos) {
      continue;
    }
    const long pid = std::strtol(rest.substr(0, dash).c_str(), nullptr, 10);
    if (pid <= 0 || pid == static_cast<long>(::getpid())) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive, or not ours to judge
    const std::string stale = (slash == std::string::npos ? std::string() : path.substr(0, slash + 1)) + name;
    struct stat st {};
    if (::lstat(stale.c_str(), &st) == 0 && S_ISREG(st.st_mode)) ::unlink(stale.c_str());
  }
  ::closedir(dir);
}

// What a file may replace: nothing (it is created), a regular file, or a symbolic link (replaced,
// not followed). A directory, a device node, a FIFO or a socket at the path is refused: renaming
// over /dev/null as root would replace the system's device with a text file.
bool replaceable(const std::string& path, std::string& error) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return true;  // absent: created
  if (S_ISREG(st.st_mode) || S_ISLNK(st.st_mode)) return true;
  const char* what = S_ISDIR(st.st_mode)    ? "a directory is in the way"
                     : S_ISCHR(st.st_mode)  ? "it is a character device, not a regular file"
                     : S_ISBLK(st.st_mode)  ? "it is a block device, not a regular file"
                     : S_ISFIFO(st.st_mode) ? "it is a FIFO, not a regular file"
                     : S_ISSOCK(st.st_mode) ? "it is a socket, not a regular file"
                                            : "it is not a regular file";
  error = path + ": cannot replace (" + what + ")";
  return false;
}

// The whole text goes to a new file next to the target (O_EXCL | O_NOFOLLOW: never through a link
// someone placed there), which then replaces the target in one rename: a full disk or a crash
// leaves the old file or the new one, never a file cut mid-row, and a symbolic link at `path` is
// replaced, not followed. A write past a file-size limit fails with EFBIG (SIGXFSZ is ignored, so
// that the limit does not kill the run before it removes the temporary).
bool write_temporary(const std::string& path, const std::string& text, std::string& temporary, std::size_t& slot,
                     std::string& error) {
  static unsigned sequence = 0;  // distinct temporaries for one path added twice
  static const bool limit_is_an_error = std::signal(SIGXFSZ, SIG_IGN) != SIG_ERR;
  (void)limit_is_an_error;
  if (!replaceable(path, error)) return false;
  remove_stale_temporaries(path);
  temporary = path + temporary_infix + std::to_string(static_cast<long>(::getpid())) + "-" + std::to_string(sequence++);
  // Registered before the file exists, so that no instant has it on disk and unknown to the handler.
  slot = register_temporary(temporary);
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int open_errno = errno;
    release_temporary(slot);
    error = path + ": cannot open for writing (" + std::strerror(open_errno) + ")";
    return false;
  }
  const char* next = text.data();
  std::size_t unwritten = text.size();
  bool ok = true;
  int saved_errno = 0;
  while (unwritten > 0) {
    const ssize_t n = ::write(fd, next, unwritten);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      saved_errno = n < 0 ? errno : ENOSPC;
      ok = false;
      break;
    }
    next += n;
    unwritten -= static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0 && ok) {
    saved_errno = errno;
    ok = false;
  }
  if (!ok) {
    ::unlink(temporary.c_str());
    release_temporary(slot);
    error = path + ": write failed (" + std::strerror(saved_errno) + ")";
    return false;
  }
  return true;
}

}  // namespace

bool write_text_file(const std::string& path, const std::string& text, std::string& error) {
  output_batch one;
  return one.add(path, text, error) && one.commit(error);
}

namespace {
// FNV-1a over the target's file name: a stable offset, whatever the build (std::hash may differ
// between two bdd-sim binaries writing one folder), within off_t's positive range.
off_t lock_offset(const std::string& name) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (const char c : name) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001B3ull;
  return static_cast<off_t>(h >> 2);
}
}  // namespace

// A one-byte write lock at the target's offset in its folder's lock file, for this batch's life.
bool output_batch::lock(const std::string& path, std::string& error) {
  const std::size_t slash = path.find_last_of('/');
  const std::string folder = slash == std::string::npos ? "." : path.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  int fd = -1;
  for (const auto& l : locks_) {
    if (l.folder == folder) fd = l.fd;
  }
  if (fd < 0) {
    fd = ::open((folder + "/.bdd-sim.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0) {
      error = path + ": cannot open its folder's .bdd-sim.lock (" + std::strerror(errno) + ")";
      return false;
    }
    locks_.push_back({folder, fd});
  }
  struct flock record {};
  record.l_type = F_WRLCK;
  record.l_whence = SEEK_SET;
  record.l_start = lock_offset(name);
  record.l_len = 1;
  // An open file description's lock (Linux): held by this batch's descriptor alone, so that it
  // conflicts with another batch of this process too, and closing another descriptor of the file
  // (another batch's) does not release it. Elsewhere a process's POSIX record lock.
#ifdef F_OFD_SETLK
  constexpr int set_lock = F_OFD_SETLK;
#else
  constexpr int set_lock = F_SETLK;
#endif
  if (::fcntl(fd, set_lock, &record) != 0) {
    error =
        path + ((errno == EACCES || errno == EAGAIN) ? ": another run is writing it (two writers would mix their files)"
                                                     : ": cannot lock it (" + std::string(std::strerror(errno)) + ")");
    return false;
  }
  return true;
}

// Lets go of one target's record (its folder's lock file stays open for the batch's other targets).
void output_batch::unlock_one(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::string folder = slash == std::string::npos ? "." : path.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  for (const auto& l : locks_) {
    if (l.folder != folder) continue;
    struct flock record {};
    record.l_type = F_UNLCK;
    record.l_whence = SEEK_SET;
    record.l_start = lock_offset(name);
    record.l_len = 1;
#ifdef F_OFD_SETLK
    (void)::fcntl(l.fd, F_OFD_SETLK, &record);
#else
    (void)::fcntl(l.fd, F_SETLK, &record);
#endif
  }
}

// Closing a lock file releases every record this process holds in it.
void output_batch::unlock() {
  for (const auto& l : locks_) ::close(l.fd);
  locks_.clear();
}

bool output_batch::add(const std::string& path, const std::string& text, std::string& error) {
  // A target this batch already holds (a second add() of it) stays held whatever this one does; one
  // newly locked is let go again if its temporary cannot be written, so that a refused add() holds
  // nothing.
  bool held_before = false;
  for (const auto& p : pending_) held_before = held_before || p.path == path;
  if (!lock(path, error)) return false;
  std::string temporary;
  std::size_t slot = no_slot;
  if (!write_temporary(path, text, temporary, slot, error)) {
    if (!held_before) unlock_one(path);
    return false;
  }
  pending_.push_back({path, temporary, slot});
  return true;
}

bool output_batch::commit(std::string& error) {
  for (const auto& p : pending_) {
    if (!replaceable(p.path, error)) {
      discard();
      return false;
    }
  }
  for (std::size_t i = 0; i < pending_.size(); ++i) {
    if (::rename(pending_[i].temporary.c_str(), pending_[i].path.c_str()) != 0) {
      error = pending_[i].path + ": cannot replace (" + std::strerror(errno) + ")";
      pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(i));
      discard();
      return false;
    }
    release_temporary(pending_[i].signal_slot);
    committed_.push_back(pending_[i].path);
  }
  pending_.clear();
  unlock();
  return true;
}

void output_batch::discard() {
  for (const auto& p : pending_) {
    ::unlink(p.temporary.c_str());
    release_temporary(p.signal_slot);
  }
  pending_.clear();
  unlock();
}

}  // namespace bdd::sim
