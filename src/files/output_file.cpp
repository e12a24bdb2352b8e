#include "semiactive/files/output_file.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace semiactive::files {

namespace fs = std::filesystem;

namespace {

std::string kind_of(fs::file_type type) {
  switch (type) {
    case fs::file_type::directory:
      return "a directory";
    case fs::file_type::symlink:
      return "a symbolic link";
    case fs::file_type::block:
    case fs::file_type::character:
      return "a device";
    case fs::file_type::fifo:
      return "a FIFO";
    case fs::file_type::socket:
      return "a socket";
    default:
      return "not a regular file";
  }
}

[[noreturn]] void fail(const fs::path& file, const std::string& reason) {
  throw std::runtime_error(file.string() + ": " + reason);
}

std::string system_reason(int error) {
  return std::strerror(error);
}

}  // namespace

void write_file_atomically(const fs::path& file, std::string_view text) {
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(file, ec);
  if (fs::exists(status) && status.type() != fs::file_type::regular)
    fail(file,
         "exists and is " + kind_of(status.type()) + ": only a regular file is replaced (name another file)");
  const fs::path folder = file.has_parent_path() ? file.parent_path() : fs::path(".");
  const fs::file_status folder_status = fs::status(folder, ec);
  if (!fs::exists(folder_status))
    fail(file, "the folder " + folder.string() + " does not exist (create it first: mkdir -p " +
                   folder.string() + ")");
  if (!fs::is_directory(folder_status)) fail(file, folder.string() + " is not a directory");

  // A name no one else uses: O_EXCL refuses whatever is there (a FIFO, a link planted by someone else).
  fs::path temporary = file;
  temporary += ".partial." + std::to_string(::getpid());
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) fail(temporary, "cannot create: " + system_reason(errno));
  const auto abandon = [&](const std::string& reason) {
    ::close(fd);
    ::unlink(temporary.c_str());
    fail(file, reason);
  };
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) abandon("write failed: " + system_reason(n < 0 ? errno : EIO) + " (nothing replaced)");
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) abandon("write failed: " + system_reason(errno) + " (nothing replaced)");
  if (::close(fd) != 0) {
    ::unlink(temporary.c_str());
    fail(file, "write failed: " + system_reason(errno) + " (nothing replaced)");
  }
  // Checked again just before: the target may have been replaced by something else meanwhile.
  const fs::file_status now = fs::symlink_status(file, ec);
  if (fs::exists(now) && now.type() != fs::file_type::regular) {
    ::unlink(temporary.c_str());
    fail(file,
         "exists and is " + kind_of(now.type()) + ": only a regular file is replaced (name another file)");
  }
  if (std::rename(temporary.c_str(), file.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    fail(file, "cannot replace: " + system_reason(error));
  }
}

void make_output_folder(const fs::path& folder, const std::string& what) {
  std::error_code ec;
  const fs::file_status status = fs::status(folder, ec);
  if (fs::is_directory(status)) return;
  if (fs::exists(status))
    throw std::runtime_error(what + ": " + folder.string() + " exists and is " + kind_of(status.type()) +
                             ", not a folder");
  const fs::path parent = folder.has_parent_path() ? folder.parent_path() : fs::path(".");
  if (!fs::is_directory(fs::status(parent, ec)))
    throw std::runtime_error(what + ": " + folder.string() + ": its parent folder " + parent.string() +
                             " does not exist (create it first: mkdir -p " + parent.string() + ")");
  if (!fs::create_directory(folder, ec) && ec)
    throw std::runtime_error(what + ": " + folder.string() + ": cannot create the folder: " + ec.message());
}

}  // namespace semiactive::files
