#pragma once
// Writes a file through a temporary beside the target, renamed into place on commit(), so a
// reader never sees a half-written output and a failed write leaves nothing behind.

#include <fstream>
#include <string>

namespace lidar_refine {

class AtomicFile {
  public:
    /// Opens `<target>.tmp-<pid>` for binary writing; throws IoError if that fails.
    explicit AtomicFile(std::string target);
    /// Removes the temporary if commit() was not reached.
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    std::ofstream& stream() { return stream_; }
    /// Flushes, checks every write succeeded, and renames the temporary onto the target.
    void commit();

  private:
    int pending_slot_ = -1;  // where remove_pending_temporaries() finds the temporary
    std::string target_;
    std::string temporary_;
    std::ofstream stream_;
    bool committed_ = false;
};

}  // namespace lidar_refine
