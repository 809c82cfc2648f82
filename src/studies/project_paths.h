// Where qpole finds the project's own files (configs/studies,
// configs/report.toml, configs/claims.toml): beside the running code when it
// is installed (`pip install .`), else in the source tree it was built from.
#ifndef QPOLE_STUDIES_PROJECT_PATHS_H_
#define QPOLE_STUDIES_PROJECT_PATHS_H_

#include <filesystem>
#include <vector>

namespace qpole {

// The source tree qpole was built from (QPOLE_SOURCE_DIR at compile time).
std::filesystem::path SourceDirectory();

// The directories of the files that hold the running qpole code: the shared
// object this function is linked into (the Python module's _qpole) and the
// executable. An installed qpole (`pip install .`) keeps configs/ there, as
// it has no source tree to fall back on. Empty entries are left out.
std::vector<std::filesystem::path> CodeDirectories();

// `relative` (e.g. "configs/studies") under the current directory when it
// exists there, else under one of CodeDirectories(), else under
// SourceDirectory(). Returns the first candidate that exists; throws Error
// naming every place looked in when none does.
std::filesystem::path ResolveProjectPath(const std::filesystem::path& relative);

}  // namespace qpole

#endif  // QPOLE_STUDIES_PROJECT_PATHS_H_
