// The extension module lidar_refine._core: the C++ library over numpy arrays. The Python layer
// (lidar_refine/__init__.py and friends) checks shapes and dtypes, turns keyword parameters
// into the command line's flags and builds the result objects; this file converts arrays,
// releases the GIL around the work and maps C++ exceptions onto lidar_refine's exception classes.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdio>
#include <cstring>
#include <mutex>
#include <numeric>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "cli/refine_job.hpp"
#include "lidar_refine/error.hpp"
#include "lidar_refine/log.hpp"
#include "lidar_refine/opencl.hpp"
#include "lidar_refine/stages.hpp"
#include "lidar_refine/version.hpp"
#include "synth/synth.hpp"

namespace py = pybind11;

namespace lidar_refine {
namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using ByteArray = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>;

// The library's warnings, kept until the Python layer takes them after each call and hands
// them to Python's warnings module (a warning raised as an error must not unwind through C++
// worker threads, and those threads do not hold the GIL).
std::mutex g_warnings_mutex;
std::vector<std::string> g_warnings;

void collect_warnings() {
    set_log_sink([](LogLevel level, const std::string& message) {
        if (level != LogLevel::kWarning) return;
        const std::lock_guard<std::mutex> lock(g_warnings_mutex);
        g_warnings.push_back(message);
    });
}

std::vector<std::string> take_warnings() {
    const std::lock_guard<std::mutex> lock(g_warnings_mutex);
    return std::move(g_warnings);
}

std::vector<Eigen::Vector3d> to_vectors(const DoubleArray& array) {
    const auto view = array.unchecked<2>();
    std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(view.shape(0)));
    for (py::ssize_t i = 0; i < view.shape(0); ++i) {
        out[static_cast<std::size_t>(i)] = {view(i, 0), view(i, 1), view(i, 2)};
    }
    return out;
}

py::array_t<double> to_array(const std::vector<Eigen::Vector3d>& vectors,
                             const Eigen::Vector3d& offset) {
    py::array_t<double> out({static_cast<py::ssize_t>(vectors.size()), py::ssize_t{3}});
    auto view = out.mutable_unchecked<2>();
    for (std::size_t i = 0; i < vectors.size(); ++i) {
        const Eigen::Vector3d v = vectors[i] + offset;
        for (py::ssize_t c = 0; c < 3; ++c) view(static_cast<py::ssize_t>(i), c) = v[c];
    }
    return out;
}

template <typename T, typename Source>
py::array_t<T> to_flat_array(const std::vector<Source>& values) {
    py::array_t<T> out(static_cast<py::ssize_t>(values.size()));
    T* data = out.mutable_data();
    for (std::size_t i = 0; i < values.size(); ++i) data[i] = static_cast<T>(values[i]);
    return out;
}

// A cloud of original points from the arrays the Python layer checked. Each point gets a
// one-byte attribute record of its own, so that the library tracks, through selection,
// insertion and merging, which original every output point is or was inserted next to.
PointCloud cloud_from_arrays(const DoubleArray& xyz, const std::optional<DoubleArray>& normals,
                             const std::optional<ByteArray>& classification) {
    PointCloud cloud = make_point_cloud(to_vectors(xyz));
    if (normals) cloud.normals = to_vectors(*normals);
    if (classification) {
        const std::uint8_t* data = classification->data();
        cloud.classification.assign(data, data + classification->size());
    }
    auto records = std::make_shared<SourceRecords>();
    records->record_size = 1;
    records->bytes.assign(cloud.size(), 0);
    cloud.records = std::move(records);
    cloud.source_index.resize(cloud.size());
    std::iota(cloud.source_index.begin(), cloud.source_index.end(), 0u);
    validate_point_cloud(cloud, "xyz");
    require_plausible_extent(cloud, "xyz");
    return cloud;
}

cli::RefineCommandOptions parse_refine_flags(const std::vector<std::string>& flags) {
    cli::RefineCommandOptions options;
    const auto positional =
        cli::parse_arguments(flags, cli::refine_option_table(options), "refine");
    if (!positional.empty()) {
        throw cli::UsageError("refine: unexpected argument '" + positional[0] + "'");
    }
    return options;
}

