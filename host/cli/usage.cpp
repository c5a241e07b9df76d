#include <cstdio>

#include "cli/commands.hpp"
#include "lidar_refine/version.hpp"

namespace lidar_refine::cli {

void print_usage(std::FILE* out) {
    std::fprintf(
        out,
        "lidar-refine %s: feature-enhancing refinement of aerial LiDAR building points\n"
        "\n"
        "usage: lidar-refine COMMAND [arguments]\n"
        "\n"
        "commands:\n"
        "  refine INPUT OUTPUT   smooth, up-sample and enhance a cloud (.las .ply .xyz)\n"
        "  tile INPUT... --output-dir DIR  cut LAS inputs into tiles with a halo + manifest\n"
        "  merge MANIFEST OUT.las  join refined tiles (refine --manifest) into one file\n"
        "  info INPUT            format, counts, bounds, spacing, classes, CRS\n"
        "  synth SCENE OUTPUT    write a synthetic scene with analytic ground truth\n"
        "  eval SCENE CLOUD      JSON metrics of CLOUD against SCENE's truth\n"
        "  convert INPUT OUTPUT  read and write with no processing\n"
        "  devices               list the OpenCL devices (for --device)\n"
        "  bench                 time every stage on the reference and on OpenCL\n"
        "  validate INPUT        compare the OpenCL engine with the reference, stage by stage\n"
        "  render INPUT OUT.png  draw a cloud as a shaded picture (top or oblique view)\n"
        "\n"
        "`lidar-refine COMMAND --help` lists a command's options.\n"
        "Exit status: 0 success, 1 input or runtime error, 2 usage error.\n",
        kVersion);
}

}  // namespace lidar_refine::cli
