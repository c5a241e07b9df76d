#pragma once
// Runs the stages of a step: each timed, announced to the progress sink (fraction 0, then 1)
// and appended to the step's report.

#include <cstddef>
#include <functional>
#include <string>

#include "core/timing.hpp"
#include "lidar_refine/log.hpp"
#include "lidar_refine/refine.hpp"

namespace lidar_refine {

class StageTimer {
  public:
    StageTimer(SmoothingReport& report, const ProgressSink& progress)
        : report_(report), progress_(progress) {}

    /// Runs `body`, which returns the stage's changed-point count, as stage `name`.
    void run(const std::string& name, int iterations, const std::function<std::size_t()>& body) {
        if (progress_) progress_(name, 0.0);
        const auto start = Clock::now();
        StageReport stage;
        stage.name = name;
        stage.iterations = iterations;
        stage.points = report_.point_count;
        stage.changed = body();
        stage.seconds = seconds_since(start);
        report_.total_seconds += stage.seconds;
        report_.stages.push_back(stage);
        if (progress_) progress_(name, 1.0);
    }

  private:
    SmoothingReport& report_;
    const ProgressSink& progress_;
};

/// Runs `body` announced to `progress` as stage `name`, for steps that report their own time.
template <class Body>
auto announced(const ProgressSink& progress, const std::string& name, Body&& body) {
    if (progress) progress(name, 0.0);
    auto result = body();
    if (progress) progress(name, 1.0);
    return result;
}

}  // namespace lidar_refine
