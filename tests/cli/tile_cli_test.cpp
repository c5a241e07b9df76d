// Tiles with a halo (`tile`, `refine --manifest`, `merge`, `refine --tiled`) on a generated city
// whose tile borders cut through buildings: every input point comes out once with its
// attributes, core points come out where the untiled run puts them, no two inserted points of
// neighbouring tiles come closer than the minimum separation, the seams are covered like the
// rest; the same bytes on any thread count and after a resumed run; clear errors otherwise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <unordered_map>

#include "io/las_bytes.hpp"
#include "lidar_refine/io.hpp"
#include "lidar_refine/params.hpp"
#include "support/cli_runner.hpp"
#include "tiles/tile_grid.hpp"
#include "tiles/tile_manifest.hpp"

namespace lidar_refine {
namespace {

namespace fs = std::filesystem;
using testing::read_file_bytes;
using testing::run_cli;
using testing::TempDir;

// Point format 6 (what synth writes): GPS time at byte 22, classification at 16, the synthetic
// flag in bit 0 of byte 15.
constexpr std::size_t kGpsTimeAt = 22;
constexpr double kTileSize = 30.0;

// Gives every record of a LAS file its index as GPS time, so points can be told apart after
// they moved.
void number_points(const std::string& path) {
    std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(file)), {});
    const std::uint32_t offset = las::load_u32(&bytes[96]);
    const std::uint16_t length = las::load_u16(&bytes[105]);
    const std::uint64_t count = las::load_u64(&bytes[247]);
    for (std::uint64_t i = 0; i < count; ++i) {
        las::store_f64(&bytes[offset + i * length + kGpsTimeAt], static_cast<double>(i));
    }
    file.seekp(0);
    file.write(reinterpret_cast<const char*>(bytes.data()),
               static_cast<std::streamsize>(bytes.size()));
}

struct OutputPoint {
    Eigen::Vector3d position;
    bool inserted = false;
    bool building = false;
    PointLabel label = PointLabel::kInterior;
    std::vector<std::uint8_t> attributes;  // the record's bytes after X, Y, Z (format 6 part)
};

// A refined LAS file: its original points by GPS time, its inserted points in order.
struct RefinedCloud {
    std::map<std::uint64_t, OutputPoint> originals;
    std::vector<OutputPoint> inserted;
    std::size_t duplicate_originals = 0;
};

RefinedCloud read_refined(const std::string& path) {
    const PointCloud cloud = read_las(path);
    RefinedCloud out;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const std::uint8_t* rec = cloud.records->record(cloud.source_index[i]);
        OutputPoint p;
        p.position = cloud.world(i);
        p.building = cloud.classification[i] == 6;
        p.label = cloud.labels.empty() ? PointLabel::kInterior : cloud.labels[i];
        // The file's own records: an inserted point's flag is set in the output record.
        p.inserted = cloud.is_inserted(i) || (rec[15] & 0x01) != 0;
        if (p.inserted) {
            out.inserted.push_back(std::move(p));
            continue;
        }
        p.attributes.assign(rec + 12, rec + 30);
        const auto gps = static_cast<std::uint64_t>(las::load_f64(rec + kGpsTimeAt));
        if (!out.originals.emplace(gps, std::move(p)).second) ++out.duplicate_originals;
    }
    return out;
}

double edge_distance(const Eigen::Vector3d& p) {
    const tiles::TileGrid grid(kTileSize, 0.0);
    return grid.core(grid.core_tile(p.x(), p.y())).inside_distance(p.x(), p.y());
}

