#include "studies/project_paths.h"

#include <dlfcn.h>

#include <algorithm>
#include <string>

#include "core/error.h"

#ifndef QPOLE_SOURCE_DIR
#define QPOLE_SOURCE_DIR ""
#endif

namespace qpole {
namespace fs = std::filesystem;

fs::path SourceDirectory() { return fs::path(QPOLE_SOURCE_DIR); }

std::vector<fs::path> CodeDirectories() {
  std::vector<fs::path> dirs;
  std::error_code ec;
  auto add = [&](const fs::path& file) {
    if (file.empty() || !file.has_parent_path()) return;
    const fs::path dir = fs::weakly_canonical(fs::absolute(file, ec), ec).parent_path();
    if (ec || dir.empty()) return;
    if (std::find(dirs.begin(), dirs.end(), dir) == dirs.end()) dirs.push_back(dir);
  };
  Dl_info info;
  if (dladdr(reinterpret_cast<const void*>(&CodeDirectories), &info) != 0 &&
      info.dli_fname != nullptr) {
    add(fs::path(info.dli_fname));  // the shared object (or, for an executable, argv[0])
  }
  add(fs::read_symlink("/proc/self/exe", ec));
  return dirs;
}

fs::path ResolveProjectPath(const fs::path& relative) {
  std::error_code ec;
  const fs::path here = fs::current_path(ec) / relative;
  if (!ec && fs::exists(here, ec)) return relative;
  std::string looked = "the current directory";
  for (const fs::path& dir : CodeDirectories()) {
    if (fs::exists(dir / relative, ec)) return dir / relative;
    looked += ", '" + dir.string() + "'";
  }
  const fs::path source = SourceDirectory();
  if (!source.empty() && fs::exists(source / relative, ec)) return source / relative;
  throw Error("cannot find '" + relative.string() + "' in " + looked + " (beside the qpole code) or " +
              (source.empty() ? std::string("in the source tree (unknown)")
                              : "in the source tree '" + source.string() + "'"));
}

}  // namespace qpole
