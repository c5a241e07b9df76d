#pragma once
// PLY header model and value coding shared by the PLY reader and writer (host/io/ply.cpp).
// Binary values are little endian whatever the host's byte order.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "lidar_refine/point_cloud.hpp"

namespace lidar_refine {

enum class PlyEncoding { kAscii, kBinaryLittleEndian };

/// The scalar types of PLY 1.0; the aliases int8 ... float64 map onto the same values.
enum class PlyType : std::uint8_t {
    kInt8,
    kUint8,
    kInt16,
    kUint16,
    kInt32,
    kUint32,
    kFloat32,
    kFloat64,
};

std::size_t ply_type_size(PlyType type);
/// The classic PLY name (char, uchar, short, ushort, int, uint, float, double).
const char* ply_type_name(PlyType type);
/// Accepts both the classic names and the sized aliases (int8, uint8, ..., float32, float64).
bool ply_type_from_name(std::string_view name, PlyType& type);
bool ply_type_is_float(PlyType type);

/// The little-endian value of `type` at `bytes`, converted to double (exact for every type).
double load_ply_value(PlyType type, const std::uint8_t* bytes);
/// Stores a double or float little endian.
void store_ply_float64(double value, std::uint8_t* bytes);
void store_ply_float32(float value, std::uint8_t* bytes);
/// Parses an ascii token as `type` (range-checked) and stores it little endian at `bytes`.
bool parse_ply_token(PlyType type, std::string_view token, std::uint8_t* bytes);
/// Appends the value at `bytes` as ascii text that reads back to the same bits (floats with 9
/// significant digits, doubles with 17).
void append_ply_value_text(std::string& out, PlyType type, const std::uint8_t* bytes);

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::kFloat32;  ///< value type (list items for a list property)
    bool is_list = false;
    PlyType count_type = PlyType::kUint8;  ///< type of a list's length
    std::size_t offset = 0;                ///< byte offset in a record of scalar properties
};

struct PlyElement {
    std::string name;
    std::uint64_t count = 0;
    std::vector<PlyProperty> properties;
    std::size_t header_line = 0;  ///< 1-based, for messages

    bool has_list() const;
    /// Bytes per instance when every property is scalar.
    std::size_t record_size() const;
    const PlyProperty* find(std::string_view property_name) const;
};

struct PlyHeader {
    PlyEncoding encoding = PlyEncoding::kAscii;
    std::vector<PlyElement> elements;
    std::vector<std::string> comments;  ///< text after "comment ", in order
    std::vector<std::string> obj_info;  ///< text after "obj_info ", in order
    std::size_t data_offset = 0;        ///< first byte after the end_header line
};

/// Parses the header at the start of `bytes`. Throws IoError "ply: <path> ..." on a bad magic
/// line, an unknown or big-endian format, an unknown keyword or property type, a duplicate
/// property, or a missing end_header.
PlyHeader parse_ply_header(const std::string& bytes, const std::string& path);

/// What a PLY file's vertex records hold, kept with the cloud so that a PLY writer can carry
/// every vertex property it does not compute itself (colour, intensity, ...) bit-exact.
/// The records (SourceRecords::bytes) are the file's vertex records in binary little-endian
/// layout (ascii files are converted), one per original point.
struct PlySourceFormat final : SourceFormat {
    PlyEncoding encoding = PlyEncoding::kAscii;
    std::vector<PlyProperty> properties;  ///< every vertex property, offsets into a record
    std::vector<std::size_t> carried;     ///< indices of `properties` a writer copies as they are
    std::vector<std::string> comments;
    std::vector<std::string> obj_info;
    std::vector<std::string> dropped_elements;  ///< names of non-vertex elements skipped

    std::string description() const override;
};

}  // namespace lidar_refine
