#pragma once
/// @file log.hpp
/// Library code never prints: warnings and progress go through these callbacks.

#include <functional>
#include <string>

namespace lidar_refine {

enum class LogLevel { kInfo, kWarning };

/// Receives every message the library emits. The default sink discards them.
using LogSink = std::function<void(LogLevel, const std::string&)>;

/// Installs `sink` for the whole process (nullptr restores the silent default).
void set_log_sink(LogSink sink);

/// Sends a message to the installed sink.
void log_message(LogLevel level, const std::string& message);

inline void log_warning(const std::string& message) { log_message(LogLevel::kWarning, message); }
inline void log_info(const std::string& message) { log_message(LogLevel::kInfo, message); }

/// Receives progress of a long stage: stage name and fraction done in [0, 1].
using ProgressSink = std::function<void(const std::string& stage, double fraction)>;

}  // namespace lidar_refine