// The city, refined whole and tiled once for the whole suite (a few seconds each). Tiles of
// 30 m put 15% of its building points within 1 m of a tile edge.
class TiledCity : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        dir_ = new TempDir("tiled_city");
        ASSERT_EQ(run_cli("synth tile " + city() +
                          " --points 60000 --sampling scanlines --noise "
                          "0.25 --seed 3 --holes 6 --quiet")
                      .exit_code,
                  0);
        number_points(city());
        input_ = new PointCloud(read_las(city()));
        ASSERT_EQ(run_cli("refine " + city() + " " + dir_->file("whole.las") +
                          " --backend serial --quiet")
                      .exit_code,
                  0);
        const auto tiled = run_cli("refine " + city() + " " + dir_->file("tiled.las") +
                                   " --tiled --tile-size 30 --backend serial --keep-tiles "
                                   "--work-dir " +
                                   dir_->file("work"));
        ASSERT_EQ(tiled.exit_code, 0) << tiled.err;
        stdout_ = new std::string(tiled.out);
        whole_ = new RefinedCloud(read_refined(dir_->file("whole.las")));
        merged_ = new RefinedCloud(read_refined(dir_->file("tiled.las")));
        manifest_ = new tiles::TileManifest(tiles::read_manifest(dir_->file("work/manifest.json")));
    }
    static void TearDownTestSuite() {
        delete manifest_;
        delete merged_;
        delete whole_;
        delete stdout_;
        delete input_;
        delete dir_;
    }
    static std::string city() { return dir_->file("city.las"); }

    static TempDir* dir_;
    static PointCloud* input_;
    static std::string* stdout_;
    static RefinedCloud* whole_;
    static RefinedCloud* merged_;
    static tiles::TileManifest* manifest_;
};

TempDir* TiledCity::dir_ = nullptr;
PointCloud* TiledCity::input_ = nullptr;
std::string* TiledCity::stdout_ = nullptr;
RefinedCloud* TiledCity::whole_ = nullptr;
RefinedCloud* TiledCity::merged_ = nullptr;
tiles::TileManifest* TiledCity::manifest_ = nullptr;

TEST_F(TiledCity, TheGridCutsThroughBuildings) {
    EXPECT_GE(manifest_->tiles.size(), 9u);
    std::size_t building_points_near_edges = 0;
    for (const auto& [gps, p] : merged_->originals) {
        if (p.building && edge_distance(p.position) < 1.0) ++building_points_near_edges;
    }
    EXPECT_GT(building_points_near_edges, 500u);
    EXPECT_NE(stdout_->find("halo " + tiles::exact_number(manifest_->halo) + " m"),
              std::string::npos)
        << *stdout_;
    EXPECT_GE(manifest_->halo, manifest_->reach);
}

TEST_F(TiledCity, EveryInputPointComesOutOnceWithItsAttributes) {
    EXPECT_EQ(merged_->duplicate_originals, 0u);
    ASSERT_EQ(merged_->originals.size(), input_->size());
    for (std::size_t i = 0; i < input_->size(); ++i) {
        const auto found = merged_->originals.find(i);
        ASSERT_NE(found, merged_->originals.end()) << "point " << i << " was dropped";
        const std::uint8_t* rec = input_->records->record(i);
        ASSERT_EQ(std::memcmp(found->second.attributes.data(), rec + 12, 18), 0)
            << "attributes of point " << i;
    }
}

TEST_F(TiledCity, CorePointsComeOutWhereTheUntiledRunPutsThem) {
    std::size_t building = 0, off = 0, far = 0, far_off = 0;
    for (const auto& [gps, p] : merged_->originals) {
        const OutputPoint& w = whole_->originals.at(gps);
        if (!p.building) {
            ASSERT_EQ(p.position, w.position) << "an unrefined point moved";
            continue;
        }
        const bool moved = (p.position - w.position).norm() > 1e-3;
        ++building;
        off += moved ? 1 : 0;
        if (edge_distance(w.position) > manifest_->halo) {
            ++far;
            far_off += moved ? 1 : 0;
        }
        EXPECT_EQ(p.label, w.label) << "point " << gps;
    }
    EXPECT_LE(static_cast<double>(off), 0.001 * static_cast<double>(building))
        << off << " of " << building << " building points differ by more than 1 mm";
    EXPECT_EQ(far_off, 0u) << "of " << far;
}

