// The OpenCL engine's plumbing (host/opencl/): device listing and choice, kernel sources and
// builds, the program cache, growable buffers, and the errors a caller sees. Runs on PoCL in
// CI; a machine without an OpenCL device fails these tests, it never skips them.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numeric>
#include <string>
#include <vector>

#include "lidar_refine/error.hpp"
#include "lidar_refine/log.hpp"
#include "lidar_refine/opencl.hpp"
#include "opencl/runtime/device_context.hpp"
#include "opencl/runtime/kernel_args.hpp"
#include "opencl/runtime/kernel_source.hpp"
#include "opencl/runtime/point_field.hpp"
#include "opencl/runtime/program_binary_cache.hpp"
#include "opencl/runtime/session.hpp"
#include "pipeline/compute_backend.hpp"
#include "support/cli_runner.hpp"
#include "support/opencl_fixtures.hpp"

namespace lidar_refine {
namespace {

// Sets an environment variable for one scope and restores the previous value.
class ScopedEnv {
  public:
    ScopedEnv(const char* name, const char* value) : name_(name) {
        if (const char* old = std::getenv(name)) old_ = old;
        had_ = std::getenv(name) != nullptr;
        if (value != nullptr) {
            setenv(name, value, 1);
        } else {
            unsetenv(name);
        }
    }
    ~ScopedEnv() {
        if (had_) {
            setenv(name_.c_str(), old_.c_str(), 1);
        } else {
            unsetenv(name_.c_str());
        }
    }
    ScopedEnv(const ScopedEnv&) = delete;
    ScopedEnv& operator=(const ScopedEnv&) = delete;

