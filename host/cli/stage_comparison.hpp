#pragma once
// The outcome of comparing one stage's output on two backends (`lidar-refine validate`): per
// quantity the largest and the 99.9th percentile difference, how many points exceed the
// equivalence tolerance, and the worst points with the values on each side.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace lidar_refine::cli {

/// What a stage's difference measures.
enum class Quantity { kPosition, kNormal, kDirection, kLabel, kNeighbourCount };

/// "position", "normal", "direction", "label", "neighbour_count".
const char* quantity_name(Quantity quantity);

/// One point where the backends differ, in the units of its quantity (millimetres, degrees,
/// or 1 for a label that disagrees).
struct DifferingPoint {
    std::size_t index = 0;  ///< in the cloud given to validate_stages
    Eigen::Vector3d world;  ///< the point's input position to the stage, world frame, metres
    Quantity quantity = Quantity::kPosition;
    double difference = 0.0;    ///< mm, degrees, or 1 (label)
    Eigen::Vector3d reference;  ///< the reference's value (a label: its flag in x)
    Eigen::Vector3d candidate;  ///< the candidate's value
    double excess = 0.0;        ///< difference / tolerance: how the worst points are ranked
};

/// The largest and the 99.9th percentile of one quantity's differences, and the failures.
struct QuantityStats {
    bool measured = false;  ///< the stage has this quantity
    std::size_t compared = 0;
    double max = 0.0;
    double p999 = 0.0;
    double tolerance = 0.0;  ///< in the quantity's units
    std::size_t over_tolerance = 0;
};

/// One row of the validation table.
struct StageComparison {
    std::string name;          ///< the stage names of refine's --report (normal_smoothing, ...)
    std::size_t points = 0;    ///< points compared (after exclusions)
    std::size_t excluded = 0;  ///< points whose decision is within rounding of its threshold
    QuantityStats positions;   ///< millimetres
    QuantityStats normals;     ///< degrees
    QuantityStats directions;  ///< degrees, as lines
    std::size_t label_disagreements = 0;  ///< boundary flags, follow-up flags, kept counts
    std::string note;  ///< e.g. the point counts when an up-sampling pass differs in size
    double reference_seconds = 0.0;
    double candidate_seconds = 0.0;
    std::vector<DifferingPoint> worst;  ///< at most kWorstPoints, the largest excess first
    bool passed = true;

    static constexpr std::size_t kWorstPoints = 5;
};

/// Collects the differences of one stage as they are measured and turns them into a row.
class StageTally {
  public:
    StageTally(std::string name, const std::vector<Eigen::Vector3d>& input_positions,
               const Eigen::Vector3d& origin);

    /// A vector quantity at point i: `difference` in the quantity's units against `tolerance`.
    void add(Quantity quantity, std::size_t i, double difference, double tolerance,
             const Eigen::Vector3d& reference, const Eigen::Vector3d& candidate);
    /// A decision at point i that must match exactly (a flag, a label, a count).
    void add_decision(Quantity quantity, std::size_t i, double reference, double candidate);
    /// A point left out by rule (its decision statistic is within the band of its threshold).
    void exclude() { ++excluded_; }
    /// The whole stage fails, with a reason (outputs of different sizes).
    void fail(const std::string& reason);

    StageComparison finish(double reference_seconds, double candidate_seconds);

  private:
    struct Values {
        std::vector<double> all;
        QuantityStats stats;
    };
    Values& values_of(Quantity quantity);
    void consider_worst(DifferingPoint point);

    StageComparison row_;
    const std::vector<Eigen::Vector3d>& input_positions_;
    Eigen::Vector3d origin_;
    Values positions_, normals_, directions_;
    std::vector<bool> seen_;  // points counted in row_.points
    std::size_t excluded_ = 0;
};

}  // namespace lidar_refine::cli