// Pairs of inserted points from different tiles (each kept only inside its own core) closer
// than the separation they were inserted with.
std::size_t seam_pairs(const std::vector<OutputPoint>& inserted, double separation,
                       double feature_separation) {
    const tiles::TileGrid grid(kTileSize, 0.0);
    std::unordered_map<std::int64_t, std::vector<std::size_t>> cells;
    const double cell = separation;
    auto key = [&](double x, double y) {
        return static_cast<std::int64_t>(std::floor(x / cell)) * 1000003 +
               static_cast<std::int64_t>(std::floor(y / cell));
    };
    for (std::size_t i = 0; i < inserted.size(); ++i) {
        cells[key(inserted[i].position.x(), inserted[i].position.y())].push_back(i);
    }
    std::size_t pairs = 0;
    for (std::size_t i = 0; i < inserted.size(); ++i) {
        const Eigen::Vector3d& p = inserted[i].position;
        const tiles::TileKey home = grid.core_tile(p.x(), p.y());
        for (int dx = -1; dx <= 1; ++dx) {
            for (int dy = -1; dy <= 1; ++dy) {
                const auto found = cells.find(key(p.x() + dx * cell, p.y() + dy * cell));
                if (found == cells.end()) continue;
                for (const std::size_t j : found->second) {
                    if (j <= i) continue;
                    const Eigen::Vector3d& q = inserted[j].position;
                    if (grid.core_tile(q.x(), q.y()) == home) continue;
                    const bool feature = inserted[i].label == PointLabel::kInsertedFeature ||
                                         inserted[j].label == PointLabel::kInsertedFeature;
                    const double limit = feature ? feature_separation : separation;
                    if ((p - q).norm() < limit) ++pairs;
                }
            }
        }
    }
    return pairs;
}

TEST_F(TiledCity, InsertedPointsAreAsManyAndKeepTheirSeparationAcrossTileEdges) {
    const double whole = static_cast<double>(whole_->inserted.size());
    EXPECT_NEAR(static_cast<double>(merged_->inserted.size()), whole, 0.01 * whole);
    const RefineParams p = RefineParams{}.resolve(manifest_->spacing);
    const double separation = p.upsampling.min_separation * p.upsampling.gamma;
    const double feature = p.enhance.min_separation * p.enhance.gamma_enhance;
    EXPECT_EQ(seam_pairs(merged_->inserted, separation, feature), 0u);
    EXPECT_NE(stdout_->find("inserted twice at tile edges left out"), std::string::npos);
}

// The x-y positions of a cloud's building points, hashed by cells of `cell`.
class BuildingCover {
  public:
    BuildingCover(const RefinedCloud& cloud, double cell) : cell_(cell) {
        for (const auto& [gps, q] : cloud.originals) add(q);
        for (const auto& q : cloud.inserted) add(q);
    }
    // Whether no building point lies within `radius` (at most one cell) of (x, y).
    bool hole(double x, double y, double radius) const {
        const auto [cx, cy] = key(x, y);
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
            for (std::int64_t dy = -1; dy <= 1; ++dy) {
                const auto found = cells_.find({cx + dx, cy + dy});
                if (found == cells_.end()) continue;
                for (const Eigen::Vector2d& p : found->second) {
                    if ((p - Eigen::Vector2d(x, y)).norm() <= radius) return false;
                }
            }
        }
        return true;
    }
    std::vector<std::pair<std::int64_t, std::int64_t>> occupied() const {
        std::vector<std::pair<std::int64_t, std::int64_t>> out;
        for (const auto& [c, points] : cells_) out.push_back(c);
        return out;
    }

  private:
    std::pair<std::int64_t, std::int64_t> key(double x, double y) const {
        return {static_cast<std::int64_t>(std::floor(x / cell_)),
                static_cast<std::int64_t>(std::floor(y / cell_))};
    }
    void add(const OutputPoint& q) {
        if (q.building) cells_[key(q.position.x(), q.position.y())].push_back(q.position.head<2>());
    }
    double cell_;
    std::map<std::pair<std::int64_t, std::int64_t>, std::vector<Eigen::Vector2d>> cells_;
};

