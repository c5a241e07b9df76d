#pragma once
// An 8-bit RGB picture in memory, row 0 at the top: what the splat renderer draws into and the
// PNG writer encodes.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace lidar_refine::render {

struct Rgb {
    std::uint8_t r = 0;
    std::uint8_t g = 0;
    std::uint8_t b = 0;

    bool operator==(const Rgb& other) const { return r == other.r && g == other.g && b == other.b; }
    bool operator!=(const Rgb& other) const { return !(*this == other); }
};

class Image {
  public:
    /// A `width` x `height` picture filled with `background`.
    Image(int width, int height, Rgb background);

    int width() const { return width_; }
    int height() const { return height_; }
    Rgb at(int x, int y) const;
    void set(int x, int y, Rgb colour);
    /// Row `y` as width * 3 bytes r, g, b.
    const std::uint8_t* row(int y) const { return pixels_.data() + offset(0, y); }

  private:
    std::size_t offset(int x, int y) const {
        return (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                static_cast<std::size_t>(x)) *
               3;
    }

    int width_;
    int height_;
    std::vector<std::uint8_t> pixels_;
};

/// Draws a horizontal colour bar: the rectangle [x, x + width) x [y, y + height), clipped to the
/// picture, with ramp(0) at its left end and ramp(1) at its right end, framed in `frame`.
void draw_colour_bar(Image& image, int x, int y, int width, int height,
                     const std::function<Rgb(double)>& ramp, Rgb frame);

}  // namespace lidar_refine::render
