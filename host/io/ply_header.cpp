#include "io/ply_header.hpp"

#include <charconv>
#include <cstring>
#include <limits>
#include <string>
#include <unordered_set>

#include "io/text_io.hpp"
#include "lidar_refine/error.hpp"

namespace lidar_refine {
namespace {

struct TypeInfo {
    PlyType type;
    const char* name;
    const char* alias;
    std::size_t size;
};

constexpr TypeInfo kTypes[] = {
    {PlyType::kInt8, "char", "int8", 1},        {PlyType::kUint8, "uchar", "uint8", 1},
    {PlyType::kInt16, "short", "int16", 2},     {PlyType::kUint16, "ushort", "uint16", 2},
    {PlyType::kInt32, "int", "int32", 4},       {PlyType::kUint32, "uint", "uint32", 4},
    {PlyType::kFloat32, "float", "float32", 4}, {PlyType::kFloat64, "double", "float64", 8},
};

const TypeInfo& info(PlyType type) { return kTypes[static_cast<std::size_t>(type)]; }

std::uint64_t load_le(const std::uint8_t* bytes, std::size_t size) {
    std::uint64_t bits = 0;
    for (std::size_t i = 0; i < size; ++i) bits |= std::uint64_t{bytes[i]} << (8 * i);
    return bits;
}

void store_le(std::uint64_t bits, std::uint8_t* bytes, std::size_t size) {
    for (std::size_t i = 0; i < size; ++i) bytes[i] = static_cast<std::uint8_t>(bits >> (8 * i));
}

template <typename T, typename Bits>
T bit_cast_to(Bits bits) {
    static_assert(sizeof(T) == sizeof(Bits));
    T value;
    std::memcpy(&value, &bits, sizeof value);
    return value;
}

// Integer ranges of the PLY integer types, indexed like kTypes.
constexpr std::int64_t kIntMin[] = {-128, 0, -32768, 0, std::numeric_limits<std::int32_t>::min(),
                                    0};
constexpr std::int64_t kIntMax[] = {127,
                                    255,
                                    32767,
                                    65535,
                                    std::numeric_limits<std::int32_t>::max(),
                                    std::numeric_limits<std::uint32_t>::max()};

[[noreturn]] void header_error(const std::string& path, std::size_t line,
                               const std::string& problem) {
    throw IoError("ply: '" + path + "' header line " + std::to_string(line) + ": " + problem);
}

std::vector<std::string_view> split_words(std::string_view line) {
    std::vector<std::string_view> words;
    for_each_token(line, [&](std::string_view word) {
        words.push_back(word);
        return true;
    });
    return words;
}

// The text after the keyword, e.g. "made by X" in "comment made by X".
std::string rest_after_keyword(std::string_view line, std::string_view keyword) {
    return std::string(trim(line.substr(keyword.size())));
}

PlyType parse_type(const std::string& path, std::size_t line, std::string_view name) {
    PlyType type{};
    if (!ply_type_from_name(name, type)) {
        header_error(path, line,
                     "unknown property type " + quote_token(name) +
                         " (expected char, uchar, short, ushort, int, uint, float, double or "
                         "int8 ... float64)");
    }
    return type;
}

// What parse_property needs of the element being declared, kept as its properties arrive so
// that a header of n properties parses in O(n) (a linear search per property made 160,000
// properties take 41 s).
struct ElementBeingParsed {
    std::unordered_set<std::string> names;
    std::size_t record_size = 0;  // bytes of the scalar properties so far
};

void parse_property(const std::string& path, std::size_t line,
                    const std::vector<std::string_view>& words, PlyHeader& header,
                    ElementBeingParsed& current) {
    if (header.elements.empty()) header_error(path, line, "property before any element");
    PlyProperty property;
    if (words.size() >= 2 && words[1] == "list") {
        if (words.size() != 5) header_error(path, line, "expected 'property list COUNT ITEM NAME'");
        property.is_list = true;
        property.count_type = parse_type(path, line, words[2]);
        if (ply_type_is_float(property.count_type)) {
            header_error(path, line, "list length type must be an integer type");
        }
        property.type = parse_type(path, line, words[3]);
        property.name = std::string(words[4]);
    } else {
        if (words.size() != 3) header_error(path, line, "expected 'property TYPE NAME'");
        property.type = parse_type(path, line, words[1]);
        property.name = std::string(words[2]);
    }
    PlyElement& element = header.elements.back();
    if (!current.names.insert(property.name).second) {
        header_error(
            path, line,
            "property '" + property.name + "' appears twice in element '" + element.name + "'");
    }
    property.offset = current.record_size;
    if (!property.is_list) current.record_size += ply_type_size(property.type);
    element.properties.push_back(std::move(property));
}

void parse_element(const std::string& path, std::size_t line,
                   const std::vector<std::string_view>& words, PlyHeader& header) {
    if (words.size() != 3) header_error(path, line, "expected 'element NAME COUNT'");
    PlyElement element;
    element.name = std::string(words[1]);
    element.header_line = line;
    const std::string_view count = words[2];
    const auto result = std::from_chars(count.data(), count.data() + count.size(), element.count);
    if (result.ec != std::errc() || result.ptr != count.data() + count.size()) {
        header_error(path, line, "element count " + quote_token(count) + " is not a number");
    }
    for (const auto& other : header.elements) {
        if (other.name == element.name) {
            header_error(path, line, "element '" + element.name + "' appears twice");
        }
    }
    header.elements.push_back(std::move(element));
}

void parse_format(const std::string& path, std::size_t line, std::string_view text,
                  const std::vector<std::string_view>& words, PlyHeader& header) {
    if (words.size() == 3 && words[2] == "1.0") {
        if (words[1] == "ascii") {
            header.encoding = PlyEncoding::kAscii;
            return;
        }
        if (words[1] == "binary_little_endian") {
            header.encoding = PlyEncoding::kBinaryLittleEndian;
            return;
        }
        if (words[1] == "binary_big_endian") {
            header_error(path, line,
                         "binary_big_endian PLY is not supported; convert it to "
                         "binary_little_endian or ascii first");
        }
    }
    header_error(path, line,
                 "unknown format line " + quote_token(text) +
                     " (expected 'format ascii 1.0' or 'format binary_little_endian 1.0')");
}

}  // namespace

std::size_t ply_type_size(PlyType type) { return info(type).size; }

const char* ply_type_name(PlyType type) { return info(type).name; }

bool ply_type_from_name(std::string_view name, PlyType& type) {
    for (const auto& entry : kTypes) {
        if (name == entry.name || name == entry.alias) {
            type = entry.type;
            return true;
        }
    }
    return false;
}

bool ply_type_is_float(PlyType type) {
    return type == PlyType::kFloat32 || type == PlyType::kFloat64;
}

double load_ply_value(PlyType type, const std::uint8_t* bytes) {
    const std::uint64_t bits = load_le(bytes, info(type).size);
    switch (type) {
        case PlyType::kInt8:
            return static_cast<std::int8_t>(bits);
        case PlyType::kUint8:
            return static_cast<std::uint8_t>(bits);
        case PlyType::kInt16:
            return static_cast<std::int16_t>(bits);
        case PlyType::kUint16:
            return static_cast<std::uint16_t>(bits);
        case PlyType::kInt32:
            return static_cast<std::int32_t>(bits);
        case PlyType::kUint32:
            return static_cast<std::uint32_t>(bits);
        case PlyType::kFloat32:
            return bit_cast_to<float>(static_cast<std::uint32_t>(bits));
        case PlyType::kFloat64:
            return bit_cast_to<double>(bits);
    }
    return 0.0;
}

void store_ply_float64(double value, std::uint8_t* bytes) {
    store_le(bit_cast_to<std::uint64_t>(value), bytes, 8);
}

void store_ply_float32(float value, std::uint8_t* bytes) {
    store_le(bit_cast_to<std::uint32_t>(value), bytes, 4);
}

bool parse_ply_token(PlyType type, std::string_view token, std::uint8_t* bytes) {
    if (type == PlyType::kFloat64) {
        double value = 0.0;
        if (!parse_double(token, value)) return false;
        store_ply_float64(value, bytes);
        return true;
    }
    if (type == PlyType::kFloat32) {
        float value = 0.0f;
        if (!parse_float(token, value)) return false;
        store_ply_float32(value, bytes);
        return true;
    }
    const auto index = static_cast<std::size_t>(type);
    std::int64_t value = 0;
    if (!parse_integer(token, kIntMin[index], kIntMax[index], value)) return false;
    store_le(static_cast<std::uint64_t>(value), bytes, info(type).size);
    return true;
}

void append_ply_value_text(std::string& out, PlyType type, const std::uint8_t* bytes) {
    const double value = load_ply_value(type, bytes);
    if (type == PlyType::kFloat64) {
        append_general(out, value, 17);
    } else if (type == PlyType::kFloat32) {
        append_general(out, value, 9);
    } else {
        append_integer(out, static_cast<std::int64_t>(value));
    }
}

bool PlyElement::has_list() const {
    for (const auto& property : properties) {
        if (property.is_list) return true;
    }
    return false;
}

std::size_t PlyElement::record_size() const {
    std::size_t size = 0;
    for (const auto& property : properties) {
        if (!property.is_list) size += ply_type_size(property.type);
    }
    return size;
}

const PlyProperty* PlyElement::find(std::string_view property_name) const {
    for (const auto& property : properties) {
        if (property.name == property_name) return &property;
    }
    return nullptr;
}

PlyHeader parse_ply_header(const std::string& bytes, const std::string& path) {
    if (bytes.empty()) throw IoError("ply: '" + path + "' is empty (0 bytes)");
    const std::string_view all(bytes);
    const std::size_t first_end = all.find('\n');
    if (trim(all.substr(0, first_end)) != "ply") {
        throw IoError("ply: '" + path + "' is not a PLY file (its first line is not 'ply')");
    }
    PlyHeader header;
    ElementBeingParsed current;
    bool have_format = false;
    std::size_t line_number = 1;
    std::size_t begin = first_end + 1;
    while (true) {
        if (first_end == std::string_view::npos || begin >= all.size()) {
            throw IoError("ply: '" + path + "' header has no end_header line");
        }
        std::size_t end = all.find('\n', begin);
        const std::string_view line =
            trim(all.substr(begin, end == std::string_view::npos ? end : end - begin));
        ++line_number;
        begin = end == std::string_view::npos ? all.size() : end + 1;
        const auto words = split_words(line);
        if (words.empty()) continue;
        const std::string_view keyword = words[0];
        if (keyword == "end_header") {
            header.data_offset = begin;
            break;
        }
        if (keyword == "comment") {
            header.comments.push_back(rest_after_keyword(line, keyword));
        } else if (keyword == "obj_info") {
            header.obj_info.push_back(rest_after_keyword(line, keyword));
        } else if (keyword == "format") {
            if (have_format) header_error(path, line_number, "second format line");
            parse_format(path, line_number, line, words, header);
            have_format = true;
        } else if (keyword == "element") {
            parse_element(path, line_number, words, header);
            current = ElementBeingParsed{};
        } else if (keyword == "property") {
            parse_property(path, line_number, words, header, current);
        } else if (all.find("end_header", begin) == std::string_view::npos) {
            // Binary data after a lost end_header reads as garbage keywords; name the real cause.
            throw IoError("ply: '" + path + "' header has no end_header line");
        } else {
            header_error(path, line_number, "unknown keyword " + quote_token(keyword));
        }
    }
    if (!have_format) throw IoError("ply: '" + path + "' header has no format line");
    return header;
}

std::string PlySourceFormat::description() const {
    std::string text = encoding == PlyEncoding::kAscii ? "PLY ascii" : "PLY binary little endian";
    text += ", " + std::to_string(properties.size()) + " vertex properties";
    if (!carried.empty()) {
        // A file may declare any number of properties; a summary names the first few.
        constexpr std::size_t kNamed = 16;
        text += " (carried:";
        for (std::size_t k = 0; k < carried.size() && k < kNamed; ++k) {
            text += " " + properties[carried[k]].name;
        }
        if (carried.size() > kNamed) {
            text += " and " + std::to_string(carried.size() - kNamed) + " more";
        }
        text += ")";
    }
    return text;
}

}  // namespace lidar_refine
