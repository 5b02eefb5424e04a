#pragma once
// Files compiled into the binary at build time (robot files, the default program, the studio's
// web bundle).
#include <optional>
#include <span>
#include <string_view>

namespace pickplace::embedded {

struct EmbeddedFile {
  std::string_view path;  ///< relative to the folder it was embedded from, '/' separated
  std::string_view data;
};

/// The robot files of `robots/`, e.g. path "seed6r.yaml".
std::span<const EmbeddedFile> robotFiles();

/// The example task files the library ships as text: "pick_place.yaml", the default program.
std::span<const EmbeddedFile> exampleFiles();

/// The studio's web bundle (web/dist), e.g. path "index.html"; empty when it was not built.
/// Defined by the generated source compiled into the `pickplace` binary only.
std::span<const EmbeddedFile> webFiles();

/// Finds a file by its path in a table; nullopt when absent.
std::optional<std::string_view> find(std::span<const EmbeddedFile> files, std::string_view path);

}  // namespace pickplace::embedded
