#pragma once
/// Writing what a command produces without destroying anything else: a file is replaced only when it is a
/// regular file, is never left half-written, and folders are made only where asked.
#include <filesystem>
#include <string>
#include <string_view>

namespace semiactive::files {

/// Writes `text` to `file` atomically: into a new temporary file beside it (created exclusively), flushed
/// to the disk, then renamed over `file`; on any failure the temporary is removed and `file` is as it was.
/// Throws std::runtime_error naming the file and the reason when `file` exists and is not a regular file
/// (a device such as /dev/full, a FIFO, a directory, a symbolic link), when its folder does not exist
/// (folders are not made here: make_output_folder) or when the system refuses a step (e.g. disk full).
void write_file_atomically(const std::filesystem::path& file, std::string_view text);

/// Makes the output folder `folder` when it does not exist and its parent does (one level: the folder a
/// user named); nothing when it is a directory already. Throws std::runtime_error, prefixed by `what`
/// (e.g. "--out"), when it exists and is not a directory, or when its parent does not exist (the message
/// says to create it first with mkdir -p).
void make_output_folder(const std::filesystem::path& folder, const std::string& what);

}  // namespace semiactive::files
