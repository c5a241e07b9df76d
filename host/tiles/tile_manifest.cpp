#include "tiles/tile_manifest.hpp"

#include <array>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "lidar_refine/error.hpp"

namespace lidar_refine::tiles {
namespace {

using Json = nlohmann::ordered_json;

Json box_json(const TileBox& box) {
    return Json::array({box.min.x(), box.min.y(), box.max.x(), box.max.y()});
}

TileBox box_from(const Json& j) {
    if (!j.is_array() || j.size() != 4) throw std::invalid_argument("a box is [x0, y0, x1, y1]");
    TileBox box;
    box.min = {j[0].get<double>(), j[1].get<double>()};
    box.max = {j[2].get<double>(), j[3].get<double>()};
    return box;
}

TileManifest manifest_from(const Json& j) {
    if (j.at("format").get<std::string>() != kManifestFormat) {
        throw std::invalid_argument("'format' is not \"" + std::string(kManifestFormat) + "\"");
    }
    const int version = j.at("version").get<int>();
    if (version != kManifestVersion) {
        throw std::invalid_argument("version " + std::to_string(version) +
                                    " (this lidar-refine reads version " +
                                    std::to_string(kManifestVersion) + ")");
    }
    TileManifest m;
    for (const Json& in : j.at("inputs")) {
        m.inputs.push_back({in.at("path").get<std::string>(), in.at("points").get<std::uint64_t>(),
                            in.at("bytes").get<std::uint64_t>(),
                            in.at("modified_ns").get<std::int64_t>()});
    }
    m.size = j.at("tile_size").get<double>();
    m.halo = j.at("halo").get<double>();
    m.reach = j.at("reach").get<double>();
    const Json& origin = j.at("origin");
    m.origin = {origin.at(0).get<double>(), origin.at(1).get<double>()};
    m.spacing = j.at("spacing").get<double>();
    m.spacing_estimated = j.at("spacing_estimated").get<bool>();
    m.spacing_points = j.at("spacing_points").get<std::uint64_t>();
    m.classes = j.at("classes").get<std::string>();
    m.parameters = j.at("parameters").get<std::vector<std::string>>();
    m.refine_arguments = j.at("refine_arguments").get<std::vector<std::string>>();
    m.points = j.at("points").get<std::uint64_t>();
    for (const Json& t : j.at("tiles")) {
        TileEntry e;
        e.key = {t.at("column").get<std::int64_t>(), t.at("row").get<std::int64_t>()};
        e.name = t.at("name").get<std::string>();
        e.file = t.at("file").get<std::string>();
        e.refined_file = t.at("refined_file").get<std::string>();
        e.core = box_from(t.at("core"));
        e.extended = box_from(t.at("bounds"));
        e.core_points = t.at("core_points").get<std::uint64_t>();
        e.halo_points = t.at("halo_points").get<std::uint64_t>();
        e.selected_points = t.at("selected_points").get<std::uint64_t>();
        m.tiles.push_back(std::move(e));
    }
    return m;
}

void check_consistent(const TileManifest& m) {
    (void)m.grid();  // size and halo in range
    std::uint64_t core_points = 0;
    for (std::size_t i = 0; i < m.tiles.size(); ++i) {
        const TileEntry& t = m.tiles[i];
        if (t.name != tile_name(t.key)) {
            throw std::invalid_argument("tile '" + t.name + "' does not match its column and row");
        }
        if (i > 0 && !(m.tiles[i - 1].key < t.key)) {
            throw std::invalid_argument("tiles are not listed once each in row-major order");
        }
        if (t.file.empty() || t.refined_file.empty() ||
            std::filesystem::path(t.file).is_absolute() ||
            std::filesystem::path(t.refined_file).is_absolute()) {
            throw std::invalid_argument("tile '" + t.name +
                                        "': files must be relative to the manifest's folder");
        }
        core_points += t.core_points;
    }
    if (core_points != m.points) {
        throw std::invalid_argument("the tiles' cores hold " + std::to_string(core_points) +
                                    " points, the inputs " + std::to_string(m.points));
    }
}

}  // namespace

std::string exact_number(double value) {
    std::array<char, 64> text{};
    const auto result = std::to_chars(text.data(), text.data() + text.size(), value);
    return std::string(text.data(), result.ptr);
}

std::string format_manifest(const TileManifest& m) {
    Json j;
    j["format"] = kManifestFormat;
    j["version"] = kManifestVersion;
    j["inputs"] = Json::array();
    for (const auto& in : m.inputs) {
        j["inputs"].push_back({{"path", in.path},
                               {"points", in.points},
                               {"bytes", in.bytes},
                               {"modified_ns", in.modified_ns}});
    }
    j["points"] = m.points;
    j["tile_size"] = m.size;
    j["halo"] = m.halo;
    j["reach"] = m.reach;
    j["origin"] = Json::array({m.origin.x(), m.origin.y()});
    j["spacing"] = m.spacing;
    j["spacing_estimated"] = m.spacing_estimated;
    j["spacing_points"] = m.spacing_points;
    j["classes"] = m.classes;
    j["parameters"] = m.parameters;
    j["refine_arguments"] = m.refine_arguments;
    j["tiles"] = Json::array();
    for (const auto& t : m.tiles) {
        j["tiles"].push_back({{"name", t.name},
                              {"column", t.key.column},
                              {"row", t.key.row},
                              {"file", t.file},
                              {"refined_file", t.refined_file},
                              {"core", box_json(t.core)},
                              {"bounds", box_json(t.extended)},
                              {"core_points", t.core_points},
                              {"halo_points", t.halo_points},
                              {"selected_points", t.selected_points}});
    }
    return j.dump(2) + "\n";
}

TileManifest read_manifest(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError("manifest: cannot open '" + path + "'");
    std::stringstream text;
    text << in.rdbuf();
    try {
        TileManifest m = manifest_from(Json::parse(text.str()));
        check_consistent(m);
        return m;
    } catch (const Error& e) {
        throw InputError("manifest: '" + path + "': " + e.what());
    } catch (const std::exception& e) {
        throw InputError("manifest: '" + path + "': " + e.what());
    }
}

std::string manifest_folder(const std::string& manifest_path) {
    const std::filesystem::path parent = std::filesystem::path(manifest_path).parent_path();
    return parent.empty() ? "." : parent.string();
}

std::string resolve_in(const std::string& folder, const std::string& relative) {
    return (std::filesystem::path(folder) / relative).string();
}

}  // namespace lidar_refine::tiles
