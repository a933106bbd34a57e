// SPDX-License-Identifier: MIT
// tests/fuzz/fuzz_output.cpp -- libFuzzer target: the harness's output writer (bdd::sim::output_batch,
// write_text_file) against a model of what it promises, in a scratch folder whose paths the input
// turns into regular files, symbolic links, FIFOs, directories or nothing between the calls.
// Asserted after every operation: a target holds what the model says (its old text until a commit,
// then the last text added for it; a symbolic link is replaced, never followed, so the file it
// points to never changes); an add() or commit() refuses exactly the targets that are not regular
// files, links or absent, naming the path, and a refused commit moves nothing; a write of a target the
// live batch holds (from its add() to its commit or discard) is refused; the temporaries on
// disk are exactly the pending ones; a stale temporary of a dead process goes when its target is
// next written, and a file that only looks like one stays. After the input, none is left.
//   The folder: $BDD_FUZZ_OUTPUT_DIR, else /dev/shm (memory, fast), else /tmp; one per process.
#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <bdd/sim/output_files.hpp>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fuzz_input.hpp"

namespace {

namespace fs = std::filesystem;

enum class kind : std::uint8_t { absent, regular, link, fifo, directory };
constexpr std::size_t kinds = 5;

// The targets: four in the folder, one in a folder that does not exist (every write to it fails).
constexpr std::size_t targets = 5;
constexpr std::size_t unreachable = 4;
const std::array<const char*, targets> target_names = {"a.csv", "b.svg", "c.csv", "d.txt", "missing/e.csv"};

// A pid no process has (above Linux's largest pid_max, 2^22), and a name that only looks stale.
constexpr const char* dead_pid = "4194305";
constexpr const char* not_a_temporary_suffix = ".tmp-abc-1";

struct target_model {
  kind is = kind::absent;
  std::string text;    // a regular file's
  bool stale = false;  // a stale temporary of a dead process lies beside it
};

const std::string& folder() {
  static const std::string path = [] {
    const char* chosen = std::getenv("BDD_FUZZ_OUTPUT_DIR");
    std::string base = chosen != nullptr ? chosen : (fs::is_directory("/dev/shm") ? "/dev/shm" : "/tmp");
    std::string dir = base + "/bdd-fuzz-output-" + std::to_string(static_cast<long>(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
  }();
  return path;
}

std::string path_of(std::size_t t) { return folder() + "/" + target_names[t]; }
std::string outside() { return folder() + "/outside.txt"; }
const std::string outside_text = "outside\n";

// POSIX calls rather than streams and std::filesystem: they are most of an input's time.
std::string contents(const std::string& path) {
  std::string text;
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return text;
  char buffer[256];
  for (ssize_t n; (n = ::read(fd, buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<std::size_t>(n));
  ::close(fd);
  return text;
}

void write_plain(const std::string& path, const std::string& text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  FUZZ_CHECK(fd >= 0);
  FUZZ_CHECK(::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()));
  ::close(fd);
}

void remove_path(const std::string& path) {
  if (::unlink(path.c_str()) != 0 && errno == EISDIR) ::rmdir(path.c_str());
}

void make(std::size_t t, kind k, const std::string& text) {
  const std::string p = path_of(t);
  if (::unlink(p.c_str()) != 0) ::rmdir(p.c_str());  // the test's directories are empty
  switch (k) {
    case kind::absent:
      break;
    case kind::regular:
      write_plain(p, text);
      break;
    case kind::link:
      FUZZ_CHECK(::symlink("outside.txt", p.c_str()) == 0);
      break;
    case kind::fifo:
      FUZZ_CHECK(::mkfifo(p.c_str(), 0600) == 0);
      break;
    case kind::directory:
      FUZZ_CHECK(::mkdir(p.c_str(), 0700) == 0);
      break;
  }
}

bool replaceable(kind k) { return k == kind::absent || k == kind::regular || k == kind::link; }

// The folder's entries and their kinds, from one directory read (tmpfs and ext4 give the type).
struct entry {
  std::string name;
  kind is;
};
std::vector<entry> folder_entries() {
  std::vector<entry> entries;
  DIR* dir = ::opendir(folder().c_str());
  FUZZ_CHECK(dir != nullptr);
  while (const dirent* e = ::readdir(dir)) {
    std::string n = e->d_name;
    if (n == "." || n == ".." || n == ".bdd-sim.lock") continue;  // the writers' lock file stays by design
    unsigned char type = e->d_type;
    if (type == DT_UNKNOWN) {
      struct stat st {};
      FUZZ_CHECK(::lstat((folder() + "/" + n).c_str(), &st) == 0);
      type = S_ISREG(st.st_mode) ? DT_REG : S_ISLNK(st.st_mode) ? DT_LNK : S_ISFIFO(st.st_mode) ? DT_FIFO : DT_DIR;
    }
    FUZZ_CHECK(type == DT_REG || type == DT_LNK || type == DT_FIFO || type == DT_DIR);
    entries.push_back({std::move(n), type == DT_REG    ? kind::regular
                                     : type == DT_LNK  ? kind::link
                                     : type == DT_FIFO ? kind::fifo
                                                       : kind::directory});
  }
  ::closedir(dir);
  return entries;
}

bool exists(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0;
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

const std::string& own_infix() {
  static const std::string infix = ".tmp-" + std::to_string(static_cast<long>(::getpid())) + "-";
  return infix;
}

void check_disk(const std::array<target_model, targets>& model, std::size_t pending) {
  std::array<kind, targets> found{};  // absent unless listed
  std::array<bool, targets> stale{}, lookalike{};
  std::size_t temporaries = 0;
  for (const auto& e : folder_entries()) {
    if (e.name == "outside.txt") continue;
    FUZZ_CHECK(e.name != "missing");
    if (e.name.find(own_infix()) != std::string::npos) {
      FUZZ_CHECK(e.is == kind::regular);
      ++temporaries;
      continue;
    }
    bool known = false;
    for (std::size_t t = 0; t < unreachable; ++t) {
      const std::string n = target_names[t];
      if (e.name == n)
        found[t] = e.is;
      else if (e.name == n + ".tmp-" + dead_pid + "-0")
        stale[t] = true;
      else if (e.name == n + not_a_temporary_suffix)
        lookalike[t] = true;
      else
        continue;
      known = true;
    }
    FUZZ_CHECK(known);
  }
  FUZZ_CHECK(temporaries == pending);
  for (std::size_t t = 0; t < unreachable; ++t) {
    FUZZ_CHECK(found[t] == model[t].is && stale[t] == model[t].stale && lookalike[t]);
    if (model[t].is == kind::regular) FUZZ_CHECK(contents(path_of(t)) == model[t].text);
  }
  FUZZ_CHECK(contents(outside()) == outside_text);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::input in(data, size);
  // The starting state: each target of a kind the input picks; outside.txt is what links point at.
  for (const auto& e : folder_entries()) {
    if (e.name.find(not_a_temporary_suffix) == std::string::npos) remove_path(folder() + "/" + e.name);
  }
  write_plain(outside(), outside_text);
  std::array<target_model, targets> model{};
  for (std::size_t t = 0; t < unreachable; ++t) {
    model[t].is = static_cast<kind>(in.byte() % kinds);
    model[t].text = model[t].is == kind::regular ? "old " + std::to_string(t) + "\n" : "";
    make(t, model[t].is, model[t].text);
    if (!exists(path_of(t) + not_a_temporary_suffix)) write_plain(path_of(t) + not_a_temporary_suffix, "keep\n");
  }

  std::optional<bdd::sim::output_batch> batch;
  batch.emplace();
  struct added {
    std::size_t target;
    std::string text;
  };
  std::vector<added> pending;
  // The targets the live batch holds locked: from its add() to its commit() or discard(). Another
  // writer of one of them (write_text_file, a batch of its own) is refused, before it sweeps or writes.
  std::array<bool, targets> held{};
  for (int step = 0; step < 24 && !in.empty(); ++step) {
    const std::uint8_t op = in.byte() % 6;
    const std::size_t t = in.byte() % targets;
    std::string error;
    if (op == 0 || op == 1) {  // add(), or write_text_file() (an add() and a commit() of its own)
      std::string text(in.byte() % 48, '\0');
      for (char& c : text) c = static_cast<char>(in.byte());
      const bool ok =
          op == 0 ? batch->add(path_of(t), text, error) : bdd::sim::write_text_file(path_of(t), text, error);
      const bool can = t != unreachable && replaceable(model[t].is) && !(op == 1 && held[t]);
      FUZZ_CHECK(ok == can);
      if (!ok) FUZZ_CHECK(starts_with(error, path_of(t)) && error.size() < path_of(t).size() + 80);
      if (can) model[t].stale = false;  // swept before writing
      if (ok && op == 0) {
        pending.push_back({t, text});
        held[t] = true;
      }
      if (ok && op == 1) model[t] = {kind::regular, text, false};
    } else if (op == 2) {  // commit(): every pending target checked, then every rename, or none
      const bool can = [&] {
        for (const auto& p : pending) {
          if (!replaceable(model[p.target].is)) return false;
        }
        return true;
      }();
      const bool ok = batch->commit(error);
      FUZZ_CHECK(ok == can);
      if (ok) {
        for (const auto& p : pending) model[p.target] = {kind::regular, p.text, model[p.target].stale};
      } else {
        FUZZ_CHECK(!error.empty() && starts_with(error, folder()));
      }
      pending.clear();
      held = {};
    } else if (op == 3) {  // discard()
      batch->discard();
      pending.clear();
      held = {};
    } else if (op == 4 && t != unreachable) {  // another program turns a target into something else
      const kind k = static_cast<kind>(in.byte() % kinds);
      model[t].is = k;
      model[t].text = k == kind::regular ? "changed\n" : "";
      make(t, k, model[t].text);
    } else if (op == 5 && t != unreachable) {  // a run that died without cleaning up
      write_plain(path_of(t) + ".tmp-" + dead_pid + "-0", "stale\n");
      model[t].stale = true;
    }
    check_disk(model, pending.size());
  }
  batch.reset();  // destroyed without a commit: its temporaries go
  check_disk(model, 0);
  return 0;
}
