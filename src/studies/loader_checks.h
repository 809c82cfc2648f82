// Checks that the loaders of study files (studies/study.h) and space
// files (tuning/tune_space.h) share, so that each refusal is worded in
// one place. Each throws Error through TomlTable::Fail or ThrowKeyError, in
// the form of config/toml_doc.h ("FILE:LINE: key 'k': <what>; allowed: ...").
#ifndef QPOLE_STUDIES_LOADER_CHECKS_H_
#define QPOLE_STUDIES_LOADER_CHECKS_H_

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "config/schema.h"
#include "config/toml_doc.h"

namespace qpole {

// What a plain name (IsPlainName) may be, as a refusal says it.
extern const char kPlainNameAllowed[];

// Fails through `table`'s `key` with "<shown> is not a plain name<why>"
// unless `name` is a plain name (IsPlainName).
void RequirePlainName(const TomlTable& table, const std::string& key, const std::string& name,
                      const std::string& shown, const std::string& why = "");

// The file that `written`, the value of `table`'s `key`, names relative to
// the folder of `file` (the file being loaded), lexically normal. Fails
// through `key` with "<written, quoted> (<path>) does not exist" and
// `allowed` when it does not exist or is a directory.
std::filesystem::path RequireFileBeside(const TomlTable& table, const std::string& key,
                                        const std::string& written,
                                        const std::filesystem::path& file,
                                        const std::string& allowed);

// `table`'s list `key` of at least `min_size` integers >= 0 (as
// TomlTable::GetIntList checks it), none of them twice: fails through `key`
// with "names seed <s> twice" for the first repeat. REQUIRES: table.Has(key).
std::vector<int64_t> RequireDistinctSeeds(const TomlTable& table, const std::string& key,
                                          size_t min_size);

// "unknown metric '<metric>'", with "; did you mean '<nearest>'?" where
// `nearest` (NearestKey's answer) is not empty.
std::string UnknownMetric(const std::string& metric, const std::string& nearest);

// Throws ThrowKeyError(where, shown, <unknown> (did you mean '<nearest>'?),
// the run config's keys) unless `key` is a key of `schema`; the suggestion
// is left out where no key is near.
void RequireRunConfigKey(const Schema& schema, const std::string& key, const std::string& where,
                         const std::string& shown, const std::string& unknown);

}  // namespace qpole

#endif  // QPOLE_STUDIES_LOADER_CHECKS_H_
