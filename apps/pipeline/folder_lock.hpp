#pragma once
/// \file
/// One writer per output folder. `bodytwin run` (and each subject of a
/// batch) holds an exclusive advisory lock (flock(2)) on OUTDIR/.bodytwin.lock
/// while it writes there, so two runs on one folder cannot interleave their
/// step folders and manifests: the second refuses in one line. The kernel
/// releases the lock when the process ends, killed or not, so a stale lock
/// file never blocks a later run. The file stays empty: two runs of the same
/// inputs leave identical folders.

#include <string>

namespace bodytwin::pipeline {

class FolderLock {
 public:
  /// Locks `dir` (which must exist) or throws InputError naming the folder
  /// and what to do.
  explicit FolderLock(const std::string& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  /// The lock file's name inside the folder.
  static constexpr const char* kFileName = ".bodytwin.lock";

 private:
  int fd_ = -1;
};

}  // namespace bodytwin::pipeline
