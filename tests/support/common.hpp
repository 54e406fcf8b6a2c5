// Small helpers many test files use, defined once: the test files of a module are compiled in unity
// batches (tests/CMakeLists.txt), so two files defining the same file-local name would clash.
#pragma once

#include <filesystem>
#include <string>

namespace raydar::testing {

// The source tree, for shipped scenarios and tests/data (RAYDAR_SOURCE_DIR, set by tests/CMakeLists.txt).
inline const std::filesystem::path kSrc = RAYDAR_SOURCE_DIR;

// Whether `text` contains `part` (error messages, logs, file contents).
inline bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace raydar::testing
