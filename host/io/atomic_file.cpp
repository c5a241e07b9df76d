#include "io/atomic_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "lidar_refine/error.hpp"
#include "lidar_refine/io.hpp"

namespace lidar_refine {
namespace {

// The temporaries being written, for remove_pending_temporaries() to delete from a signal
// handler: fixed storage (a handler may not allocate), each slot free, being filled, or ready.
constexpr std::size_t kPendingSlots = 64;
constexpr std::size_t kPendingPathBytes = 4096;
enum SlotState : int { kFree = 0, kFilling = 1, kReady = 2 };

struct PendingSlot {
    std::atomic<int> state{kFree};
    char path[kPendingPathBytes];
};

PendingSlot g_pending[kPendingSlots];

// Registers `path`; -1 when every slot is taken or the path does not fit (the temporary is
// then only removed by the destructor).
int register_pending(const std::string& path) {
    if (path.size() >= kPendingPathBytes) return -1;
    for (std::size_t i = 0; i < kPendingSlots; ++i) {
        int expected = kFree;
        if (g_pending[i].state.compare_exchange_strong(expected, kFilling)) {
            std::memcpy(g_pending[i].path, path.c_str(), path.size() + 1);
            g_pending[i].state.store(kReady);
            return static_cast<int>(i);
        }
    }
    return -1;
}

void unregister_pending(int slot) {
    if (slot >= 0) g_pending[static_cast<std::size_t>(slot)].state.store(kFree);
}

}  // namespace

AtomicFile::AtomicFile(std::string target)
    : target_(std::move(target)),
      temporary_(target_ + ".tmp-" + std::to_string(static_cast<long>(::getpid()))) {
    // Registered before it exists: a signal between the two would otherwise leave it behind.
    pending_slot_ = register_pending(temporary_);
    stream_.open(temporary_, std::ios::binary | std::ios::trunc);
    if (!stream_) {
        const int error = errno;
        unregister_pending(pending_slot_);
        throw IoError("output: cannot create '" + target_ + "': " + std::strerror(error));
    }
}

AtomicFile::~AtomicFile() {
    if (!committed_) {
        stream_.close();
        std::remove(temporary_.c_str());
    }
    unregister_pending(pending_slot_);
}

void AtomicFile::commit() {
    stream_.flush();
    const bool ok = static_cast<bool>(stream_);
    stream_.close();
    if (!ok || stream_.fail()) {
        throw IoError("output: writing '" + target_ +
                      "' failed (disk full, or larger than the file size limit?)");
    }
    if (std::rename(temporary_.c_str(), target_.c_str()) != 0) {
        throw IoError("output: cannot rename temporary onto '" + target_ +
                      "': " + std::strerror(errno));
    }
    committed_ = true;
    unregister_pending(pending_slot_);
    pending_slot_ = -1;
}

void remove_pending_temporaries() noexcept {
    for (PendingSlot& slot : g_pending) {
        if (slot.state.load() == kReady) ::unlink(slot.path);
    }
}

void write_file_atomically(const std::string& path, const std::string& contents) {
    AtomicFile file(path);
    file.stream() << contents;
    file.commit();
}

void check_output_writable(const std::string& path) {
    struct stat info {};
    if (::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode)) {
        throw IoError("output: '" + path + "' is a folder, not a file name");
    }
    AtomicFile probe(path);
}

}  // namespace lidar_refine
