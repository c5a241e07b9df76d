#include "io/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"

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

void write_file_atomically(const std::string& path, const std::string& contents) {
    AtomicFile file(path);
    file.stream() << contents;
    file.commit();
}

void check_output_writable(const std::string& path) { AtomicFile probe(path); }

}  // namespace lidar_refine