TEST_F(TiledCity, TileEdgesAreCoveredLikeTheRestOfTheRoofs) {
    // Holes: centres of the cells of s that the whole run's roofs occupy with no point within
    // 0.7 s (at s itself neither run leaves any), within 1 m of a tile edge and farther.
    const double s = manifest_->spacing;
    const BuildingCover whole(*whole_, s), tiled(*merged_, s);
    std::size_t near = 0, rest = 0, near_holes = 0, rest_holes = 0, whole_near_holes = 0;
    for (const auto& [cx, cy] : whole.occupied()) {
        const double x = (static_cast<double>(cx) + 0.5) * s;
        const double y = (static_cast<double>(cy) + 0.5) * s;
        EXPECT_FALSE(tiled.hole(x, y, s)) << "a hole of s at " << x << ", " << y;
        const bool hole = tiled.hole(x, y, 0.7 * s);
        if (edge_distance(Eigen::Vector3d(x, y, 0.0)) < 1.0) {
            ++near;
            near_holes += hole ? 1 : 0;
            whole_near_holes += whole.hole(x, y, 0.7 * s) ? 1 : 0;
        } else {
            ++rest;
            rest_holes += hole ? 1 : 0;
        }
    }
    ASSERT_GT(near, 1000u);
    const auto share = [](std::size_t k, std::size_t n) {
        return static_cast<double>(k) / static_cast<double>(n);
    };
    EXPECT_LE(share(near_holes, near), share(rest_holes, rest) + 0.005)
        << near_holes << " of " << near << " near edges, " << rest_holes << " of " << rest
        << " elsewhere";
    EXPECT_LE(share(near_holes, near), share(whole_near_holes, near) + 0.005)
        << near_holes << " tiled, " << whole_near_holes << " whole, of " << near;
}

TEST_F(TiledCity, TheStepsRunApartGiveTheSameBytes) {
    TempDir dir("tile_steps");
    const std::string work = dir.file("w");
    ASSERT_EQ(run_cli("tile " + city() + " --output-dir " + work + " --size 30 --quiet").exit_code,
              0);
    const auto refined = run_cli("refine --manifest " + work +
                                 "/manifest.json --backend serial "
                                 "--quiet --jobs 2");
    ASSERT_EQ(refined.exit_code, 0) << refined.err;
    const auto merged = run_cli("merge " + work + "/manifest.json " + dir.file("m.las"));
    ASSERT_EQ(merged.exit_code, 0) << merged.err;
    EXPECT_EQ(read_file_bytes(dir.file("m.las")), read_file_bytes(dir_->file("tiled.las")));
    // Tiled again over what an interrupted run leaves: a part file the next run would append
    // to, a tile and a refined tile no manifest lists. None of it reaches the result.
    std::ofstream(work + "/tiles/.tile_1_1.core.part", std::ios::binary) << "stale records";
    fs::copy_file(work + "/tiles/tile_1_1.las", work + "/tiles/tile_7_7.las");
    fs::remove(work + "/manifest.json");
    ASSERT_EQ(run_cli("tile " + city() + " --output-dir " + work + " --size 30 --quiet").exit_code,
              0);
    EXPECT_FALSE(fs::exists(work + "/tiles/tile_7_7.las"));
    EXPECT_FALSE(fs::exists(work + "/tiles/.tile_1_1.core.part"));
    EXPECT_TRUE(fs::is_empty(work + "/refined")) << "refined tiles of the earlier run stayed";
    ASSERT_EQ(run_cli("refine --manifest " + work +
                      "/manifest.json --backend serial --quiet "
                      "--skip-existing")
                  .exit_code,
              0);
    ASSERT_EQ(
        run_cli("merge " + work + "/manifest.json " + dir.file("again.las") + " --quiet").exit_code,
        0);
    EXPECT_EQ(read_file_bytes(dir.file("again.las")), read_file_bytes(dir_->file("tiled.las")));
    // One tile again, on one thread: the same file.
    const tiles::TileEntry& tile = manifest_->tiles[manifest_->tiles.size() / 2];
    const std::string refined_tile = tiles::resolve_in(work, tile.refined_file);
    const std::string before = read_file_bytes(refined_tile);
    fs::remove(refined_tile);
    ASSERT_EQ(run_cli("refine --manifest " + work + "/manifest.json --tile " + tile.name +
                          " --backend serial --quiet",
                      "LIDAR_REFINE_THREADS=1")
                  .exit_code,
              0);
    EXPECT_EQ(read_file_bytes(refined_tile), before);
}

