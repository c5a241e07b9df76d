#include "cli/json_writer.hpp"

#include <cmath>

namespace lidar_refine::cli {

std::string json_quote(const std::string& text) {
    std::string out = "\"";
    for (const char c : text) {
        switch (c) {
            case '"':
                out += "\\\"";
                break;
            case '\\':
                out += "\\\\";
                break;
            case '\n':
                out += "\\n";
                break;
            case '\t':
                out += "\\t";
                break;
            default:
                if (static_cast<unsigned char>(c) < 0x20) {
                    char buffer[8];
                    std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
                    out += buffer;
                } else {
                    out += c;
                }
        }
    }
    return out + "\"";
}

void JsonWriter::key(const std::string& name) {
    if (!first_) text_ += ",";
    text_ += "\n" + std::string(static_cast<std::size_t>(2 * depth_), ' ');
    if (!name.empty()) text_ += json_quote(name) + ": ";
    first_ = false;
}

JsonWriter& JsonWriter::begin_object(const std::string& name) {
    if (depth_ > 0) key(name);
    text_ += "{";
    ++depth_;
    first_ = true;
    return *this;
}

JsonWriter& JsonWriter::end_object() {
    --depth_;
    text_ += "\n" + std::string(static_cast<std::size_t>(2 * depth_), ' ') + "}";
    first_ = false;
    return *this;
}

JsonWriter& JsonWriter::begin_array(const std::string& name) {
    key(name);
    text_ += "[";
    ++depth_;
    first_ = true;
    return *this;
}

JsonWriter& JsonWriter::end_array() {
    --depth_;
    text_ += "\n" + std::string(static_cast<std::size_t>(2 * depth_), ' ') + "]";
    first_ = false;
    return *this;
}

JsonWriter& JsonWriter::field(const std::string& name, double value) {
    key(name);
    if (!std::isfinite(value)) {
        text_ += "null";
    } else {
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%.10g", value);
        text_ += buffer;
    }
    return *this;
}

JsonWriter& JsonWriter::field(const std::string& name, long long value) {
    key(name);
    text_ += std::to_string(value);
    return *this;
}

JsonWriter& JsonWriter::field(const std::string& name, bool value) {
    key(name);
    text_ += value ? "true" : "false";
    return *this;
}

JsonWriter& JsonWriter::field(const std::string& name, const std::string& value) {
    key(name);
    text_ += json_quote(value);
    return *this;
}

JsonWriter& JsonWriter::raw(const std::string& name, const std::string& json) {
    key(name);
    const std::string indent(static_cast<std::size_t>(2 * depth_), ' ');
    std::size_t end = json.size();
    while (end > 0 && json[end - 1] == '\n') --end;
    for (std::size_t i = 0; i < end; ++i) {
        text_ += json[i];
        if (json[i] == '\n') text_ += indent;
    }
    return *this;
}

}  // namespace lidar_refine::cli
