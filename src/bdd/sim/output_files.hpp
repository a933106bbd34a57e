// SPDX-License-Identifier: MIT
// bdd/sim/output_files.hpp -- the harness's output files: written whole, all of a run's or none,
// and only over regular files.
//
// Every file is written to a temporary "<target>.tmp-<pid>-<n>" beside its target and renamed into
// place, so that a reader never sees a file cut mid-row. What can leave a temporary behind:
//   - an error in the run: the batch removes its temporaries (discard(), or its destructor);
//   - SIGINT, SIGTERM or SIGHUP (left at their default action by the caller): the handler this file
//     installs removes every live temporary, then dies of the signal as it would have;
//   - a file-size limit: SIGXFSZ is ignored, so the write fails with EFBIG and the batch discards;
//   - SIGKILL, a power cut: nothing runs; the next run that writes the same target removes the
//     temporaries of processes that no longer exist.
// Two runs never write the same target at once: a batch holds a lock on each target from its add()
// to its commit() or discard() -- a one-byte record lock (Linux: an open file description's), at an
// offset hashed from the target's name, on the file ".bdd-sim.lock" in the target's folder -- and an
// add() whose target another batch holds is refused (so a second writer fails before it writes,
// instead of mixing its files with the first's). Runs that write different files into one folder
// (shards) do not meet. The kernel releases the locks when the process ends, however it ends. What remains: commit()
// renames the targets one after another, so a crash between two renames leaves the set part old, part new.
#ifndef BDD_SIM_OUTPUT_FILES_HPP
#define BDD_SIM_OUTPUT_FILES_HPP

#include <cstddef>
#include <string>
#include <vector>

namespace bdd::sim {

/// Writes text to a file (an output_batch of one); false with a message on failure.
bool write_text_file(const std::string& path, const std::string& text, std::string& error);

/// A run's output files, all or nothing: add() writes each one's text to a temporary beside it,
/// commit() then moves every temporary into place. A failure in any add(), or a target that add() or
/// commit() finds it cannot replace (anything but a regular file or a symbolic link: a directory, a
/// device node, a FIFO, a socket), leaves every target as it was; so does a batch destroyed without
/// commit() (an error later in the run), which removes its temporaries. A batch is used from one
/// thread (the signal handler reads what it registers).
class output_batch {
 public:
  output_batch() = default;
  output_batch(const output_batch&) = delete;
  output_batch& operator=(const output_batch&) = delete;
  ~output_batch() {
    discard();
    unlock();
  }
  bool add(const std::string& path, const std::string& text, std::string& error);
  bool commit(std::string& error);
  void discard();
  /// The targets committed so far, in the order added.
  const std::vector<std::string>& committed() const { return committed_; }

 private:
  struct pending {
    std::string path, temporary;
    std::size_t signal_slot;  ///< where the signal handler finds the temporary (none if the table was full)
  };
  bool lock(const std::string& path, std::string& error);
  void unlock_one(const std::string& path);
  void unlock();
  std::vector<pending> pending_;
  std::vector<std::string> committed_;
  struct folder_lock {
    std::string folder;
    int fd;  ///< ".bdd-sim.lock" in the folder, open while this batch holds records in it
  };
  std::vector<folder_lock> locks_;
};

/// How many temporaries the signal handler can remove at once (more are left to the next run's sweep).
inline constexpr std::size_t max_signal_cleaned_temporaries = 64;

}  // namespace bdd::sim

#endif  // BDD_SIM_OUTPUT_FILES_HPP
