#include "pickplace/formats/atomic_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace pickplace {
namespace {

tl::unexpected<Error> ioError(const std::string& path, std::string message) {
  ErrorLocation location;
  location.file = path;
  return fail(ErrorKind::Io, std::move(message), std::move(location));
}

}  // namespace

namespace {

std::filesystem::path temporaryBeside(const std::string& path) {
  const std::filesystem::path target(path);
  return target.parent_path() / fmt::format(".{}.tmp-{}", target.filename().string(), ::getpid());
}

/// Writes the temporary file of `path`; removed again when the write fails.
Result<std::filesystem::path> writeTemporary(const std::string& path, std::string_view contents) {
  const std::filesystem::path temporary = temporaryBeside(path);
  std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
  if (!out) return ioError(path, fmt::format("{}: cannot write ({})", path, std::strerror(errno)));
  out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
  out.flush();
  if (!out) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    return ioError(path, fmt::format("{}: write failed ({})", path, std::strerror(errno)));
  }
  return temporary;
}

}  // namespace

Result<void> writeFileAtomically(const std::string& path, std::string_view contents) {
  return writeFilesAtomically({{path, std::string(contents)}});
}

Result<void> writeFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files) {
  namespace fs = std::filesystem;
  // A folder in the way would only fail at the renames: refuse it before anything is written.
  for (const auto& [path, contents] : files) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
      return ioError(path, fmt::format("{}: is a folder, not a file", path));
    }
  }
  std::vector<fs::path> temporaries;
  const auto remove_temporaries = [&] {
    std::error_code ignored;
    for (const fs::path& t : temporaries) fs::remove(t, ignored);
  };
  for (const auto& [path, contents] : files) {
    auto temporary = writeTemporary(path, contents);
    if (!temporary) {
      remove_temporaries();
      return tl::unexpected(temporary.error());
    }
    temporaries.push_back(*temporary);
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::error_code ec;
    fs::rename(temporaries[i], files[i].first, ec);
    if (ec) {
      remove_temporaries();
      return ioError(files[i].first,
                     fmt::format("{}: cannot replace ({})", files[i].first, ec.message()));
    }
  }
  return {};
}

Result<void> checkWritable(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return ioError(path, fmt::format("{}: is a folder, not a file", path));
  }
  auto temporary = writeTemporary(path, "");
  if (!temporary) return tl::unexpected(temporary.error());
  std::filesystem::remove(*temporary, ec);
  return {};
}

Result<std::string> readTextFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return ioError(path, fmt::format("{}: is a directory, not a file", path));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return ioError(path, fmt::format("{}: cannot open ({})", path, std::strerror(errno)));
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace pickplace