  private:
    std::string name_, old_;
    bool had_ = false;
};

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

TEST(OpenClDevices, ListingNamesEveryDeviceWithItsIndex) {
    const std::vector<OpenClDeviceInfo> devices = list_opencl_devices();
    ASSERT_FALSE(devices.empty()) << "no OpenCL device: install pocl-opencl-icd";
    for (std::size_t i = 0; i < devices.size(); ++i) {
        EXPECT_EQ(devices[i].index, i);
        EXPECT_FALSE(devices[i].platform.empty());
        EXPECT_FALSE(devices[i].name.empty());
        EXPECT_GT(devices[i].compute_units, 0u);
        EXPECT_GT(devices[i].global_memory_bytes, 0u);
        EXPECT_TRUE(contains(devices[i].describe(), devices[i].full_name()));
        EXPECT_TRUE(contains(devices[i].describe(), "[" + std::to_string(i) + "]"));
    }
}

TEST(OpenClDevices, SelectorsByIndexAndByNameFindTheSameDevice) {
    const std::vector<OpenClDeviceInfo> devices = list_opencl_devices();
    ASSERT_FALSE(devices.empty());
    const ScopedEnv no_env("LIDAR_REFINE_OPENCL_DEVICE", nullptr);
    OpenClOptions by_index;
    by_index.device = "0";
    EXPECT_EQ(select_opencl_device(by_index).full_name(), devices[0].full_name());
    // Part of the name, in another case: matching is case-insensitive.
    OpenClOptions by_name;
    by_name.device = devices[0].name.substr(0, 6);
    for (char& c : by_name.device) c = static_cast<char>(std::toupper(c));
    EXPECT_EQ(select_opencl_device(by_name).index, 0u);
    // The environment variable stands in for an empty selector.
    const ScopedEnv env("LIDAR_REFINE_OPENCL_DEVICE", "0");
    EXPECT_EQ(select_opencl_device(OpenClOptions{}).index, 0u);
}

TEST(OpenClDevices, AnImpossibleSelectorNamesWhatWasLookedFor) {
    const std::vector<OpenClDeviceInfo> devices = list_opencl_devices();
    ASSERT_FALSE(devices.empty());
    for (const char* selector : {"no-such-device-xyz", "97"}) {
        OpenClOptions options;
        options.device = selector;
        try {
            make_opencl_backend(options);
            FAIL() << "expected NoDeviceError for '" << selector << "'";
        } catch (const NoDeviceError& e) {
            const std::string message = e.what();
            EXPECT_TRUE(contains(message, std::string("'") + selector + "'")) << message;
            EXPECT_TRUE(contains(message, devices[0].full_name())) << message;
            EXPECT_EQ(message.rfind("opencl: ", 0), 0u) << message;
        }
    }
}

// Without any OpenCL platform (the ICD loader pointed at an empty vendor folder) the listing is
// empty and asking for a device says what to install. The loader reads OCL_ICD_VENDORS once per
// process, so the test runs itself in a child process with it set; the child checks the absence.
TEST(OpenClDevices, NoPlatformListsNothingAndExplainsWhy) {
    if (std::getenv("LIDAR_REFINE_NO_PLATFORM_CHILD") != nullptr) {
        EXPECT_TRUE(list_opencl_devices().empty());
        try {
            make_opencl_backend(OpenClOptions{});
            FAIL() << "expected NoDeviceError";
        } catch (const NoDeviceError& e) {
            EXPECT_TRUE(contains(e.what(), "no OpenCL device found")) << e.what();
            EXPECT_TRUE(contains(e.what(), "pocl-opencl-icd")) << e.what();
        }
        return;
    }
    testing::TempDir dir("opencl_no_platform");
    char self[4096];
    const ssize_t length = readlink("/proc/self/exe", self, sizeof(self) - 1);
    ASSERT_GT(length, 0);
    const std::string command =
        "LIDAR_REFINE_NO_PLATFORM_CHILD=1 OCL_ICD_VENDORS='" + dir.path() + "' '" +
        std::string(self, static_cast<std::size_t>(length)) +
        "' --gtest_filter=OpenClDevices.NoPlatformListsNothingAndExplainsWhy > '" +
        dir.file("log") + "' 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0) << testing::read_file_bytes(dir.file("log"));
    EXPECT_TRUE(contains(testing::read_file_bytes(dir.file("log")), "[  PASSED  ] 1 test"));
}

TEST(OpenClDevices, AutoFallsBackWithOneWarningUnlessRequired) {
    OpenClOptions absent;
    absent.device = "no-such-device-xyz";
    std::vector<std::string> warnings;
    set_log_sink([&](LogLevel level, const std::string& message) {
        if (level == LogLevel::kWarning) warnings.push_back(message);
    });
    {
        const ScopedEnv not_required("LIDAR_REFINE_REQUIRE_OPENCL", nullptr);
        EXPECT_FALSE(opencl_required(absent));
        const auto backend = make_auto_backend(absent);
        EXPECT_EQ(backend->name(), "reference");
        ASSERT_EQ(warnings.size(), 1u);
        EXPECT_TRUE(contains(warnings[0], "no-such-device-xyz")) << warnings[0];
        // A device that exists is used.
        EXPECT_EQ(make_auto_backend(OpenClOptions{})->name().rfind("opencl", 0), 0u);
    }
    {
        const ScopedEnv required("LIDAR_REFINE_REQUIRE_OPENCL", "1");
        EXPECT_TRUE(opencl_required(absent));
        EXPECT_THROW(make_auto_backend(absent), NoDeviceError);
    }
    {
        const ScopedEnv not_required("LIDAR_REFINE_REQUIRE_OPENCL", "0");
        OpenClOptions required = absent;
        required.require = true;
        EXPECT_THROW(make_auto_backend(required), NoDeviceError);
    }
    set_log_sink(nullptr);
    EXPECT_EQ(warnings.size(), 1u);
}

// A small cloud on a CPU device runs on the reference (the engine's start-up costs more than it
// saves there), a large one on the engine; a missing device still falls back with its warning.
TEST(OpenClDevices, AutoPicksTheReferenceForSmallCloudsOnACpu) {
    const OpenClOptions any;
    const bool cpu = select_opencl_device(any).type == "CPU";
    std::vector<std::string> infos, warnings;
    set_log_sink([&](LogLevel level, const std::string& message) {
        (level == LogLevel::kInfo ? infos : warnings).push_back(message);
    });
    const std::size_t threshold = auto_cpu_engine_minimum_points();
    const std::size_t small = threshold - 1;
    EXPECT_EQ(auto_prefers_reference(any, small), cpu);
    EXPECT_FALSE(auto_prefers_reference(any, threshold));
    EXPECT_EQ(make_auto_backend(any, small)->name() == "reference", cpu);
    EXPECT_EQ(make_auto_backend(any, threshold)->name().rfind("opencl", 0), 0u);
    EXPECT_EQ(infos.size(), cpu ? 1u : 0u);
    if (cpu) {
        EXPECT_TRUE(contains(infos[0], std::to_string(small) + " points")) << infos[0];
    }
    OpenClOptions absent;
    absent.device = "no-such-device-xyz";
    {
        const ScopedEnv not_required("LIDAR_REFINE_REQUIRE_OPENCL", nullptr);
        EXPECT_FALSE(auto_prefers_reference(absent, 10));
        EXPECT_EQ(make_auto_backend(absent, 10)->name(), "reference");
        ASSERT_EQ(warnings.size(), 1u);
        EXPECT_TRUE(contains(warnings[0], "no-such-device-xyz")) << warnings[0];
    }
    {
        const ScopedEnv required("LIDAR_REFINE_REQUIRE_OPENCL", "1");
        EXPECT_THROW(make_auto_backend(absent, 10), NoDeviceError);
    }
    set_log_sink(nullptr);
}

// Without kept kernel binaries every start builds the programs from source (0.5 s more), so
// `auto` keeps the reference up to a larger cloud; with them, the smaller threshold.
TEST(OpenClDevices, AutoWaitsLongerWhereNoKernelBinariesAreKept) {
    {
        const ScopedEnv off("LIDAR_REFINE_KERNEL_CACHE", "off");
        EXPECT_FALSE(opencl_kernel_binaries_kept());
        EXPECT_EQ(auto_cpu_engine_minimum_points(), kAutoCpuEngineMinimumPointsUncached);
    }
    {
        const ScopedEnv folder("LIDAR_REFINE_KERNEL_CACHE", "/tmp/lidar-refine-kernels-test");
        EXPECT_TRUE(opencl_kernel_binaries_kept());
        EXPECT_EQ(auto_cpu_engine_minimum_points(), kAutoCpuEngineMinimumPoints);
    }
    EXPECT_LT(kAutoCpuEngineMinimumPoints, kAutoCpuEngineMinimumPointsUncached);
}

TEST(OpenClKernels, SourcesHaveTheirIncludesExpanded) {
    const std::string source = opencl::kernel_source("normal_estimation.cl");
    EXPECT_FALSE(contains(source, "#include"));
    EXPECT_TRUE(contains(source, "#define LR_JACOBI_MAX_SWEEPS"));  // shared_types.h
    EXPECT_TRUE(contains(source, "lr_eigen_symmetric3"));           // eigen3.clh
    EXPECT_TRUE(contains(source, "__kernel void normal_estimation("));
    // After an included header, line numbers refer to the including file again.
    EXPECT_TRUE(contains(source, "\"normal_estimation.cl\"\n"));
    try {
        opencl::kernel_source("missing.cl");
        FAIL() << "expected an Error";
    } catch (const Error& e) {
        EXPECT_TRUE(contains(e.what(), "'missing.cl'")) << e.what();
    }
}

TEST(OpenClKernels, ABuildFailureCarriesTheCompilerLog) {
    const opencl::DeviceEntry entry = opencl::find_device(OpenClOptions{});
    const opencl::DeviceContext context(entry);
    const std::string broken =
        "#line 1 \"broken.cl\"\n__kernel void broken(__global float* x) {\n    x[0] = ;\n}\n";
    try {
        context.build("broken", broken, "");
        FAIL() << "expected KernelBuildError";
    } catch (const KernelBuildError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("opencl: kernel 'broken' failed to build", 0), 0u);
        // The #line marker makes the statement on the third line of the text line 2 of
        // broken.cl, as it is in a kernel file.
        EXPECT_TRUE(contains(e.log(), "broken.cl:2")) << e.log();
        EXPECT_TRUE(contains(e.what(), e.log()));
    }
    EXPECT_THROW(context.build("normal_estimation", opencl::kernel_source("normal_estimation.cl"),
                               "-no-such-flag"),
                 KernelBuildError);
}

// LIDAR_REFINE_KERNEL_DIR replaces the embedded sources: a broken copy of a kernel reports its
// own file and line through the cache's build path.
TEST(OpenClKernels, AKernelDirectoryOverridesTheEmbeddedSources) {
    testing::TempDir dir("opencl_kernel_dir");
    std::ofstream(dir.file("normal_estimation.cl"))
        << "/* broken on purpose */\n\n__kernel void normals( {\n";
    const ScopedEnv env("LIDAR_REFINE_KERNEL_DIR", dir.path().c_str());
    opencl::DeviceContext context(opencl::find_device(OpenClOptions{}));
    try {
        context.program("normal_estimation", "");
        FAIL() << "expected KernelBuildError";
    } catch (const KernelBuildError& e) {
        EXPECT_TRUE(contains(e.log(), "normal_estimation.cl:3")) << e.log();
    }
    EXPECT_EQ(context.build_count(), 0u);
}

TEST(OpenClKernels, ProgramsAreBuiltOncePerKernelAndOptions) {
    opencl::DeviceContext context(opencl::find_device(OpenClOptions{}));
    const cl_program first = context.program("normal_smoothing", "");
    EXPECT_EQ(context.program("normal_smoothing", ""), first);
    EXPECT_EQ(context.build_count(), 1u);
    const cl_program other = context.program("normal_smoothing", "-DLR_TEST_OPTION=1");
    EXPECT_NE(other, first);
    EXPECT_EQ(context.build_count(), 2u);
    // Backends on one device share its context, hence its cache.
    const opencl::Session a{OpenClOptions{}};
    const opencl::Session b{OpenClOptions{}};
    EXPECT_EQ(&a.device(), &b.device());
    EXPECT_NE(a.queue(), b.queue());
}

// The binaries kept between runs (opencl/runtime/program_binary_cache.hpp): an entry is found
// under exactly the key it was stored with, and anything else reads as no entry.
TEST(ProgramBinaryCache, AnEntryReadsBackOnlyUnderItsWholeKey) {
    testing::TempDir dir("program_binary_cache");
    const opencl::ProgramBinaryCache cache(dir.file("kernels"));
    const std::vector<unsigned char> binary{0, 1, 2, 255, '\n', 7};
    EXPECT_FALSE(cache.load("key").has_value());
    cache.store("key", binary);  // creates the folder
    ASSERT_TRUE(cache.load("key").has_value());
    EXPECT_EQ(*cache.load("key"), binary);
    EXPECT_FALSE(cache.load("key2").has_value());

    // Another key's entry under this key's file name (a hash collision) is not this entry.
    const std::string stored = testing::read_file_bytes(cache.path_for("key"));
    std::ofstream(cache.path_for("yek"), std::ios::binary) << stored;
    EXPECT_FALSE(cache.load("yek").has_value());
    // A truncated entry or a foreign file reads as none.
    std::ofstream(cache.path_for("key"), std::ios::binary) << stored.substr(0, 20);
    EXPECT_FALSE(cache.load("key").has_value());
    std::ofstream(cache.path_for("key"), std::ios::binary) << "not an entry";
    EXPECT_FALSE(cache.load("key").has_value());
    cache.store("key", binary);  // replaces it
    EXPECT_EQ(cache.load("key").value_or(std::vector<unsigned char>{}), binary);
}

TEST(ProgramBinaryCache, ADisabledOrUnwritableCacheStoresNothingAndRaisesNothing) {
    const opencl::ProgramBinaryCache disabled("");
    EXPECT_FALSE(disabled.enabled());
    disabled.store("key", {1, 2, 3});
    EXPECT_FALSE(disabled.load("key").has_value());

    testing::TempDir dir("program_binary_cache_unwritable");
    std::ofstream(dir.file("a_file")) << "x";
    const opencl::ProgramBinaryCache under_a_file(dir.file("a_file") + "/kernels");
    EXPECT_NO_THROW(under_a_file.store("key", {1, 2, 3}));
    EXPECT_FALSE(under_a_file.load("key").has_value());
}

TEST(ProgramBinaryCache, TheEnvironmentNamesTheFolder) {
    {
        const ScopedEnv named("LIDAR_REFINE_KERNEL_CACHE", "/some/where");
        EXPECT_EQ(opencl::ProgramBinaryCache::from_environment().folder(), "/some/where");
    }
    for (const char* off : {"off", "0"}) {
        const ScopedEnv named("LIDAR_REFINE_KERNEL_CACHE", off);
        EXPECT_FALSE(opencl::ProgramBinaryCache::from_environment().enabled()) << off;
    }
    const ScopedEnv unnamed("LIDAR_REFINE_KERNEL_CACHE", nullptr);
    {
        const ScopedEnv xdg("XDG_CACHE_HOME", "/xdg");
        EXPECT_EQ(opencl::ProgramBinaryCache::from_environment().folder(),
                  "/xdg/lidar-refine/kernels");
    }
    const ScopedEnv no_xdg("XDG_CACHE_HOME", nullptr);
    {
        const ScopedEnv home("HOME", "/home/user");
        EXPECT_EQ(opencl::ProgramBinaryCache::from_environment().folder(),
                  "/home/user/.cache/lidar-refine/kernels");
    }
    const ScopedEnv no_home("HOME", nullptr);
    EXPECT_FALSE(opencl::ProgramBinaryCache::from_environment().enabled());
}

// A program is stored as the device's binary when first built and loaded from it by a later
// context; a damaged entry is not loaded and the program is built from source.
TEST(OpenClKernels, ProgramsAreKeptAsBinariesBetweenContexts) {
    testing::TempDir dir("opencl_binaries");
    const ScopedEnv env("LIDAR_REFINE_KERNEL_CACHE", dir.path().c_str());
    const opencl::DeviceEntry entry = opencl::find_device(OpenClOptions{});
    {
        opencl::DeviceContext first(entry);
        first.program("normal_smoothing", "");
        EXPECT_EQ(first.binary_loads(), 0u);
    }
    const std::string stored = dir.listing();
    ASSERT_FALSE(stored.empty()) << "the first build stores its binary";
    {
        opencl::DeviceContext second(entry);
        second.program("normal_smoothing", "");
        EXPECT_EQ(second.build_count(), 1u);
        EXPECT_EQ(second.binary_loads(), 1u);
        second.program("normal_smoothing", "-DLR_TEST_OPTION=1");  // another key
        EXPECT_EQ(second.binary_loads(), 1u);
    }
    // Damage the binary inside every entry (the header and key stay valid): the entry's hash of
    // its binary no longer matches, so it never reaches the driver.
    for (std::size_t start = 0, end = 0; start < stored.size(); start = end + 1) {
        end = std::min(stored.find('\n', start), stored.size());
        const std::string file = dir.file(stored.substr(start, end - start));
        std::string bytes = testing::read_file_bytes(file);
        ASSERT_GT(bytes.size(), 64u);
        bytes.resize(bytes.size() - bytes.size() / 4);
        for (std::size_t k = bytes.size() - 32; k < bytes.size(); ++k) bytes[k] = '\x5a';
        std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
    }
    opencl::DeviceContext third(entry);
    EXPECT_NE(third.program("normal_smoothing", ""), nullptr);
    EXPECT_EQ(third.build_count(), 1u);
    EXPECT_EQ(third.binary_loads(), 0u);
}

// The command line gives the same bytes with the cache off, storing, and loading.
TEST(OpenClKernels, StoredBinariesGiveTheSameOutputBytes) {
    testing::TempDir dir("opencl_binaries_cli");
    ASSERT_EQ(testing::run_cli("synth gable " + dir.file("in.ply")).exit_code, 0);
    const std::string cache = "LIDAR_REFINE_KERNEL_CACHE=" + dir.file("cache");
    const std::string refine = "refine " + dir.file("in.ply") + " --backend opencl ";
    ASSERT_EQ(
        testing::run_cli(refine + dir.file("off.ply"), "LIDAR_REFINE_KERNEL_CACHE=off").exit_code,
        0);
    ASSERT_EQ(testing::run_cli(refine + dir.file("stored.ply"), cache).exit_code, 0);
    ASSERT_EQ(testing::run_cli(refine + dir.file("loaded.ply"), cache).exit_code, 0);
    const std::string off = testing::read_file_bytes(dir.file("off.ply"));
    ASSERT_FALSE(off.empty());
    EXPECT_EQ(testing::read_file_bytes(dir.file("stored.ply")), off);
    EXPECT_EQ(testing::read_file_bytes(dir.file("loaded.ply")), off);
}

TEST(OpenClKernels, AWorkGroupSizeAboveTheLimitIsAClearError) {
    OpenClOptions options;
    options.work_group_size = std::size_t{1} << 24;
    try {
        opencl::Session session(options);
        session.kernel("normal_estimation");
        FAIL() << "expected InvalidParameter";
    } catch (const InvalidParameter& e) {
        EXPECT_TRUE(contains(e.what(), std::to_string(options.work_group_size))) << e.what();
        EXPECT_TRUE(contains(e.what(), "work-group size")) << e.what();
    }
}

// common.clh's polynomial atan2 (used by the boundary kernel instead of the library call) against
// std::atan2 on the float inputs, around the whole circle and near the octant seams.
TEST(OpenClKernels, TheAtan2HelperIsAccurateToFloatResolution) {
    opencl::Session session{OpenClOptions{}};
    const opencl::KernelHandle kernel = testing::build_snippet_kernel(
        session, "common.clh",
        "__kernel void angles(__global const float* y, __global const float* x, __global float* "
        "out) {\n"
        "    const int i = get_global_id(0);\n"
        "    out[i] = lr_atan2(y[i], x[i]);\n}\n",
        "angles");
    ASSERT_NE(kernel.get(), nullptr);
    std::vector<float> ys, xs;
    for (int k = 0; k < 64 * 1024; ++k) {
        const double angle = -3.14159265358979 + 6.28318530717958 * k / (64.0 * 1024.0);
        const double radius = 0.01 + (k % 97) * 0.37;
        ys.push_back(static_cast<float>(radius * std::sin(angle)));
        xs.push_back(static_cast<float>(radius * std::cos(angle)));
    }
    for (const float v : {0.0f, 1.0f, -1.0f, 1e-30f, -1e-30f}) {
        ys.push_back(v);
        xs.push_back(-1.0f);
        ys.push_back(1.0f);
        xs.push_back(v);
    }
    const std::size_t n = ys.size();  // a multiple of the work-group size
    opencl::Buffer<float> y(session.context()), x(session.context()), out(session.context());
    y.upload(session.queue(), ys);
    x.upload(session.queue(), xs);
    out.resize(session.queue(), n + 64);
    opencl::KernelArgs(kernel.get()).buffer(y).buffer(x).buffer(out);
    session.enqueue(kernel.get(), n);
    const std::vector<float> result = out.download(session.queue());
    double worst = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double expected = std::atan2(static_cast<double>(ys[i]), static_cast<double>(xs[i]));
        double error = std::abs(result[i] - expected);
        error = std::min(error, std::abs(error - 6.28318530717958647692));  // +pi vs -pi
        worst = std::max(worst, error);
    }
    EXPECT_LT(worst, 4e-7);  // common.clh: 2 float ulps of pi
    EXPECT_GT(worst, 0.0);   // a polynomial, not the library: not exact everywhere
}

