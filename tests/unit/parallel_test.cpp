// The host's threading primitives: every item runs exactly once whatever the thread count, and an
// exception reaches the caller (the lowest task's, so the message never depends on scheduling).
#include "core/parallel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace lidar_refine {
namespace {

class ScopedThreads {
  public:
    explicit ScopedThreads(const char* count) {
        const char* saved = std::getenv("LIDAR_REFINE_THREADS");
        had_ = saved != nullptr;
        if (had_) saved_ = saved;
        setenv("LIDAR_REFINE_THREADS", count, 1);
    }
    ~ScopedThreads() {
        if (had_) {
            setenv("LIDAR_REFINE_THREADS", saved_.c_str(), 1);
        } else {
            unsetenv("LIDAR_REFINE_THREADS");
        }
    }

  private:
    bool had_ = false;
    std::string saved_;
};

TEST(ParallelForTasks, RunsEveryTaskOnceOnAnyThreadCount) {
    for (const char* threads : {"1", "2", "7"}) {
        const ScopedThreads scoped(threads);
        // A few dozen tasks: fewer than parallel_for_chunks would spread over threads.
        std::vector<std::atomic<int>> runs(37);
        std::vector<long> results(37, 0);
        parallel_for_tasks(runs.size(), [&](std::size_t t) {
            ++runs[t];
            long sum = 0;
            for (long k = 0; k < 1000 * static_cast<long>(t + 1); ++k) sum += k % 7;
            results[t] = sum;
        });
        for (std::size_t t = 0; t < runs.size(); ++t) {
            EXPECT_EQ(runs[t].load(), 1) << threads << " threads, task " << t;
            long want = 0;
            for (long k = 0; k < 1000 * static_cast<long>(t + 1); ++k) want += k % 7;
            EXPECT_EQ(results[t], want) << threads << " threads, task " << t;
        }
    }
}

TEST(ParallelForTasks, RethrowsTheLowestFailingTask) {
    for (const char* threads : {"1", "2", "5"}) {
        const ScopedThreads scoped(threads);
        std::atomic<int> ran{0};
        try {
            parallel_for_tasks(20, [&](std::size_t t) {
                ++ran;
                if (t == 4 || t == 13) throw std::runtime_error("task " + std::to_string(t));
            });
            ADD_FAILURE() << "no exception with " << threads << " threads";
        } catch (const std::runtime_error& e) {
            EXPECT_STREQ(e.what(), "task 4") << threads << " threads";
        }
        EXPECT_EQ(ran.load(), 20) << "a failing task stops no other";
    }
}

TEST(ParallelForTasks, ZeroTasksRunNothing) {
    bool ran = false;
    parallel_for_tasks(0, [&](std::size_t) { ran = true; });
    EXPECT_FALSE(ran);
}

// Sizes below, at and well above the piece size (1, 2, 4 and 8 pieces), many equal keys, on one
// and on two threads: std::sort's order each time.
TEST(ParallelSort, GivesStdSortsOrderOnAnyThreadCount) {
    std::mt19937 rng(9);
    for (const std::size_t n :
         {std::size_t{0}, std::size_t{1}, std::size_t{1000}, std::size_t{1} << 17,
          (std::size_t{1} << 18) + 3, std::size_t{1} << 20}) {
        std::vector<std::uint64_t> values(n);
        std::uniform_int_distribution<std::uint64_t> key(0, n / 4 + 1);
        for (std::uint64_t& v : values) v = key(rng);
        std::vector<std::uint64_t> expected = values;
        std::sort(expected.begin(), expected.end());
        for (const std::size_t threads : {std::size_t{1}, std::size_t{2}}) {
            const ScopedHostThreadLimit limit(threads);
            std::vector<std::uint64_t> sorted = values;
            parallel_sort(sorted, [](std::uint64_t a, std::uint64_t b) { return a < b; });
            EXPECT_EQ(sorted, expected) << n << " values, " << threads << " threads";
        }
    }
}

TEST(ScopedHostThreadLimit, CapsThisThreadOnlyAndRestoresOnExit) {
    ScopedThreads four("4");
    EXPECT_EQ(host_thread_count(), 4u);
    {
        ScopedHostThreadLimit two(2);
        EXPECT_EQ(host_thread_count(), 2u);
        {
            ScopedHostThreadLimit eight(8);  // a limit never raises the configured count
            EXPECT_EQ(host_thread_count(), 4u);
        }
        EXPECT_EQ(host_thread_count(), 2u);
        std::size_t other_thread_sees = 0;
        std::thread([&] { other_thread_sees = host_thread_count(); }).join();
        EXPECT_EQ(other_thread_sees, 4u);
        ScopedHostThreadLimit zero(0);  // at least one thread
        EXPECT_EQ(host_thread_count(), 1u);
    }
    EXPECT_EQ(host_thread_count(), 4u);
}

}  // namespace
}  // namespace lidar_refine
