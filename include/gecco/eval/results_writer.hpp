#pragma once
// The writer of a run's trials.jsonl while the run goes: appends as trials finish, resumes an
// interrupted file, one writer per folder. The file itself is described in results_file.hpp.
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "gecco/core/unique_fd.hpp"
#include "gecco/eval/results_file.hpp"

namespace gecco::eval {

/// Appends trials to `<dir>/trials.jsonl` as they finish. Thread-safe: append() may be called from
/// any worker thread; each record is one write(2) of one line followed by a flush to the kernel
/// (and fsync when asked), so a kill keeps every record append() returned from.
///
/// One writer per folder: the constructor takes an exclusive flock on `<dir>/run.lock` and keeps it
/// until the writer is destroyed (not at close(), so the sort and report after a run stay covered);
/// a second writer of the folder, in this process or another, is refused naming the holder's pid.
///
/// A failed write (a full disk: ENOSPC) takes back the part of the record it wrote, so the file still
/// ends with a whole record, and leaves the writer failed: that append and every later one throw the
/// same message, naming the file, the count of records it keeps and --resume. Test seam: the
/// environment variable GECCO_FAULT_DISK_BYTES=N makes the file act as if the disk filled at N bytes.
class ResultsWriter {
 public:
  /// Creates `dir` when needed, locks it, and opens the file before any work starts, so an
  /// unwritable or busy folder fails here with a message naming it.
  /// - resume = false: refuses a directory that already holds a non-empty trials.jsonl (nothing
  ///   written is ever overwritten); writes `header` as the first line.
  /// - resume = true: when the file exists, reads it, refuses it when its header and `header` may
  ///   not meet for a resume (eval::headerDifferences, HeaderUse::Resume: the error names the key),
  ///   cuts a truncated last line, and appends after the existing records (the file keeps its
  ///   original header). When it does not exist,
  ///   starts a new file as without resume.
  ResultsWriter(const std::filesystem::path& dir, RunHeader header, bool resume, bool fsync = false);
  ~ResultsWriter();
  ResultsWriter(const ResultsWriter&) = delete;
  ResultsWriter& operator=(const ResultsWriter&) = delete;

  /// Trials already in the file when it was opened (resume), and every trial appended since.
  bool isDone(const TrialId& id) const;
  /// The trials found in the file when it was opened with resume (file order).
  const std::vector<TrialResult>& resumed() const { return resumed_; }
  /// Their ids (what a resumed runner skips).
  const std::set<TrialId>& doneAtOpen() const { return done_at_open_; }
  const RunHeader& header() const { return header_; }
  const std::filesystem::path& path() const { return path_; }
  std::size_t written() const;  ///< records appended by this writer
  bool failed() const;          ///< a write failed; appends throw from then on

  /// Appends one record. Throws gecco::Error on a write failure (disk full, ...) or when the trial
  /// is already in the file (a runner bug that would double-count it).
  void append(const TrialResult& r);
  /// Flushes and closes the file; further appends throw. The lock stays until destruction.
  void close();

 private:
  void writeRecord(const std::string& data);  // caller holds mutex_ (or is the constructor)

  std::filesystem::path path_;
  RunHeader header_;
  bool fsync_ = false;
  std::uint64_t disk_limit_;  // GECCO_FAULT_DISK_BYTES, or no limit
  std::uint64_t size_ = 0;    // bytes of the file, all whole records
  UniqueFd lock_;
  UniqueFd fd_;
  std::string failure_;       // the first write failure's message
  mutable std::mutex mutex_;
  std::vector<TrialResult> resumed_;
  std::set<TrialId> done_at_open_;
  std::set<TrialId> done_;
  std::size_t written_ = 0;
};

}  // namespace gecco::eval
