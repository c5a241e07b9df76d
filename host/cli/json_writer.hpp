#pragma once
// A minimal JSON object writer with a fixed key order, for reports and metrics.

#include <cstdio>
#include <string>

namespace lidar_refine::cli {

class JsonWriter {
  public:
    JsonWriter& begin_object(const std::string& key = "");
    JsonWriter& end_object();
    JsonWriter& begin_array(const std::string& key);
    JsonWriter& end_array();
    JsonWriter& field(const std::string& key, double value);
    JsonWriter& field(const std::string& key, long long value);
    JsonWriter& field(const std::string& key, std::size_t value) {
        return field(key, static_cast<long long>(value));
    }
    JsonWriter& field(const std::string& key, int value) {
        return field(key, static_cast<long long>(value));
    }
    JsonWriter& field(const std::string& key, bool value);
    JsonWriter& field(const std::string& key, const std::string& value);
    JsonWriter& field(const std::string& key, const char* value) {
        return field(key, std::string(value));
    }
    /// A value that is JSON already (another writer's text), indented to this depth.
    JsonWriter& raw(const std::string& key, const std::string& json);
    const std::string& text() const { return text_; }

  private:
    void key(const std::string& name);
    std::string text_;
    int depth_ = 0;
    bool first_ = true;
};

/// JSON string literal with escapes.
std::string json_quote(const std::string& text);

}  // namespace lidar_refine::cli
