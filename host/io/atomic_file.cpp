#include "atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "lidar_refine/error.hpp"

namespace lidar_refine {

AtomicFile::AtomicFile(std::string target)
    : target_(std::move(target)),
      temporary_(target_ + ".tmp-" + std::to_string(static_cast<long>(::getpid()))) {
    stream_.open(temporary_, std::ios::binary | std::ios::trunc);
    if (!stream_) {
        throw IoError("output: cannot create '" + target_ + "': " + std::strerror(errno));
    }
}

AtomicFile::~AtomicFile() {
    if (!committed_) {
        stream_.close();
        std::remove(temporary_.c_str());
    }
}

void AtomicFile::commit() {
    stream_.flush();
    const bool ok = static_cast<bool>(stream_);
    stream_.close();
    if (!ok || stream_.fail()) {
        throw IoError("output: writing '" + target_ + "' failed (disk full?)");
    }
    if (std::rename(temporary_.c_str(), target_.c_str()) != 0) {
        throw IoError("output: cannot rename temporary onto '" + target_ +
                      "': " + std::strerror(errno));
    }
    committed_ = true;
}

}  // namespace lidar_refine