py::dict cloud_to_dict(const PointCloud& cloud) {
    py::dict out;
    out["xyz"] = to_array(cloud.positions, cloud.origin);
    out["normals"] = cloud.has_normals()
                         ? py::object(to_array(cloud.normals, Eigen::Vector3d::Zero()))
                         : py::object(py::none());
    out["labels"] = cloud.has_labels() ? py::object(to_flat_array<std::uint8_t>(cloud.labels))
                                       : py::object(py::none());
    out["classification"] = cloud.classification.empty()
                                ? py::object(py::none())
                                : py::object(to_flat_array<std::uint8_t>(cloud.classification));
    out["original_count"] = cloud.original_count;
    return out;
}

// refine() of the Python API: the command line's refine between reading and writing.
py::dict refine_arrays(const DoubleArray& xyz, const std::optional<DoubleArray>& normals,
                       const std::optional<ByteArray>& classification,
                       const std::vector<std::string>& flags) {
    const cli::RefineCommandOptions options = parse_refine_flags(flags);
    const cli::CheckedRefineOptions checked = cli::check_refine_options(options);
    PointCloud input = cloud_from_arrays(xyz, normals, classification);
    PointCloud output;
    cli::RefineRun run;
    run.input_path = "<array>";
    run.output_path = "<array>";
    {
        const py::gil_scoped_release release;
        output = cli::refine_selected_points(input, options, checked, {}, run);
    }
    py::dict out = cloud_to_dict(output);
    out["source_index"] = to_flat_array<std::uint32_t>(output.source_index);
    out["report_json"] = cli::format_refine_report(run);
    return out;
}

// The parameters of the stage functions: the refine flags, resolved with the cloud's spacing.
RefineParams resolved_params(const PointCloud& cloud, const cli::RefineCommandOptions& options) {
    options.params.validate();
    const SpacingEstimate spacing = estimate_spacing(cloud, options.params.spacing);
    if (!(spacing.spacing > 0.0)) {
        throw InputError("xyz: the point spacing is undefined (fewer than 2 distinct points)");
    }
    return options.params.resolve(spacing.spacing);
}

py::dict spacing_of(const DoubleArray& xyz, const std::vector<std::string>& flags) {
    const cli::RefineCommandOptions options = parse_refine_flags(flags);
    options.params.validate();
    const PointCloud cloud = cloud_from_arrays(xyz, std::nullopt, std::nullopt);
    SpacingEstimate spacing;
    {
        const py::gil_scoped_release release;
        spacing = estimate_spacing(cloud, options.params.spacing);
    }
    py::dict out;
    out["spacing"] = spacing.spacing;
    out["area"] = spacing.area;
    out["duplicates"] = spacing.duplicates;
    out["distinct"] = spacing.distinct;
    out["inner_fraction"] = spacing.inner_fraction;
    out["neighbour_spacing"] = spacing.neighbour_spacing;
    out["from_neighbours"] = spacing.from_neighbours;
    return out;
}

py::array_t<double> normals_of(const DoubleArray& xyz, const std::vector<std::string>& flags) {
    const cli::RefineCommandOptions options = parse_refine_flags(flags);
    PointCloud cloud = cloud_from_arrays(xyz, std::nullopt, std::nullopt);
    const RefineParams p = resolved_params(cloud, options);
    auto backend = cli::make_backend(options, cloud.size());
    {
        const py::gil_scoped_release release;
        estimate_normals(cloud, p.normals, *backend);
    }
    return to_array(cloud.normals, Eigen::Vector3d::Zero());
}

py::dict boundary_of(const DoubleArray& xyz, const std::optional<DoubleArray>& normals,
                     const std::vector<std::string>& flags) {
    const cli::RefineCommandOptions options = parse_refine_flags(flags);
    PointCloud cloud = cloud_from_arrays(xyz, normals, std::nullopt);
    const RefineParams p = resolved_params(cloud, options);
    auto backend = cli::make_backend(options, cloud.size());
    BoundaryDetection detection;
    std::size_t blocks = 0;
    {
        const py::gil_scoped_release release;
        if (!cloud.has_normals()) estimate_normals(cloud, p.normals, *backend);
        blocks = compute_roof_blocks(cloud, p.boundary);
        detection = detect_boundary(cloud, p.boundary, *backend);
    }
    py::dict out;
    out["boundary"] = to_flat_array<bool>(detection.flags);
    out["largest_gap"] = to_flat_array<double>(detection.largest_gap);
    out["roof_blocks"] = to_flat_array<std::int32_t>(cloud.roof_blocks);
    out["roof_block_count"] = blocks;
    out["normals"] = to_array(cloud.normals, Eigen::Vector3d::Zero());
    return out;
}