TEST(OpenClBuffers, FieldsKeepTheirPointsWhenGrowingByAppends) {
    opencl::Session session{OpenClOptions{}};
    opencl::PointField field(session.context(), 3);
    std::vector<float> first{1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f};  // 2 points, component-major
    field.upload(session.queue(), first, 2);
    std::vector<float> expected_x{1.0f, 2.0f}, expected_y{3.0f, 4.0f}, expected_z{5.0f, 6.0f};
    for (int round = 0; round < 6; ++round) {
        const std::size_t count = 100u << round;
        std::vector<float> more(3 * count);
        std::iota(more.begin(), more.end(), static_cast<float>(10 * round));
        field.append(session.queue(), more, count);
        expected_x.insert(expected_x.end(), more.begin(), more.begin() + count);
        expected_y.insert(expected_y.end(), more.begin() + count, more.begin() + 2 * count);
        expected_z.insert(expected_z.end(), more.begin() + 2 * count, more.end());
    }
    ASSERT_EQ(field.size(), expected_x.size());
    EXPECT_GE(static_cast<std::size_t>(field.stride()), field.size());
    std::vector<float> expected = expected_x;
    expected.insert(expected.end(), expected_y.begin(), expected_y.end());
    expected.insert(expected.end(), expected_z.begin(), expected_z.end());
    EXPECT_EQ(field.download(session.queue()), expected);
}

