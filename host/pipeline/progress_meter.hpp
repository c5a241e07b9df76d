#pragma once
// Progress of a long loop (the up-sampling passes visit points one at a time for many seconds),
// reported a few times a second at most and cheaply enough to call once per item.

#include <chrono>
#include <cstddef>
#include <functional>
#include <utility>

namespace lidar_refine {

/// Receives the fraction of a pass done, in (0, 1).
using PassProgress = std::function<void(double fraction)>;

class ProgressMeter {
  public:
    /// Reports to `report` (may be empty: then update() costs one increment) at most once per
    /// `interval`, looking at the clock once every `stride` updates.
    explicit ProgressMeter(PassProgress report,
                           std::chrono::duration<double> interval = std::chrono::milliseconds(250),
                           std::size_t stride = 64)
        : report_(std::move(report)),
          interval_(interval),
          stride_(stride == 0 ? 1 : stride),
          last_(std::chrono::steady_clock::now()) {}

    /// `fraction` is clamped to [0, 1) and never reported below an earlier report (a pass whose
    /// work grows as it goes, like the up-sampling loops over a growing cloud, may estimate
    /// less than before).
    void update(double fraction) {
        if (!report_ || ++calls_ % stride_ != 0) return;
        const auto now = std::chrono::steady_clock::now();
        if (now - last_ < interval_) return;
        last_ = now;
        const double clamped = fraction < 0.0 ? 0.0 : (fraction < 1.0 ? fraction : kBelowOne);
        if (clamped > reported_) reported_ = clamped;
        report_(reported_);
    }

  private:
    static constexpr double kBelowOne = 0.999;  // 1 is the stage's end, announced by its caller

    PassProgress report_;
    std::chrono::duration<double> interval_;
    std::size_t stride_;
    std::size_t calls_ = 0;
    std::chrono::steady_clock::time_point last_;
    double reported_ = 0.0;
};

}  // namespace lidar_refine
