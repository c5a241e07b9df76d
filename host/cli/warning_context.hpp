#pragma once
// Which file a warning is about. The library's warnings name what they can (a path, a stage),
// but the command line's log sink is one for the process; a batch refining several files, maybe
// at once, sets the file for the thread that refines it, and the sink puts it in front.

#include <string>

namespace lidar_refine::cli {

/// The calling thread's context for warnings ("" when none).
const std::string& warning_context();

/// Sets the calling thread's warning context until destroyed (then the previous one again).
class ScopedWarningContext {
  public:
    explicit ScopedWarningContext(std::string context);
    ~ScopedWarningContext();
    ScopedWarningContext(const ScopedWarningContext&) = delete;
    ScopedWarningContext& operator=(const ScopedWarningContext&) = delete;

  private:
    std::string previous_;
};

}  // namespace lidar_refine::cli