// Fields written and read through mapped memory (the transfers of every pass) hold what the
// copying upload and download hold: the same floats at the same places, after a growth too,
// and appends after a mapped write keep it.
TEST(OpenClBuffers, MappedWritesAndReadsMatchTheCopies) {
    opencl::Session session{OpenClOptions{}};
    opencl::PointField field(session.context(), 3);
    for (const std::size_t count : {std::size_t{5}, std::size_t{3000}, std::size_t{0}}) {
        SCOPED_TRACE(count);
        field.write_mapped(session.queue(), count, [&](float* const* parts) {
            for (std::size_t i = 0; i < count; ++i) {
                for (int c = 0; c < 3; ++c) parts[c][i] = static_cast<float>(10 * i + c);
            }
        });
        ASSERT_EQ(field.size(), count);
        std::vector<float> expected(3 * count);
        for (std::size_t i = 0; i < count; ++i) {
            for (std::size_t c = 0; c < 3; ++c)
                expected[c * count + i] = static_cast<float>(10 * i + c);
        }
        EXPECT_EQ(field.download(session.queue()), expected);
        std::vector<float> read(3 * count, -1.0f);
        field.read_mapped(session.queue(), [&](const float* const* parts) {
            for (std::size_t i = 0; i < count; ++i) {
                for (std::size_t c = 0; c < 3; ++c) read[c * count + i] = parts[c][i];
            }
        });
        EXPECT_EQ(read, expected);
    }
    field.write_mapped(session.queue(), 2, [](float* const* parts) {
        for (int c = 0; c < 3; ++c) {
            parts[c][0] = static_cast<float>(c);
            parts[c][1] = static_cast<float>(c + 3);
        }
    });
    field.append(session.queue(), std::vector<float>(3 * 5000, 7.0f), 5000);
    const std::vector<float> all = field.download(session.queue());
    ASSERT_EQ(all.size(), 3u * 5002u);
    for (std::size_t c = 0; c < 3; ++c) {
        EXPECT_EQ(all[c * 5002], static_cast<float>(c));
        EXPECT_EQ(all[c * 5002 + 1], static_cast<float>(c + 3));
        EXPECT_EQ(all[c * 5002 + 2], 7.0f);
    }
}

