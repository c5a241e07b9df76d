#include "render/png_writer.hpp"

#include <png.h>

#include <csetjmp>
#include <cstddef>
#include <vector>

#include "io/atomic_file.hpp"
#include "lidar_refine/error.hpp"

namespace lidar_refine::render {
namespace {

struct PngSink {
    std::string bytes;
    bool out_of_memory = false;
};

// libpng is C: nothing may unwind through it, so a failed append is recorded and reported
// after libpng returns.
void append_to_sink(png_structp png, png_bytep data, png_size_t length) {
    auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
    if (sink->out_of_memory) return;
    try {
        sink->bytes.append(reinterpret_cast<const char*>(data), length);
    } catch (...) {
        sink->out_of_memory = true;
    }
}

void flush_nothing(png_structp) {}

// Runs libpng's encoder; false on a libpng error. Every object with a destructor lives in the
// caller, since libpng reports errors by longjmp back to here.
bool run_encoder(png_structp png, png_infop info, const Image& image, std::vector<png_bytep>& rows,
                 PngSink& sink) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_set_write_fn(png, &sink, append_to_sink, flush_nothing);
    png_set_IHDR(png, info, static_cast<png_uint_32>(image.width()),
                 static_cast<png_uint_32>(image.height()), 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 9);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_ALL_FILTERS);
    png_write_info(png, info);
    png_write_image(png, rows.data());
    png_write_end(png, nullptr);
    return true;
}

}  // namespace

std::string encode_png(const Image& image) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    if (png == nullptr) throw IoError("png: cannot start libpng's encoder");
    png_infop info = png_create_info_struct(png);
    if (info == nullptr) {
        png_destroy_write_struct(&png, nullptr);
        throw IoError("png: cannot start libpng's encoder");
    }
    std::vector<png_bytep> rows(static_cast<std::size_t>(image.height()));
    for (int y = 0; y < image.height(); ++y) {
        // libpng's row type is not const, but writing only reads the rows.
        rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(image.row(y));
    }
    PngSink sink;
    const bool encoded = run_encoder(png, info, image, rows, sink);
    png_destroy_write_struct(&png, &info);
    if (!encoded) throw IoError("png: libpng failed to encode the picture");
    if (sink.out_of_memory) throw IoError("png: out of memory while encoding the picture");
    return std::move(sink.bytes);
}

void write_png(const std::string& path, const Image& image) {
    const std::string bytes = encode_png(image);
    AtomicFile file(path);
    file.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    file.commit();
}

}  // namespace lidar_refine::render