TEST_F(TiledCity, AnInterruptedRunIsTakenUpWhereItStopped) {
    TempDir dir("tile_resume");
    fs::copy(dir_->file("work"), dir.file("work"), fs::copy_options::recursive);
    const std::string refined = dir.file("work/" + manifest_->tiles.front().refined_file);
    fs::remove(refined);  // as if the run had stopped before this tile
    const auto again =
        run_cli("refine " + city() + " " + dir.file("out.las") +
                " --tiled --tile-size 30 --backend serial --work-dir " + dir.file("work"));
    ASSERT_EQ(again.exit_code, 0) << again.err;
    EXPECT_NE(again.out.find("taking up"), std::string::npos) << again.out;
    EXPECT_NE(
        again.out.find("1 refined, " + std::to_string(manifest_->tiles.size() - 1) + " skipped"),
        std::string::npos)
        << again.out;
    EXPECT_EQ(read_file_bytes(dir.file("out.las")), read_file_bytes(dir_->file("tiled.las")));
    EXPECT_FALSE(fs::exists(dir.file("work"))) << "the work folder stays without --keep-tiles";

    // Other parameters: tiled afresh, not taken up.
    fs::copy(dir_->file("work"), dir.file("work2"), fs::copy_options::recursive);
    const auto other = run_cli("refine " + city() + " " + dir.file("other.las") +
                               " --tiled --tile-size 30 --steps smooth --backend serial "
                               "--work-dir " +
                               dir.file("work2"));
    ASSERT_EQ(other.exit_code, 0) << other.err;
    EXPECT_EQ(other.out.find("taking up"), std::string::npos) << other.out;
    EXPECT_NE(other.out.find(" 0 skipped"), std::string::npos) << other.out;
}

// The city cut into a west and an east file, the east one with another offset: the same points
// come out as from the one file.
TEST_F(TiledCity, TwoInputsWithOtherOffsetsGiveThePointsOfOne) {
    TempDir dir("tile_two_inputs");
    std::vector<std::uint32_t> west, east;
    for (std::uint32_t i = 0; i < input_->size(); ++i) {
        (input_->world(i).x() < 61.3 ? west : east).push_back(i);
    }
    write_las(dir.file("west.las"), select_points(*input_, west), {});
    write_las(dir.file("east.las"), select_points(*input_, east), {});
    {
        // East: offset x + 1000 m, X - 1000 m / scale: the same coordinates in another frame.
        std::fstream file(dir.file("east.las"), std::ios::in | std::ios::out | std::ios::binary);
        std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(file)), {});
        const double scale = las::load_f64(&bytes[131]);
        las::store_f64(&bytes[155], las::load_f64(&bytes[155]) + 1000.0);
        const std::uint32_t offset = las::load_u32(&bytes[96]);
        const std::uint16_t length = las::load_u16(&bytes[105]);
        const auto shift = static_cast<std::int32_t>(std::llround(1000.0 / scale));
        for (std::size_t i = 0; i < east.size(); ++i) {
            std::uint8_t* x = &bytes[offset + i * length];
            las::store_i32(x, las::load_i32(x) - shift);
        }
        const double max_x = las::load_f64(&bytes[179]);
        (void)max_x;  // bounds are in world coordinates: unchanged
        file.seekp(0);
        file.write(reinterpret_cast<const char*>(bytes.data()),
                   static_cast<std::streamsize>(bytes.size()));
    }
    const auto run = run_cli("refine " + dir.file("west.las") + " " + dir.file("east.las") + " " +
                             dir.file("out.las") +
                             " --tiled --tile-size 30 --backend serial "
                             "--quiet");
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const RefinedCloud two = read_refined(dir.file("out.las"));
    ASSERT_EQ(two.originals.size(), input_->size());
    std::size_t off = 0;
    for (const auto& [gps, p] : two.originals) {
        if ((p.position - merged_->originals.at(gps).position).norm() > 1e-3) ++off;
    }
    EXPECT_LE(static_cast<double>(off), 0.001 * static_cast<double>(input_->size()));
}

