#include "cli/warning_context.hpp"

#include <utility>

namespace lidar_refine::cli {
namespace {

thread_local std::string current_context;

}  // namespace

const std::string& warning_context() { return current_context; }

ScopedWarningContext::ScopedWarningContext(std::string context)
    : previous_(std::exchange(current_context, std::move(context))) {}

ScopedWarningContext::~ScopedWarningContext() { current_context = std::move(previous_); }

}  // namespace lidar_refine::cli
