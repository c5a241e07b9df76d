#include "support/io_fixtures.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "lidar_refine/log.hpp"

namespace lidar_refine::testing {

void write_file(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    ASSERT_TRUE(out) << "cannot write test file " << path;
}

CapturedWarnings::CapturedWarnings() : messages_(std::make_unique<std::vector<std::string>>()) {
    std::vector<std::string>* messages = messages_.get();
    set_log_sink([messages](LogLevel level, const std::string& message) {
        if (level == LogLevel::kWarning) messages->push_back(message);
    });
}

CapturedWarnings::~CapturedWarnings() { set_log_sink(nullptr); }

}  // namespace lidar_refine::testing