TEST_F(TiledCity, ARefinedFileOfAnotherTileIsRefused) {
    TempDir dir("tile_swapped");
    fs::copy(dir_->file("work"), dir.file("work"), fs::copy_options::recursive);
    // The largest tile's refined file in place of a smaller one's: enough points, not its own.
    const auto by_size = [](const tiles::TileEntry& a, const tiles::TileEntry& b) {
        return a.core_points + a.halo_points < b.core_points + b.halo_points;
    };
    const auto largest =
        std::max_element(manifest_->tiles.begin(), manifest_->tiles.end(), by_size);
    const auto smaller =
        std::min_element(manifest_->tiles.begin(), manifest_->tiles.end(), by_size);
    ASSERT_NE(largest, smaller);
    fs::copy_file(dir.file("work/" + largest->refined_file),
                  dir.file("work/" + smaller->refined_file), fs::copy_options::overwrite_existing);
    const auto merged =
        run_cli("merge " + dir.file("work/manifest.json") + " " + dir.file("m.las"));
    EXPECT_EQ(merged.exit_code, 1);
    EXPECT_NE(merged.err.find("is not a refined copy of tile " + smaller->name), std::string::npos)
        << merged.err;
    EXPECT_FALSE(fs::exists(dir.file("m.las")));
    const auto twice = run_cli("tile " + city() + " " + city() + " --output-dir " + dir.file("t"));
    EXPECT_EQ(twice.exit_code, 1);
    EXPECT_NE(twice.err.find("is given twice"), std::string::npos) << twice.err;
}

TEST_F(TiledCity, TheSpacingOfASampleOfBlocksIsTheWholeInputsWithinAFewPercent) {
    TempDir dir("tile_sample");
    const auto r = run_cli("tile " + city() + " --output-dir " + dir.file("w") +
                           " --size 30 --spacing-sample 9000 --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const tiles::TileManifest sampled = tiles::read_manifest(dir.file("w/manifest.json"));
    EXPECT_LT(sampled.spacing_points, manifest_->spacing_points);
    EXPECT_GT(sampled.spacing_points, 2000u);
    EXPECT_NEAR(sampled.spacing, manifest_->spacing, 0.05 * manifest_->spacing);
    EXPECT_NE(sampled.spacing, manifest_->spacing);
}

TEST_F(TiledCity, ABrokenTileFailsAloneAndTheOthersAreRefined) {
    TempDir dir("tile_broken");
    fs::copy(dir_->file("work"), dir.file("work"), fs::copy_options::recursive);
    fs::remove_all(dir.file("work/refined"));
    const tiles::TileEntry& first = manifest_->tiles.front();
    std::ofstream(dir.file("work/" + first.file), std::ios::binary) << "not a LAS file at all";
    const auto r = run_cli("refine --manifest " + dir.file("work/manifest.json") +
                           " --backend serial --report " + dir.file("r.json"));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("not a LAS file"), std::string::npos) << r.err;
    EXPECT_NE(r.out.find(std::to_string(manifest_->tiles.size() - 1) + " refined, 0 skipped, 1 "
                                                                       "failed"),
              std::string::npos)
        << r.out;
    EXPECT_NE(read_file_bytes(dir.file("r.json")).find("not a LAS file"), std::string::npos);
    EXPECT_FALSE(fs::exists(dir.file("work/" + first.refined_file)));
}

TEST_F(TiledCity, AHaloBelowTheReachWarnsWithTheSafeValue) {
    TempDir dir("tile_small_halo");
    const auto run =
        run_cli("tile " + city() + " --output-dir " + dir.file("w") + " --size 30 --halo 2");
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(
        run.err.find("--halo 2 m is less than the " + tiles::exact_number(manifest_->halo) + " m"),
        std::string::npos)
        << run.err;
}

