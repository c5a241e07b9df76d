// The renderer of `lidar-refine render` on clouds built here: the camera's orientation, the
// colour maps, and pictures whose pixels are checked (a flat roof in one colour, a gable roof in
// two split at the ridge), degenerate clouds, and byte-identical PNGs.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "core/constants.hpp"
#include "lidar_refine/point_cloud.hpp"
#include "render/camera.hpp"
#include "render/colour_maps.hpp"
#include "render/local_spacing.hpp"
#include "render/picture.hpp"
#include "render/png_writer.hpp"
#include "render/point_colours.hpp"
#include "render/splat_renderer.hpp"

namespace lidar_refine::render {
namespace {

const Rgb kWhite{255, 255, 255};
constexpr double kSpacing = 0.5;

// A grid of 40 x 40 points at 0.5 m, cell centres (0.25, 0.25) .. (19.75, 19.75), so no point
// lies on x = 10, the gable's ridge. `height(x)` gives z and `normal(x)` the unit normal.
template <typename Height, typename Normal>
PointCloud grid_roof(Height height, Normal normal) {
    std::vector<Eigen::Vector3d> world;
    std::vector<Eigen::Vector3d> normals;
    for (int i = 0; i < 40; ++i) {
        for (int j = 0; j < 40; ++j) {
            const double x = 0.25 + kSpacing * i;
            const double y = 0.25 + kSpacing * j;
            world.emplace_back(x + 85000.0, y + 445000.0, height(x));
            normals.push_back(normal(x));
        }
    }
    PointCloud cloud = make_point_cloud(world);
    cloud.normals = normals;
    return cloud;
}

PointCloud flat_roof() {
    return grid_roof([](double) { return 10.0; },
                     [](double) { return Eigen::Vector3d(0.0, 0.0, 1.0); });
}

// Ridge along y at x = 10, 30 degree pitch: the west face (x < 10) rises to the east, so its
// normal leans west, (-sin 30, 0, cos 30); the east face mirrors it.
PointCloud gable_roof() {
    const double tan30 = std::tan(kPi / 6.0);
    return grid_roof(
        [tan30](double x) { return 10.0 + tan30 * (10.0 - std::abs(x - 10.0)); },
        [](double x) { return Eigen::Vector3d(x < 10.0 ? -0.5 : 0.5, 0.0, std::sqrt(0.75)); });
}

// A panel as the command builds it: discs sized by each point's local spacing.
Panel panel_of(const PointCloud& cloud, const std::vector<Rgb>& colours, double spacing) {
    Panel panel;
    panel.cloud = &cloud;
    panel.colours = colours;
    panel.spacing = spacing;
    panel.local_spacing = local_spacings(cloud, spacing);
    return panel;
}

Picture draw_one(const PointCloud& cloud, const std::vector<Rgb>& colours, const ViewAngles& view,
                 bool shading = true) {
    PictureOptions options;
    options.view = view;
    options.width = 400;
    options.shading = shading;
    return draw_picture({panel_of(cloud, colours, kSpacing)}, options);
}

std::map<std::uint32_t, int> colour_counts(const Image& image, int x0, int x1) {
    std::map<std::uint32_t, int> counts;
    for (int y = 0; y < image.height(); ++y) {
        for (int x = x0; x < x1; ++x) {
            const Rgb c = image.at(x, y);
            if (c != kWhite) ++counts[(c.r << 16) | (c.g << 8) | c.b];
        }
    }
    return counts;
}

TEST(RenderCamera, TopViewPutsNorthUpAndEastRight) {
    const WorldBox box{{0.0, 0.0, 0.0}, {10.0, 10.0, 1.0}};
    const Camera camera(top_view(), box, 200, 800, 0);
    const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    const ScreenPoint centre = camera.project(origin, {5.0, 5.0, 0.0});
    const ScreenPoint north = camera.project(origin, {5.0, 9.0, 0.0});
    const ScreenPoint east = camera.project(origin, {9.0, 5.0, 0.0});
    const ScreenPoint high = camera.project(origin, {5.0, 5.0, 1.0});
    EXPECT_LT(north.y, centre.y);
    EXPECT_NEAR(north.x, centre.x, 1e-9);
    EXPECT_GT(east.x, centre.x);
    EXPECT_LT(high.depth, centre.depth) << "a higher point is nearer to a camera above";
    // A square box fills the 200-pixel width: 20 pixels per metre, and a square panel.
    EXPECT_NEAR(camera.scale(), 20.0, 1e-9);
    EXPECT_EQ(camera.panel_height(), 200);
}

TEST(RenderCamera, ObliqueViewSeesTheNearSideLowerAndNearer) {
    // Looking north from the south, 35 degrees down: the south edge is nearer and lower.
    const WorldBox box{{0.0, 0.0, 0.0}, {10.0, 10.0, 0.0}};
    const Camera camera({0.0, 35.0}, box, 200, 800, 0);
    const ScreenPoint south = camera.project(Eigen::Vector3d::Zero(), {5.0, 0.0, 0.0});
    const ScreenPoint north = camera.project(Eigen::Vector3d::Zero(), {5.0, 10.0, 0.0});
    EXPECT_GT(south.y, north.y);
    EXPECT_LT(south.depth, north.depth);
    // The ground square is foreshortened by sin 35 vertically.
    EXPECT_NEAR((south.y - north.y) / camera.scale(), 10.0 * std::sin(35.0 * kPi / 180.0), 1e-9);
}

TEST(RenderCamera, APointGetsAFieldOfViewOfOneMetre) {
    const Eigen::Vector3d p(3.0, 4.0, 5.0);
    const Camera camera({30.0, 35.0}, {p, p}, 100, 400, 0);
    EXPECT_TRUE(std::isfinite(camera.scale()));
    EXPECT_GT(camera.scale(), 0.0);
    const ScreenPoint s = camera.project(p, Eigen::Vector3d::Zero());
    EXPECT_NEAR(s.x, 50.0, 1e-9);
}

TEST(RenderColours, NormalColourIsHalfNPlusOneAndTurnsNormalsUp) {
    EXPECT_EQ(normal_colour({0.0, 0.0, 1.0}), (Rgb{128, 128, 255}));
    EXPECT_EQ(normal_colour({0.0, 0.0, -1.0}), (Rgb{128, 128, 255}));
    // (n + 1) / 2 * 255, rounded: (0.28, -0.96, 0) -> (163.2, 5.1, 127.5) -> (163, 5, 128); a
    // downward normal is turned up first: (0, -0.28, -0.96) -> (0, 0.28, 0.96) -> (128, 163, 250).
    EXPECT_EQ(normal_colour({0.28, -0.96, 0.0}), (Rgb{163, 5, 128}));
    EXPECT_EQ(normal_colour({0.0, -0.28, -0.96}), (Rgb{128, 163, 250}));
}

TEST(RenderColours, RampsAreClampedAndRangesOfOneValueSitMidway) {
    EXPECT_EQ(height_ramp(-1.0), height_ramp(0.0));
    EXPECT_EQ(height_ramp(2.0), height_ramp(1.0));
    EXPECT_NE(height_ramp(0.0), height_ramp(1.0));
    EXPECT_EQ(grey_ramp(1.0), kWhite);
    const ValueRange one = robust_range({4.0, 4.0, 4.0});
    EXPECT_DOUBLE_EQ(one.fraction(4.0), 0.5);
    EXPECT_DOUBLE_EQ((ValueRange{0.0, 2.0}.fraction(1.0)), 0.5);
}

TEST(RenderColours, NearestDistancesAcrossOrigins) {
    PointCloud reference = make_point_cloud({{100.0, 0.0, 0.0}, {110.0, 0.0, 0.0}});
    PointCloud moved = make_point_cloud({{100.0, 3.0, 4.0}, {109.0, 0.0, 0.0}, {500.0, 0.0, 0.0}});
    const auto d = nearest_distances(moved, reference);
    ASSERT_EQ(d.size(), 3u);
    EXPECT_NEAR(d[0], 5.0, 1e-12);
    EXPECT_NEAR(d[1], 1.0, 1e-12);
    EXPECT_NEAR(d[2], 390.0, 1e-12);
}

TEST(RenderPicture, FlatRoofByHeightIsOneColourAndContinuous) {
    const PointCloud roof = flat_roof();
    ColourContext context;
    context.heights = robust_range(point_heights(roof));
    for (const ViewAngles& view : {top_view(), ViewAngles{30.0, 35.0}}) {
        const Picture picture = draw_one(roof, colour_points(roof, context), view);
        const auto counts = colour_counts(picture.image, 0, picture.image.width());
        ASSERT_EQ(counts.size(), 1u) << "a flat roof has one height and one normal";
        // The discs close the surface: the roof covers most of the picture in the top view.
        if (view.elevation_deg == 90.0) {
            const double covered = counts.begin()->second;
            EXPECT_GT(covered, 0.8 * picture.image.width() * picture.image.height());
            EXPECT_NE(picture.image.at(picture.image.width() / 2, picture.image.height() / 2),
                      kWhite);
        }
    }
}

TEST(RenderPicture, GableRoofByNormalSplitsAtTheRidge) {
    const PointCloud roof = gable_roof();
    ColourContext context;
    context.mode = ColourMode::kNormal;
    const auto colours = colour_points(roof, context);
    for (bool shading : {false, true}) {
        const Picture picture = draw_one(roof, colours, top_view(), shading);
        const Image& image = picture.image;
        // The ridge is the picture's middle column; discs reach one radius across it.
        const int ridge = image.width() / 2;
        const int reach = static_cast<int>(std::ceil(picture.disc_diameter_px[0] / 2.0)) + 1;
        const auto west = colour_counts(image, 0, ridge - reach);
        const auto east = colour_counts(image, ridge + reach, image.width());
        ASSERT_EQ(west.size(), 1u);
        ASSERT_EQ(east.size(), 1u);
        EXPECT_NE(west.begin()->first, east.begin()->first);
        if (!shading) {
            const Rgb w = normal_colour({-0.5, 0.0, std::sqrt(0.75)});
            EXPECT_EQ(west.begin()->first,
                      static_cast<std::uint32_t>((w.r << 16) | (w.g << 8) | w.b));
        }
    }
}

TEST(RenderPicture, ShadingFollowsTheLight) {
    // The light comes from the north-west: a face turned west is brighter than one turned east.
    const Eigen::Vector3d forward(0.0, 0.0, -1.0);
    EXPECT_GT(lambert_shade({-0.5, 0.0, 0.866}, forward),
              lambert_shade({0.5, 0.0, 0.866}, forward));
    // A normal pointing away from the camera is turned toward it first.
    EXPECT_DOUBLE_EQ(lambert_shade({0.0, 0.0, -1.0}, forward),
                     lambert_shade({0.0, 0.0, 1.0}, forward));
}

TEST(RenderPicture, NearerPointsHideFartherOnes) {
    // Two points over each other in the top view: the higher one's colour wins, in either order.
    const Rgb red{255, 0, 0};
    const Rgb blue{0, 0, 255};
    for (bool high_first : {true, false}) {
        PointCloud cloud = make_point_cloud(
            {{0.0, 0.0, high_first ? 5.0 : 1.0}, {0.0, 0.0, high_first ? 1.0 : 5.0}});
        const std::vector<Rgb> colours =
            high_first ? std::vector<Rgb>{red, blue} : std::vector<Rgb>{blue, red};
        PictureOptions options;
        options.view = top_view();
        options.width = 64;
        options.shading = false;
        const Picture picture = draw_picture({panel_of(cloud, colours, 0.0)}, options);
        EXPECT_EQ(picture.image.at(32, picture.image.height() / 2), red);
    }
}

TEST(RenderPicture, DegenerateCloudsDraw) {
    // One point, and many copies of one point: no spacing, no normals, still a picture.
    for (std::size_t copies : {std::size_t{1}, std::size_t{50}}) {
        const PointCloud cloud =
            make_point_cloud(std::vector<Eigen::Vector3d>(copies, Eigen::Vector3d(1e5, 4e6, 7.0)));
        const std::vector<Rgb> colours(cloud.size(), Rgb{10, 20, 30});
        const Picture picture = draw_picture({panel_of(cloud, colours, 0.0)}, PictureOptions{});
        EXPECT_EQ(picture.image.width(), 1024);
        EXPECT_EQ(colour_counts(picture.image, 0, picture.image.width()).size(), 1u);
    }
}

TEST(RenderPicture, ComparePanelsShareTheCamera) {
    // The same roof twice: both panels identical, side by side.
    const PointCloud roof = flat_roof();
    const std::vector<Rgb> colours(roof.size(), Rgb{200, 0, 0});
    PictureOptions options;
    options.view = top_view();
    options.width = 408;
    const Picture picture = draw_picture(
        {panel_of(roof, colours, kSpacing), panel_of(roof, colours, kSpacing)}, options);
    const int panel = (408 - 8) / 2;
    for (int y = 0; y < picture.image.height(); ++y) {
        for (int x = 0; x < panel; ++x) {
            ASSERT_EQ(picture.image.at(x, y), picture.image.at(x + panel + 8, y));
        }
    }
}

TEST(RenderPicture, LocalSpacingIsTheGridSpacingInsideAndBoundedOutside) {
    // Inside a grid of spacing s the 8 nearest are 4 at s and 4 at sqrt(2) s, so the local
    // spacing is sqrt(2) s sqrt(pi / 8) = 0.886 s; an isolated point is capped at 2 s.
    PointCloud roof = flat_roof();
    const auto inside = local_spacings(roof, kSpacing);
    ASSERT_EQ(inside.size(), roof.size());
    EXPECT_NEAR(inside[20 * 40 + 20], std::sqrt(2.0) * kSpacing * std::sqrt(kPi / 8.0), 1e-9);
    append_inserted_point(roof, {500.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, PointLabel::kInsertedInterior,
                          0);
    EXPECT_DOUBLE_EQ(local_spacings(roof, kSpacing).back(), kMaxLocalSpacing * kSpacing);
    EXPECT_TRUE(local_spacings(roof, 0.0).empty());
}

TEST(RenderPng, SamePictureGivesSameBytes) {
    const PointCloud roof = gable_roof();
    ColourContext context;
    context.heights = robust_range(point_heights(roof));
    const std::string first =
        encode_png(draw_one(roof, colour_points(roof, context), {30.0, 35.0}).image);
    const std::string second =
        encode_png(draw_one(roof, colour_points(roof, context), {30.0, 35.0}).image);
    EXPECT_EQ(first, second);
    ASSERT_GT(first.size(), 8u);
    EXPECT_EQ(first.substr(1, 3), "PNG");
    EXPECT_EQ(first.find("tIME"), std::string::npos) << "no time stamp";
}

}  // namespace
}  // namespace lidar_refine::render