TEST(OpenClBackendInput, MalformedListsAndSizesAreInputErrors) {
    Backend& backend = testing::shared_opencl_backend();
    const std::vector<Eigen::Vector3d> positions{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    NeighbourLists lists;
    lists.offsets = {0, 1, 2, 3};
    lists.indices = {1, 7, 0};  // row 1 names a point that does not exist
    std::vector<Eigen::Vector3d> out;
    try {
        passes_of(backend).estimate_normals(positions, lists, out);
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_TRUE(contains(e.what(), "row 1")) << e.what();
    }
    lists.indices = {1, 2, 0};
    const std::vector<Eigen::Vector3d> two_normals(2, Eigen::Vector3d::UnitZ());
    EXPECT_THROW(passes_of(backend).smooth_normals(positions, two_normals, lists,
                                                   NormalSmoothingParams{}, out),
                 InputError);
    NeighbourLists short_lists;
    short_lists.offsets = {0, 1};
    short_lists.indices = {1};
    EXPECT_THROW(passes_of(backend).estimate_normals(positions, short_lists, out), InputError);
}

TEST(OpenClBackendInput, AnEmptyCloudGivesEmptyResults) {
    Backend& backend = testing::shared_opencl_backend();
    std::vector<Eigen::Vector3d> out{{1, 2, 3}};
    passes_of(backend).estimate_normals({}, NeighbourLists{}, out);
    EXPECT_TRUE(out.empty());
    BoundaryDetection detection;
    BoundaryParams params;
    params.radius = 1.0;
    params.height_tolerance = 1.0;
    passes_of(backend).detect_boundary({}, {}, NeighbourLists{}, params, detection);
    EXPECT_TRUE(detection.flags.empty());
}

}  // namespace
}  // namespace lidar_refine
