#include "render/image.hpp"

#include <algorithm>

namespace lidar_refine::render {

Image::Image(int width, int height, Rgb background)
    : width_(width),
      height_(height),
      pixels_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3) {
    for (std::size_t i = 0; i < pixels_.size(); i += 3) {
        pixels_[i] = background.r;
        pixels_[i + 1] = background.g;
        pixels_[i + 2] = background.b;
    }
}

Rgb Image::at(int x, int y) const {
    const std::size_t i = offset(x, y);
    return {pixels_[i], pixels_[i + 1], pixels_[i + 2]};
}

void Image::set(int x, int y, Rgb colour) {
    const std::size_t i = offset(x, y);
    pixels_[i] = colour.r;
    pixels_[i + 1] = colour.g;
    pixels_[i + 2] = colour.b;
}

void draw_colour_bar(Image& image, int x, int y, int width, int height,
                     const std::function<Rgb(double)>& ramp, Rgb frame) {
    if (width < 3 || height < 3) return;
    const int x_end = std::min(x + width, image.width());
    const int y_end = std::min(y + height, image.height());
    for (int row = std::max(y, 0); row < y_end; ++row) {
        for (int col = std::max(x, 0); col < x_end; ++col) {
            const bool on_frame =
                row == y || row == y + height - 1 || col == x || col == x + width - 1;
            const double t = static_cast<double>(col - x - 1) / static_cast<double>(width - 3);
            image.set(col, row, on_frame ? frame : ramp(std::clamp(t, 0.0, 1.0)));
        }
    }
}

}  // namespace lidar_refine::render
