#pragma once

// Reading the text files of the mesh formats as exporters write them: UTF-8 with or without a
// byte order mark, or UTF-16 (Windows tools), all decoded to UTF-8.

#include "import_report.h"

#include <filesystem>
#include <string>

namespace meshio {

// The whole file as bytes. Throws engine::Error "<file>: cannot read the file".
std::string readFileBytes(const std::filesystem::path& file);

// `bytes` as UTF-8 text: a UTF-8 byte order mark is skipped and UTF-16 (little or big endian,
// recognised by its byte order mark or, without one, by the zero bytes of ASCII text) is
// decoded, each with a warning at line 1. Malformed UTF-16 (an odd byte count, an unpaired
// surrogate) throws engine::Error.
std::string decodeText(std::string bytes, const std::filesystem::path& file, ImportReport& report);

}  // namespace meshio
