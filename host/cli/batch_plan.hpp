#pragma once
// Which files a batch refines and where each output goes, decided before any is read: the
// inputs in a fixed order (as given; a folder's files sorted by name), each output in the
// output folder under its input's name. Mistakes that would spoil the whole batch (two inputs
// with one output name, an output that would overwrite its input, an unwritable folder) are
// usage errors here; a missing or unreadable input is not: it fails alone when its turn comes.

#include <cstdint>
#include <string>
#include <vector>

#include "cli/batch_options.hpp"

namespace lidar_refine::cli {

struct BatchFile {
    std::string input;
    std::string output;
    std::uintmax_t input_bytes = 0;  ///< 0 when it cannot be read: the work measure for the ETA
};

/// "[3/12] INPUT": how the batch's lines, errors and warnings name file `index`.
std::string batch_file_label(const std::vector<BatchFile>& files, std::size_t index);

/// The files of a batch: `inputs` are files or folders (a folder gives its .las, .laz, .ply and
/// .xyz files, not its subfolders), then the lines of each --input-list. Creates the output
/// folder when missing. Throws UsageError, InputError (a list that cannot be read) or IoError
/// (an output folder that cannot be made or written).
std::vector<BatchFile> plan_batch(const std::vector<std::string>& inputs,
                                  const BatchOptions& options);

}  // namespace lidar_refine::cli
