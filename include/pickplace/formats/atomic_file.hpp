#pragma once
// Writes a file completely or not at all: the text goes to a temporary file beside the target,
// which is then renamed over it. A failed run never leaves a half-written or emptied output.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "pickplace/core/error.hpp"

namespace pickplace {

Result<void> writeFileAtomically(const std::string& path, std::string_view contents);

/// Several files that belong together (KRL's .src and .dat): every temporary file is written
/// first (and no target may be a folder), then they are renamed one after the other: a failure
/// to write leaves every target as it was. The error names the file (kind io).
Result<void> writeFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files);

/// Whether `path` can be written: a temporary file beside it is created and removed, and the
/// path must not be a folder. The error names the file (kind io). For checking before a long
/// computation whose result would go there.
Result<void> checkWritable(const std::string& path);

/// Reads a whole file; the error names the file.
Result<std::string> readTextFile(const std::string& path);

}  // namespace pickplace
