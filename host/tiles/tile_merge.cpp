#include "tiles/tile_merge.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <unordered_map>
#include <vector>

#include "io/las_stream.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"
#include "lidar_refine/point_cloud.hpp"

namespace lidar_refine::tiles {
namespace {

struct SeamPoint {
    Eigen::Vector3d position;
    std::size_t tile = 0;
    bool feature = false;
};

// The inserted points kept within `rules.separation` of a core edge, hashed by x-y cell.
class SeamIndex {
  public:
    explicit SeamIndex(const SeamRules& rules)
        : rules_(rules), cell_(std::max(rules.separation, rules.feature_separation)) {}

    double band() const { return cell_; }

    bool conflicts(const SeamPoint& p) const {
        if (!(cell_ > 0.0)) return false;
        const std::int64_t cx = cell_of(p.position.x());
        const std::int64_t cy = cell_of(p.position.y());
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
            for (std::int64_t dy = -1; dy <= 1; ++dy) {
                const auto found = cells_.find(key(cx + dx, cy + dy));
                if (found == cells_.end()) continue;
                for (const SeamPoint& q : found->second) {
                    if (q.tile == p.tile) continue;
                    const double limit =
                        p.feature || q.feature ? rules_.feature_separation : rules_.separation;
                    if ((q.position - p.position).squaredNorm() < limit * limit) return true;
                }
            }
        }
        return false;
    }

    void add(const SeamPoint& p) {
        if (!(cell_ > 0.0)) return;
        cells_[key(cell_of(p.position.x()), cell_of(p.position.y()))].push_back(p);
    }

  private:
    std::int64_t cell_of(double v) const {
        return static_cast<std::int64_t>(std::floor(v / cell_));
    }
    static std::uint64_t key(std::int64_t x, std::int64_t y) {
        return (static_cast<std::uint64_t>(x) << 32) ^ static_cast<std::uint32_t>(y);
    }

    SeamRules rules_;
    double cell_;
    std::unordered_map<std::uint64_t, std::vector<SeamPoint>> cells_;
};

std::string refine_hint(const TileEntry& tile) {
    return " (lidar-refine refine --manifest MANIFEST --tile " + tile.name + " makes it)";
}

// Compares the original points of a refined tile with its tile, record by record, on the bytes
// every point format has after X, Y, Z and no refinement changes (intensity, returns, flags,
// class, scan angle, user data, point source: 12 to 20): a refined file of another tile or
// another tiling is an error, not a silently wrong merge. Skipped when the tile file is gone
// (a user may delete tiles once refined).
class OriginalsCheck {
  public:
    OriginalsCheck(const std::string& tile_path, const std::string& refined_path,
                   const TileEntry& tile)
        : refined_path_(refined_path), tile_(tile) {
        if (!std::filesystem::exists(tile_path)) return;
        reader_ = std::make_unique<las::LasRecordReader>(tile_path);
    }

    void next(const std::uint8_t* refined_record) {
        if (!reader_) return;
        if (at_ == count_) {
            count_ = reader_->read(kBlock, block_);
            at_ = 0;
            if (count_ == 0) throw mismatch();
        }
        const std::uint8_t* own = block_.data() + at_ * reader_->record_length();
        if (std::memcmp(own + 12, refined_record + 12, 8) != 0) throw mismatch();
        ++at_;
    }

  private:
    static constexpr std::size_t kBlock = std::size_t{1} << 16;

    InputError mismatch() const {
        return InputError("merge: '" + refined_path_ + "' is not a refined copy of tile " +
                          tile_.name + " (its points are not the tile's)" + refine_hint(tile_));
    }

    std::string refined_path_;
    const TileEntry& tile_;
    std::unique_ptr<las::LasRecordReader> reader_;
    std::vector<std::uint8_t> block_;
    std::size_t count_ = 0;
    std::size_t at_ = 0;
};

}  // namespace

MergeSummary merge_tiles(const TileManifest& manifest, const std::string& folder,
                         const std::string& output_path, const SeamRules& rules) {
    if (format_from_path(output_path) != FileFormat::kLas) {
        throw IoError("merge: '" + output_path + "': the merged output is a .las file");
    }
    if (manifest.tiles.empty()) throw InputError("merge: the manifest lists no tile");
    for (const TileEntry& tile : manifest.tiles) {
        const std::string path = resolve_in(folder, tile.refined_file);
        if (!std::filesystem::exists(path)) {
            throw IoError("merge: tile " + tile.name + " is not refined: '" + path +
                          "' is missing" + refine_hint(tile));
        }
    }
    MergeSummary summary;
    SeamIndex seams(rules);
    std::unique_ptr<las::LasRecordWriter> writer;
    std::shared_ptr<const las::LasSourceFormat> format;
    constexpr std::size_t kBlockPoints = std::size_t{1} << 18;
    std::vector<std::uint8_t> block;
    for (std::size_t t = 0; t < manifest.tiles.size(); ++t) {
        const TileEntry& tile = manifest.tiles[t];
        const std::string path = resolve_in(folder, tile.refined_file);
        las::LasRecordReader reader(path);
        const las::LasSourceFormat& own = reader.format();
        if (!writer) {
            format = reader.shared_format();
            writer = std::make_unique<las::LasRecordWriter>(output_path, format);
        } else if (own.header.point_format != format->header.point_format ||
                   own.header.record_length != format->header.record_length ||
                   own.header.scale != format->header.scale ||
                   own.header.offset != format->header.offset) {
            throw InputError("merge: '" + path + "' has another point format, record length, " +
                             "scale or offset than the tiles before it: refine every tile with " +
                             "the manifest's arguments" + refine_hint(tile));
        }
        const std::uint64_t originals = tile.core_points + tile.halo_points;
        if (reader.point_count() < originals) {
            throw InputError("merge: '" + path + "' holds " + std::to_string(reader.point_count()) +
                             " points, fewer than the " + std::to_string(originals) +
                             " of its tile: it is not a refined copy of it" + refine_hint(tile));
        }
        OriginalsCheck originals_check(resolve_in(folder, tile.file), path, tile);
        const las::ExtraBytesField* label = las::find_field(own.extra_fields, "label");
        const std::size_t length = reader.record_length();
        std::uint64_t index = 0;
        while (const std::size_t count = reader.read(kBlockPoints, block)) {
            for (std::size_t i = 0; i < count; ++i, ++index) {
                const std::uint8_t* record = block.data() + i * length;
                if (index < originals) originals_check.next(record);
                if (index < tile.core_points) {
                    writer->write(record, 1);
                    ++summary.original_points;
                    continue;
                }
                if (index < originals) continue;  // a halo point: another tile's core holds it
                const Eigen::Vector3d p = las::record_position(own.header, record);
                if (!tile.core.contains(p.x(), p.y())) continue;
                if (tile.core.inside_distance(p.x(), p.y()) < seams.band()) {
                    SeamPoint seam{p, t, true};
                    if (label) {
                        seam.feature = las::decode_field(*label, record) ==
                                       static_cast<double>(PointLabel::kInsertedFeature);
                    }
                    if (seams.conflicts(seam)) {
                        ++summary.seam_duplicates;
                        continue;
                    }
                    seams.add(seam);
                }
                writer->write(record, 1);
            }
        }
        ++summary.tiles;
    }
    summary.points = writer->count();
    writer->commit();
    return summary;
}

}  // namespace lidar_refine::tiles
