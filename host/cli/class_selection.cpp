#include "cli/class_selection.hpp"

#include <algorithm>
#include <sstream>

#include "lidar_refine/error.hpp"

namespace lidar_refine {

std::vector<std::uint8_t> parse_class_list(const std::string& text) {
    if (text == "all") return {};
    std::vector<std::uint8_t> classes;
    std::stringstream stream(text);
    std::string item;
    while (std::getline(stream, item, ',')) {
        const bool digits =
            !item.empty() && item.size() <= 3 &&
            std::all_of(item.begin(), item.end(), [](char c) { return c >= '0' && c <= '9'; });
        const int value = digits ? std::stoi(item) : -1;
        if (value < 0 || value > 255) {
            throw InvalidParameter("--classes: '" + item +
                                   "' is not a class code 0-255 (use a comma list or 'all')");
        }
        classes.push_back(static_cast<std::uint8_t>(value));
    }
    if (classes.empty())
        throw InvalidParameter("--classes: empty list (use 'all' for every point)");
    return classes;
}

std::vector<std::size_t> count_classes(const PointCloud& cloud) {
    std::vector<std::size_t> counts(256, 0);
    const std::size_t n = std::min(cloud.classification.size(), cloud.original_count);
    for (std::size_t i = 0; i < n; ++i) ++counts[cloud.classification[i]];
    return counts;
}

namespace {

std::string classes_present(const std::vector<std::size_t>& counts) {
    std::string text;
    for (std::size_t c = 0; c < counts.size(); ++c) {
        if (counts[c] == 0) continue;
        text += (text.empty() ? "" : ",") + std::to_string(c);
    }
    return text.empty() ? "none" : text;
}

}  // namespace

std::vector<std::uint32_t> select_points_by_class(const PointCloud& cloud,
                                                  const std::vector<std::uint8_t>& classes,
                                                  bool classes_given) {
    const std::size_t n = cloud.original_count;
    std::vector<std::uint32_t> all(n);
    for (std::size_t i = 0; i < n; ++i) all[i] = static_cast<std::uint32_t>(i);
    const bool classified = cloud.classification.size() >= n && n > 0;
    if (classes_given && !classes.empty() && !classified) {
        throw InputError("--classes: the input has no classification, so no class can be chosen");
    }
    if (!classified || (classes_given && classes.empty())) return all;
    const auto counts = count_classes(cloud);
    std::vector<std::uint8_t> wanted = classes;
    if (!classes_given) {
        if (counts[kBuildingClass] == 0) return all;
        wanted = {kBuildingClass};
    }
    std::vector<bool> keep(256, false);
    for (const auto c : wanted) keep[c] = true;
    std::vector<std::uint32_t> selected;
    for (std::size_t i = 0; i < n; ++i) {
        if (keep[cloud.classification[i]]) selected.push_back(static_cast<std::uint32_t>(i));
    }
    if (selected.empty()) {
        throw InputError("--classes: no point has the chosen classes (classes present: " +
                         classes_present(counts) + ")");
    }
    return selected;
}

}  // namespace lidar_refine
