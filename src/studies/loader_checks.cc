#include "studies/loader_checks.h"

#include <algorithm>
#include <system_error>

namespace qpole {
namespace fs = std::filesystem;

const char kPlainNameAllowed[] = "a plain name of [A-Za-z0-9_.-], not starting with '.' or '-'";

void RequirePlainName(const TomlTable& table, const std::string& key, const std::string& name,
                      const std::string& shown, const std::string& why) {
  if (!IsPlainName(name)) table.Fail(key, shown + " is not a plain name" + why, kPlainNameAllowed);
}

fs::path RequireFileBeside(const TomlTable& table, const std::string& key,
                           const std::string& written, const fs::path& file,
                           const std::string& allowed) {
  const fs::path path = (file.parent_path() / written).lexically_normal();
  std::error_code ec;
  if (!fs::exists(path, ec) || fs::is_directory(path, ec)) {
    table.Fail(key, QuoteToml(written) + " (" + path.string() + ") does not exist", allowed);
  }
  return path;
}

std::vector<int64_t> RequireDistinctSeeds(const TomlTable& table, const std::string& key,
                                          size_t min_size) {
  const std::vector<int64_t> list = *table.GetIntList(key, Range::AtLeast(0), min_size);
  for (size_t i = 0; i < list.size(); ++i) {
    if (std::find(list.begin(), list.begin() + i, list[i]) != list.begin() + i) {
      table.Fail(key, "names seed " + std::to_string(list[i]) + " twice", "distinct integers >= 0");
    }
  }
  return list;
}

std::string UnknownMetric(const std::string& metric, const std::string& nearest) {
  return "unknown metric '" + metric + "'" +
         (nearest.empty() ? "" : "; did you mean '" + nearest + "'?");
}

void RequireRunConfigKey(const Schema& schema, const std::string& key, const std::string& where,
                         const std::string& shown, const std::string& unknown) {
  if (schema.HasKey(key)) return;
  const std::string near = NearestKey(key, schema.Keys());
  ThrowKeyError(where, shown, unknown + (near.empty() ? "" : " (did you mean '" + near + "'?)"),
                "the run config's keys ('qpole keys' lists them)");
}

}  // namespace qpole
