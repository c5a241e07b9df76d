#pragma once
// Extracts the vertex records from the body of a PLY file, stepping over the elements stored
// before them (faces, edges, ...; lists included). Elements after the vertices are not read.

#include <cstdint>
#include <string>
#include <vector>

#include "io/ply_header.hpp"

namespace lidar_refine {

/// The vertex records of a binary little-endian body, `vertex.count` times
/// `vertex.record_size()` bytes. Throws IoError when the data is truncated: inside an earlier
/// element, or with fewer vertex bytes than the header declares (both counts are named).
std::vector<std::uint8_t> read_binary_vertices(const std::string& bytes, const PlyHeader& header,
                                               const PlyElement& vertex, const std::string& path);

/// The vertex records of an ascii body (one instance per non-blank line), converted to the
/// binary little-endian layout of the declared types. Throws IoError naming the line and vertex
/// for a wrong value count or a value that is not a valid number of its property's type, and
/// when the file ends early.
std::vector<std::uint8_t> read_ascii_vertices(const std::string& bytes, const PlyHeader& header,
                                              const PlyElement& vertex, const std::string& path);

}  // namespace lidar_refine