py::dict synth_scene(const std::string& name, const std::vector<std::string>& flags) {
    SceneOptions options;
    cli::parse_scene_flags(flags, options);
    SyntheticScene scene;
    {
        const py::gil_scoped_release release;
        scene = make_scene(name, options);
    }
    py::dict out = cloud_to_dict(scene.cloud);
    out["name"] = scene.name;
    out["nominal_spacing"] = scene.nominal_spacing;
    return out;
}

py::list devices() {
    py::list out;
    for (const OpenClDeviceInfo& info : list_opencl_devices()) {
        py::dict d;
        d["index"] = info.index;
        d["platform"] = info.platform;
        d["name"] = info.name;
        d["type"] = info.type;
        d["version"] = info.version;
        d["compute_units"] = info.compute_units;
        d["global_memory_bytes"] = info.global_memory_bytes;
        d["description"] = info.describe();
        out.append(d);
    }
    return out;
}

// `lidar-refine refine ARGS` (paths and flags), errors thrown instead of printed.
int refine_file(const std::vector<std::string>& args) {
    const py::gil_scoped_release release;
    return cli::run_refine(args);
}

// The flags of `lidar-refine refine`: (flag, value names, help) per option.
std::vector<std::tuple<std::string, std::vector<std::string>, std::string>> refine_flags() {
    cli::RefineCommandOptions options;
    std::vector<std::tuple<std::string, std::vector<std::string>, std::string>> out;
    for (const cli::OptionSpec& spec : cli::refine_option_table(options)) {
        out.emplace_back(spec.flag, spec.value_names, spec.help);
    }
    return out;
}

int run_command_line(const std::vector<std::string>& arguments) {
    cli::log_warnings_to_stderr();
    int status = 0;
    {
        const py::gil_scoped_release release;
        status = cli::run_command_line(arguments);
        std::fflush(stdout);
        std::fflush(stderr);
    }
    collect_warnings();
    return status;
}

// Raises the exception class `kind` of lidar_refine/_errors.py with `message`.
void set_python_error(const char* kind, const std::exception& error) {
    const py::object errors = py::module_::import("lidar_refine._errors");
    PyErr_SetString(errors.attr(kind).ptr(), error.what());
}

// C++ exceptions as the classes of lidar_refine/_errors.py, messages unchanged; others are
// left to pybind11's own translation.
void translate_exceptions(std::exception_ptr pending) {
    try {
        std::rethrow_exception(pending);
    } catch (const cli::UsageError& e) {
        set_python_error("ParameterError", e);
    } catch (const InvalidParameter& e) {
        set_python_error("ParameterError", e);
    } catch (const IoError& e) {
        set_python_error("FileError", e);
    } catch (const InputError& e) {
        set_python_error("InputError", e);
    } catch (const NoDeviceError& e) {
        set_python_error("DeviceError", e);
    } catch (const OpenClError& e) {
        set_python_error("DeviceError", e);
    } catch (const KernelBuildError& e) {
        set_python_error("DeviceError", e);
    } catch (const Error& e) {
        set_python_error("Error", e);
    }
}

}  // namespace
}  // namespace lidar_refine

PYBIND11_MODULE(_core, m) {
    using namespace lidar_refine;
    m.doc() = "lidar-refine's C++ library (internal: use the lidar_refine package)";
    m.attr("version") = kVersion;
    py::register_exception_translator(translate_exceptions);
    collect_warnings();
    m.def("take_warnings", &take_warnings);
    m.def("refine_arrays", &refine_arrays, py::arg("xyz"), py::arg("normals"),
          py::arg("classification"), py::arg("flags"));
    m.def("spacing_of", &spacing_of, py::arg("xyz"), py::arg("flags"));
    m.def("normals_of", &normals_of, py::arg("xyz"), py::arg("flags"));
    m.def("boundary_of", &boundary_of, py::arg("xyz"), py::arg("normals"), py::arg("flags"));
    m.def("synth_scene", &synth_scene, py::arg("name"), py::arg("flags"));
    m.def("devices", &devices);
    m.def("refine_flags", &refine_flags);
    m.def("refine_file", &refine_file, py::arg("args"));
    m.def("run_command_line", &run_command_line, py::arg("arguments"));
}
