#include "lidar_refine/log.hpp"

#include <mutex>

namespace lidar_refine {
namespace {

std::mutex& sink_mutex() {
    static std::mutex mutex;
    return mutex;
}

LogSink& sink() {
    static LogSink installed;
    return installed;
}

}  // namespace

void set_log_sink(LogSink new_sink) {
    std::lock_guard<std::mutex> lock(sink_mutex());
    sink() = std::move(new_sink);
}

void log_message(LogLevel level, const std::string& message) {
    std::lock_guard<std::mutex> lock(sink_mutex());
    if (sink()) sink()(level, message);
}

}  // namespace lidar_refine
