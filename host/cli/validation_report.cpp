#include "cli/validation_report.hpp"

#include <string>

#include "cli/json_writer.hpp"
#include "pipeline/equivalence_tolerances.hpp"

namespace lidar_refine::cli {
namespace {

std::string cell(const QuantityStats& stats, bool p999) {
    if (!stats.measured) return "-";
    char text[32];
    std::snprintf(text, sizeof text, "%.4f", p999 ? stats.p999 : stats.max);
    return text;
}

std::string vector_text(const Eigen::Vector3d& v, int decimals) {
    char text[96];
    std::snprintf(text, sizeof text, "(%.*f, %.*f, %.*f)", decimals, v.x(), decimals, v.y(),
                  decimals, v.z());
    return text;
}

std::string values_text(const DifferingPoint& point) {
    switch (point.quantity) {
        case Quantity::kPosition:
            return "reference " + vector_text(point.reference, 4) + " m, candidate " +
                   vector_text(point.candidate, 4) + " m";
        case Quantity::kNormal:
        case Quantity::kDirection:
            return "reference " + vector_text(point.reference, 5) + ", candidate " +
                   vector_text(point.candidate, 5);
        case Quantity::kLabel:
        case Quantity::kNeighbourCount:
            return "reference " + std::to_string(static_cast<long long>(point.reference.x())) +
                   ", candidate " + std::to_string(static_cast<long long>(point.candidate.x()));
    }
    return "";
}

std::string difference_text(const DifferingPoint& point) {
    char text[48];
    if (point.quantity == Quantity::kPosition) {
        std::snprintf(text, sizeof text, "%.4f mm", point.difference);
    } else if (point.quantity == Quantity::kNormal || point.quantity == Quantity::kDirection) {
        std::snprintf(text, sizeof text, "%.4f deg", point.difference);
    } else {
        std::snprintf(text, sizeof text, "disagree");
    }
    return text;
}

void write_stats(JsonWriter& json, const std::string& prefix, const QuantityStats& stats) {
    if (!stats.measured) return;
    json.field(prefix + "_max", stats.max)
        .field(prefix + "_p999", stats.p999)
        .field(prefix + "_tolerance", stats.tolerance)
        .field(prefix + "_over_tolerance", stats.over_tolerance);
}

void write_vector(JsonWriter& json, const std::string& key, const Eigen::Vector3d& v) {
    json.begin_object(key).field("x", v.x()).field("y", v.y()).field("z", v.z()).end_object();
}

void write_stage(JsonWriter& json, const ValidationInput& input, const StageComparison& stage) {
    json.begin_object()
        .field("name", stage.name)
        .field("compared", true)
        // Every compared stage has its own code on the engine; the key stays for scripts.
        .field("host_code", false)
        .field("passed", stage.passed)
        .field("points", stage.points)
        .field("excluded", stage.excluded);
    write_stats(json, "position_mm", stage.positions);
    write_stats(json, "normal_deg", stage.normals);
    write_stats(json, "direction_deg", stage.directions);
    json.field("label_disagreements", stage.label_disagreements)
        .field("reference_seconds", stage.reference_seconds)
        .field("candidate_seconds", stage.candidate_seconds)
        .field("note", stage.note);
    json.begin_array("worst_points");
    for (const DifferingPoint& point : stage.worst) {
        json.begin_object()
            .field("index", file_index_of(input, point.index))
            .field("quantity", quantity_name(point.quantity))
            .field("difference", point.difference);
        write_vector(json, "position", point.world);
        write_vector(json, "reference", point.reference);
        write_vector(json, "candidate", point.candidate);
        json.end_object();
    }
    json.end_array().end_object();
}

}  // namespace

std::size_t file_index_of(const ValidationInput& input, std::size_t index) {
    return index < input.file_index.size() ? input.file_index[index] : index;
}

void print_validation_table(std::FILE* out, const ValidationInput& input,
                            const ValidationResult& result) {
    std::fprintf(out, "validate: %s, %zu of %zu points (%s), spacing %.4f m\n", input.path.c_str(),
                 result.points, input.file_points, input.classes.c_str(), result.spacing);
    if (result.duplicates > 0) {
        std::fprintf(out,
                     "%zu points repeat an earlier point's position: compared once, as refine "
                     "refines them\n",
                     result.duplicates);
    }
    std::fprintf(out, "reference backend: %s\ncandidate backend: %s\n",
                 result.reference_backend.c_str(), result.candidate_backend.c_str());
    std::fprintf(out,
                 "tolerances: positions %.4f mm (1e-4 s), normals and directions %.2f deg, "
                 "labels identical outside the decision bands\n\n",
                 equivalence::kPositionTolerance * result.spacing * 1e3,
                 equivalence::kAngleToleranceDeg);
    std::fprintf(out, "%-29s %8s %6s %9s %9s %8s %8s %8s %8s %6s %8s %8s %8s %s\n", "", "", "",
                 "pos max", "pos p999", "nrm max", "nrm p999", "dir max", "dir p999", "", "ref",
                 "cand", "", "");
    std::fprintf(out, "%-29s %8s %6s %9s %9s %8s %8s %8s %8s %6s %8s %8s %8s %s\n", "stage",
                 "points", "excl", "mm", "mm", "deg", "deg", "deg", "deg", "labels", "s", "s",
                 "ref/cand", "");
    for (const StageComparison& stage : result.stages) {
        const double ratio =
            stage.candidate_seconds > 0.0 ? stage.reference_seconds / stage.candidate_seconds : 0.0;
        std::fprintf(out, "%-29s %8zu %6zu %9s %9s %8s %8s %8s %8s %6zu %8.3f %8.3f %8.2f  %s\n",
                     stage.name.c_str(), stage.points, stage.excluded,
                     cell(stage.positions, false).c_str(), cell(stage.positions, true).c_str(),
                     cell(stage.normals, false).c_str(), cell(stage.normals, true).c_str(),
                     cell(stage.directions, false).c_str(), cell(stage.directions, true).c_str(),
                     stage.label_disagreements, stage.reference_seconds, stage.candidate_seconds,
                     ratio, stage.passed ? "ok" : "FAIL");
    }
    std::fprintf(out, "\nhost stages, the same code on both sides (not compared):");
    for (const HostStage& stage : result.host_stages) {
        std::fprintf(out, " %s %.3f s;", stage.name.c_str(), stage.seconds);
    }
    std::fprintf(out, "\n");
    for (const StageComparison& stage : result.stages) {
        if (!stage.note.empty())
            std::fprintf(out, "%s: %s\n", stage.name.c_str(), stage.note.c_str());
    }
}

void print_validation_failures(std::FILE* out, const ValidationInput& input,
                               const ValidationResult& result) {
    for (const StageComparison& stage : result.stages) {
        if (stage.passed) continue;
        std::fprintf(out,
                     "FAIL %s: %zu positions, %zu normals, %zu directions over tolerance, %zu "
                     "labels disagree%s%s\n",
                     stage.name.c_str(), stage.positions.over_tolerance,
                     stage.normals.over_tolerance, stage.directions.over_tolerance,
                     stage.label_disagreements, stage.note.empty() ? "" : "; ", stage.note.c_str());
        for (const DifferingPoint& point : stage.worst) {
            std::fprintf(out, "  point %zu at %s: %s %s: %s\n", file_index_of(input, point.index),
                         vector_text(point.world, 3).c_str(), quantity_name(point.quantity),
                         difference_text(point).c_str(), values_text(point).c_str());
        }
    }
}

std::string format_validation_report(const ValidationInput& input, const ValidationResult& result) {
    JsonWriter json;
    json.begin_object()
        .field("input", input.path)
        .field("file_points", input.file_points)
        .field("classes", input.classes)
        .field("points", result.points)
        .field("duplicates", result.duplicates)
        .field("spacing", result.spacing)
        .field("reference_backend", result.reference_backend)
        .field("candidate_backend", result.candidate_backend)
        .field("passed", result.passed())
        .field("position_tolerance_mm", equivalence::kPositionTolerance * result.spacing * 1e3)
        .field("angle_tolerance_deg", equivalence::kAngleToleranceDeg)
        .field("decision_band", equivalence::kDecisionBand);
    json.begin_array("stages");
    for (const HostStage& stage : result.host_stages) {
        json.begin_object()
            .field("name", stage.name)
            .field("compared", false)
            .field("host_code", true)
            .field("seconds", stage.seconds)
            .end_object();
    }
    for (const StageComparison& stage : result.stages) write_stage(json, input, stage);
    json.end_array().end_object();
    return json.text() + "\n";
}

}  // namespace lidar_refine::cli
