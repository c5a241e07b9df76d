#include "io/ply_body.hpp"

#include <algorithm>
#include <limits>

#include "io/text_io.hpp"
#include "lidar_refine/error.hpp"

namespace lidar_refine {
namespace {

// Bytes the binary instances of `element` occupy from `offset`; lists are walked one by one.
std::size_t binary_element_bytes(const std::string& bytes, std::size_t offset,
                                 const PlyElement& element, const std::string& path) {
    const std::size_t available = bytes.size() - offset;
    const auto truncated = [&](std::uint64_t instance) {
        return IoError("ply: '" + path + "' is truncated inside element '" + element.name +
                       "' (instance " + std::to_string(instance) + " of " +
                       std::to_string(element.count) + ")");
    };
    if (!element.has_list()) {
        const std::size_t size = element.record_size();
        if (size != 0 && element.count > available / size) throw truncated(available / size);
        return static_cast<std::size_t>(element.count) * size;
    }
    const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data()) + offset;
    std::size_t used = 0;
    for (std::uint64_t i = 0; i < element.count; ++i) {
        for (const auto& property : element.properties) {
            std::size_t size =
                ply_type_size(property.is_list ? property.count_type : property.type);
            if (size > available - used) throw truncated(i);
            if (property.is_list) {
                const double length = load_ply_value(property.count_type, data + used);
                if (length < 0) {
                    throw IoError("ply: '" + path + "' element '" + element.name + "' instance " +
                                  std::to_string(i) + " has a negative list length");
                }
                used += size;
                size = static_cast<std::size_t>(length) * ply_type_size(property.type);
                if (size > available - used) throw truncated(i);
            }
            used += size;
        }
    }
    return used;
}

// Walks the non-blank data lines of an ascii body, counting file lines for messages.
class AsciiLines {
  public:
    AsciiLines(const std::string& bytes, std::size_t offset) : bytes_(bytes), next_(offset) {
        line_number_ = 1 + static_cast<std::size_t>(std::count(
                               bytes.begin(), bytes.begin() + static_cast<long>(offset), '\n'));
    }
    bool next(std::string_view& line) {
        while (next_ < bytes_.size()) {
            std::size_t end = bytes_.find('\n', next_);
            if (end == std::string::npos) end = bytes_.size();
            line = trim(std::string_view(bytes_).substr(next_, end - next_));
            current_ = line_number_++;
            next_ = end + 1;
            if (!line.empty()) return true;
        }
        return false;
    }
    std::size_t line_number() const { return current_; }
    std::size_t remaining_bytes() const { return bytes_.size() - std::min(next_, bytes_.size()); }

  private:
    const std::string& bytes_;
    std::size_t next_;
    std::size_t line_number_ = 1;
    std::size_t current_ = 0;
};

void parse_ascii_vertex(const std::string& path, const PlyElement& vertex, std::uint64_t index,
                        std::size_t line_number, std::string_view line, std::uint8_t* record) {
    const auto where = [&] {
        return "ply: '" + path + "' line " + std::to_string(line_number) + " (vertex " +
               std::to_string(index) + "): ";
    };
    std::size_t count = 0;
    const std::size_t expected = vertex.properties.size();
    for_each_token(line, [&](std::string_view token) {
        if (count >= expected) {
            ++count;
            return true;
        }
        const PlyProperty& property = vertex.properties[count];
        if (!parse_ply_token(property.type, token, record + property.offset)) {
            throw IoError(where() + "value " + quote_token(token) + " of property '" +
                          property.name + "' is not a valid " + ply_type_name(property.type));
        }
        ++count;
        return true;
    });
    if (count != expected) {
        throw IoError(where() + "expected " + std::to_string(expected) + " values, found " +
                      std::to_string(count));
    }
}

}  // namespace

std::vector<std::uint8_t> read_binary_vertices(const std::string& bytes, const PlyHeader& header,
                                               const PlyElement& vertex, const std::string& path) {
    std::size_t offset = header.data_offset;
    for (const auto& element : header.elements) {
        if (&element == &vertex) break;
        offset += binary_element_bytes(bytes, offset, element, path);
    }
    const std::size_t record_size = vertex.record_size();
    const std::size_t available = bytes.size() - offset;
    if (vertex.count > available / record_size) {
        const std::uint64_t expected = vertex.count * record_size;
        const bool overflow =
            vertex.count > std::numeric_limits<std::uint64_t>::max() / record_size;
        throw IoError(
            "ply: '" + path + "' is truncated: the header declares " +
            std::to_string(vertex.count) + " vertices of " + std::to_string(record_size) +
            " bytes (" + (overflow ? std::string("more than 2^64") : std::to_string(expected)) +
            " bytes) but only " + std::to_string(available) + " bytes of vertex data are there");
    }
    const auto* begin = reinterpret_cast<const std::uint8_t*>(bytes.data()) + offset;
    return std::vector<std::uint8_t>(begin, begin + vertex.count * record_size);
}

std::vector<std::uint8_t> read_ascii_vertices(const std::string& bytes, const PlyHeader& header,
                                              const PlyElement& vertex, const std::string& path) {
    AsciiLines lines(bytes, header.data_offset);
    std::string_view line;
    for (const auto& element : header.elements) {
        if (&element == &vertex) break;
        for (std::uint64_t i = 0; i < element.count; ++i) {
            if (!lines.next(line)) {
                throw IoError("ply: '" + path + "' ends inside element '" + element.name +
                              "' (after " + std::to_string(i) + " of " +
                              std::to_string(element.count) + " lines)");
            }
        }
    }
    const std::size_t record_size = vertex.record_size();
    std::vector<std::uint8_t> records;
    // Each value takes at least two bytes of text, which bounds what a lying count can reserve.
    const std::size_t plausible = lines.remaining_bytes() / (2 * vertex.properties.size()) + 1;
    records.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(vertex.count, plausible)) *
                    record_size);
    for (std::uint64_t i = 0; i < vertex.count; ++i) {
        if (!lines.next(line)) {
            throw IoError("ply: '" + path + "' ends after " + std::to_string(i) + " of " +
                          std::to_string(vertex.count) + " vertices");
        }
        records.resize(records.size() + record_size);
        parse_ascii_vertex(path, vertex, i, lines.line_number(), line,
                           records.data() + records.size() - record_size);
    }
    return records;
}

}  // namespace lidar_refine