TEST(TileErrors, SayWhatIsWrong) {
    TempDir dir("tile_errors");
    ASSERT_EQ(run_cli("synth gable " + dir.file("g.ply") + " --quiet").exit_code, 0);
    ASSERT_EQ(run_cli("synth gable " + dir.file("g.las") + " --quiet").exit_code, 0);
    const auto expect = [](const testing::CliResult& r, int code, const std::string& fragment) {
        EXPECT_EQ(r.exit_code, code) << r.err;
        EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
    };
    expect(run_cli("tile " + dir.file("g.las")), 2, "--output-dir DIR is required");
    expect(run_cli("tile --output-dir " + dir.file("w")), 2, "expected INPUT.las");
    expect(run_cli("tile " + dir.file("g.ply") + " --output-dir " + dir.file("w")), 1,
           "is not a LAS file");
    expect(run_cli("tile " + dir.file("missing.las") + " --output-dir " + dir.file("w")), 1,
           "cannot open");
    expect(run_cli("tile " + dir.file("g.las") + " --output-dir " + dir.file("w") +
                   " --size 10 "
                   "--halo 20"),
           2, "--halo 20");
    expect(run_cli("tile " + dir.file("g.las") + " --output-dir " + dir.file("w") + " --classes 9"),
           1, "no point of the classes 9");
    expect(run_cli("tile " + dir.file("g.las") + " --output-dir " + dir.file("w") + " --beta 99"),
           2, "beta");

    ASSERT_EQ(run_cli("tile " + dir.file("g.las") + " --output-dir " + dir.file("w") + " --quiet")
                  .exit_code,
              0);
    const std::string manifest = dir.file("w/manifest.json");
    expect(run_cli("merge " + manifest + " " + dir.file("m.las")), 1, "is not refined");
    EXPECT_FALSE(fs::exists(dir.file("m.las")));
    expect(run_cli("refine --manifest " + manifest + " --beta 1.5"), 2,
           "the parameters come from the manifest");
    expect(run_cli("refine --manifest " + manifest + " --tile tile_99_99"), 2,
           "no tile 'tile_99_99'");
    expect(run_cli("refine --manifest " + manifest + " " + dir.file("g.las")), 2, "takes no INPUT");
    expect(run_cli("refine " + dir.file("g.las") + " " + dir.file("o.las") + " --halo 3"), 2,
           "belong to --tiled");
    expect(run_cli("refine " + dir.file("g.las") + " " + dir.file("o.ply") + " --tiled"), 2,
           "is a .las file");
    ASSERT_EQ(run_cli("refine --manifest " + manifest + " --quiet --backend serial").exit_code, 0);
    expect(run_cli("merge " + manifest + " " + dir.file("m.ply")), 1, "is a .las file");
    ASSERT_EQ(run_cli("merge " + manifest + " " + dir.file("m.las") + " --quiet").exit_code, 0);
    // A refined tile that is another file: refused, and no output.
    const tiles::TileManifest m = tiles::read_manifest(manifest);
    ASSERT_EQ(
        run_cli("synth plane " + dir.file("w/" + m.tiles[0].refined_file) + " --keep 0.01 --quiet")
            .exit_code,
        0);
    expect(run_cli("merge " + manifest + " " + dir.file("m2.las")), 1, "not a refined copy");
    EXPECT_FALSE(fs::exists(dir.file("m2.las")));
    std::ofstream(manifest) << "{ broken";
    expect(run_cli("merge " + manifest + " " + dir.file("m3.las")), 1, "manifest");
    expect(run_cli("refine --manifest " + manifest), 1, "manifest");
}

TEST(TileErrors, ASizeThatMakesAFileForEveryFewPointsIsRefused) {
    TempDir dir("tile_tiny");
    ASSERT_EQ(run_cli("synth tile " + dir.file("t.las") + " --points 250000 --quiet").exit_code, 0);
    const auto r = run_cli("tile " + dir.file("t.las") + " --output-dir " + dir.file("w") +
                           " --size 0.05 "
                           "--halo 0");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("tiles are meant to hold"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir.file("w/tiles")));
}

TEST(TileErrors, InputsOfOtherFormatsAreRefused) {
    TempDir dir("tile_formats");
    ASSERT_EQ(run_cli("synth gable " + dir.file("a.las") + " --quiet").exit_code, 0);
    ASSERT_EQ(run_cli("refine " + dir.file("a.las") + " " + dir.file("b.las") +
                      " --steps smooth --backend serial --quiet")
                  .exit_code,
              0);  // b.las carries normals and labels: longer records
    const auto r = run_cli("tile " + dir.file("a.las") + " " + dir.file("b.las") +
                           " --output-dir " + dir.file("w"));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("-byte records"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir.file("w/manifest.json")));
}

}  // namespace
}  // namespace lidar_refine
