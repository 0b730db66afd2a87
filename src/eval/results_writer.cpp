// The writer of a run's trials.jsonl while the run goes (results_file.hpp describes the file).
#include "gecco/eval/results_writer.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>

#include "gecco/core/error.hpp"
#include "gecco/core/log.hpp"
#include "gecco/eval/header_check.hpp"
#include "run_folder.hpp"

namespace fs = std::filesystem;

namespace gecco::eval {

namespace {

// Fault injection (tests and docs/reliability.md): GECCO_FAULT_DISK_BYTES=N makes the results file
// behave as if the disk were full once it holds N bytes: the write that crosses N writes what fits
// and then fails with ENOSPC, as write(2) does on a full disk.
std::uint64_t faultDiskLimit() {
  const char* v = std::getenv("GECCO_FAULT_DISK_BYTES");
  if (!v || !*v) return std::numeric_limits<std::uint64_t>::max();
  char* end = nullptr;
  const unsigned long long n = std::strtoull(v, &end, 10);
  if (*end != '\0') throw Error("GECCO_FAULT_DISK_BYTES='" + std::string(v) + "': expected a byte count");
  return n;
}

}  // namespace

ResultsWriter::ResultsWriter(const fs::path& dir, RunHeader header, bool resume, bool fsync)
    : path_(dir / kTrialsFileName), header_(std::move(header)), fsync_(fsync), disk_limit_(faultDiskLimit()) {
  if (header_.terrains.empty() || header_.policies.empty())
    throw Error("results header for '" + path_.string() + "' lists no terrains or no policies");
  if (header_.created.empty()) header_.created = utcNowIso8601();
  prepareRunDirectory(dir);
  // Before the file is read or cut: a live writer's last line may look cut short.
  lock_ = lockRunDirectory(dir);

  std::error_code ec;
  const bool exists = fs::exists(path_, ec) && fs::file_size(path_, ec) > 0;
  bool need_newline = false;
  if (exists && !resume)
    throw Error("'" + path_.string() + "' already holds results; pass --resume to continue that run, "
                "or choose another output folder");
  if (exists) {
    ResultsFile rf = readResults(path_);
    const RunHeader& old = rf.header;
    if (const auto d = refusal(headerDifferences(old, header_, HeaderUse::Resume)))
      throw Error("cannot resume '" + path_.string() + "': it was written with " + d->what + " '" + d->first +
                  "', this run has '" + d->second + "'; use a new output folder");
    header_ = old;
    resumed_ = std::move(rf.trials);
    for (const auto& t : resumed_) done_at_open_.insert(TrialId::of(t));
    done_ = done_at_open_;
    // Cut a record left half-written by a kill, so the next record starts on its own line.
    if (rf.truncated_tail) {
      fs::resize_file(path_, rf.valid_bytes, ec);
      if (ec) throw Error("cannot cut the interrupted last line of '" + path_.string() + "': " + ec.message());
      log::info("{}: removed the interrupted last line; resuming after {} trials", path_.string(),
                resumed_.size());
    }
    // A last record complete but without its newline (killed between the two) needs one.
    std::ifstream in(path_, std::ios::binary);
    in.seekg(-1, std::ios::end);
    need_newline = in.get() != '\n';
  }

  fd_ = UniqueFd(::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644));
  if (!fd_) throw Error("cannot write results file '" + path_.string() + "': " + std::strerror(errno));
  if (!exists && ::ftruncate(fd_.get(), 0) != 0)
    throw Error(path_.string() + ": cannot truncate: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_.get(), &st) != 0) throw Error(path_.string() + ": cannot stat: " + std::strerror(errno));
  size_ = static_cast<std::uint64_t>(st.st_size);
  try {
    if (!exists) {
      writeRecord(headerToJson(header_) + "\n");
    } else if (need_newline) {
      writeRecord("\n");
    }
    if (fsync_) ::fsync(fd_.get());
  } catch (...) {
    fd_.reset();
    // A header that did not fit leaves no file that later looks like a foreign one.
    if (!exists) ::unlink(path_.c_str());
    throw;
  }
}

ResultsWriter::~ResultsWriter() {
  try {
    close();
  } catch (...) {
  }
}

bool ResultsWriter::isDone(const TrialId& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return done_.count(id) > 0;
}

std::size_t ResultsWriter::written() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return written_;
}

void ResultsWriter::writeRecord(const std::string& data) {
  if (!failure_.empty()) throw Error(failure_);
  const bool over = disk_limit_ - std::min(disk_limit_, size_) < data.size();
  try {
    if (over) {
      writeAll(fd_.get(), data.substr(0, std::size_t(disk_limit_ - std::min(disk_limit_, size_))), path_);
      throw Error(path_.string() + ": write failed: " + std::strerror(ENOSPC) + " (GECCO_FAULT_DISK_BYTES)");
    }
    writeAll(fd_.get(), data, path_);
  } catch (const Error& e) {
    // Take back the part of the record that did get written, so the file ends with its last whole
    // record; if even that fails, the reader still skips a cut-short last line.
    const bool cut = ::ftruncate(fd_.get(), static_cast<off_t>(size_)) == 0;
    const std::size_t kept = done_at_open_.size() + written_;
    failure_ = std::string(e.what()) + "; " + path_.string() + " keeps its " + std::to_string(kept) +
               " complete trial records" + (cut ? "" : " (and a cut-short last line, skipped when it is read)") +
               "; free space, then continue the run with --resume";
    throw Error(failure_);
  }
  size_ += data.size();
}

void ResultsWriter::append(const TrialResult& r) {
  const std::string line = trialToJson(r) + "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  if (!fd_) throw Error(path_.string() + ": results writer is closed");
  if (!failure_.empty()) throw Error(failure_);
  const TrialId id = TrialId::of(r);
  if (!done_.insert(id).second) throw Error(path_.string() + ": trial " + id.str() + " was already written");
  try {
    writeRecord(line);
  } catch (...) {
    done_.erase(id);
    throw;
  }
  if (fsync_ && ::fsync(fd_.get()) != 0) throw Error(path_.string() + ": fsync failed: " + std::strerror(errno));
  ++written_;
}

bool ResultsWriter::failed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return !failure_.empty();
}

void ResultsWriter::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!fd_) return;
  if (fsync_) ::fsync(fd_.get());
  if (fd_.close() != 0) throw Error(path_.string() + ": close failed: " + std::strerror(errno));
}

}  // namespace gecco::eval
