// Reading qpole's TOML files: run configs, studies, configs/report.toml and
// configs/claims.toml all go through this one reader, so every message about
// a bad file has the same form:
//
//   FILE:LINE:COL: invalid TOML: <what the parser says>
//   FILE:LINE: key 'section.name': <what is wrong>; allowed: <what is>
//
// LINE is that of the offending value, or of the enclosing table when a
// required key is missing. Values given on the command line say
// "--set key=value" in place of FILE:LINE.
//
// A loader parses a file into a TomlDoc, takes its Root() table, declares the
// keys each table may hold once (TomlTable::AllowKeys: any other key is an
// error naming the nearest allowed one), and fetches typed values by key.
// Every getter checks the type and, where one is given, the range or the
// allowed strings; a loader's own checks of a value (a name's spelling, a
// combination of keys) report through TomlTable::Fail in the same form.
#ifndef QPOLE_CONFIG_TOML_DOC_H_
#define QPOLE_CONFIG_TOML_DOC_H_

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <toml++/toml.h>
#include <utility>
#include <vector>

#include "config/schema.h"

namespace qpole {

// Throws Error "<where>: key '<key>': <what>[; allowed: <allowed>]".
// `where` is "FILE:LINE" or "--set key=value".
[[noreturn]] void ThrowKeyError(const std::string& where, const std::string& key,
                                const std::string& what, const std::string& allowed);

// Throws Error for `key`, which is not one of `candidates` (full keys):
// "...: unknown key (did you mean '<nearest>'?); allowed: <allowed>".
// Empty `allowed`: the candidates, listed.
[[noreturn]] void ThrowUnknownKey(const std::string& where, const std::string& key,
                                  const std::vector<std::string>& candidates,
                                  const std::string& allowed = "");

// "FILE:LINE" for `node` of a document parsed from `file` (line 1 where
// toml++ knows no line).
std::string WhereInFile(const std::string& file, const toml::node& node);

// A value as a message shows it: `string "x"`, `integer 3`, `floating-point
// 0.5`, `boolean true`, `array [1, 2]`, `a table`.
std::string DescribeTomlValue(const toml::node& node);

// "a list of ..." text for lists of [min_size, max_size] elements, each
// described by `each` ("integers >= 1").
std::string ListAllowed(size_t min_size, size_t max_size, const std::string& each);

// Typed reads of one value, `node`, of key `key` written at `where`. Each
// throws (ThrowKeyError) for a wrong type or a value outside what is allowed,
// stating the value and what is allowed.
bool ReadTomlBool(const toml::node& node, const std::string& where, const std::string& key);
// An integer in `range`.
int64_t ReadTomlInt(const toml::node& node, const std::string& where, const std::string& key,
                    const Range& range);
// A finite number (integer or float) in `range` (Range::Contains: never inf
// or nan).
double ReadTomlDouble(const toml::node& node, const std::string& where,
                      const std::string& key, const Range& range);
// A string; with non-empty `one_of`, one of those.
std::string ReadTomlString(const toml::node& node, const std::string& where,
                           const std::string& key, const std::vector<std::string>& one_of);
// Lists of [min_size, max_size] elements (SIZE_MAX: no upper bound); element
// i is named key[i] in messages.
std::vector<int64_t> ReadTomlIntList(const toml::node& node, const std::string& where,
                                     const std::string& key, const Range& range,
                                     size_t min_size, size_t max_size);
std::vector<double> ReadTomlDoubleList(const toml::node& node, const std::string& where,
                                       const std::string& key, const Range& range,
                                       size_t min_size, size_t max_size);
std::vector<std::string> ReadTomlStringList(const toml::node& node, const std::string& where,
                                            const std::string& key, size_t min_size,
                                            size_t max_size);

// `s` as a TOML basic string, quotes included: `"`, `\\` and control
// characters escaped.
std::string QuoteToml(const std::string& s);

// A config value (boolean, integer, float, string or list of those) written
// back as TOML text that reads back to the same value: integers in full,
// floats in plain decimals where that is short ("0.0005", not "5e-04") and
// in shortest round-trip form otherwise. Throws Error at `where`, naming
// `key`, for tables and dates.
std::string TomlValueText(const toml::node& node, const std::string& where,
                          const std::string& key);

// True for a name that may name a directory or a file: non-empty, of ASCII
// letters, digits, '_', '.' and '-', not starting with '.' or '-'.
bool IsPlainName(const std::string& s);

class TomlDoc;

// One table of a TomlDoc, with its dotted path ("study", "claim[2]",
// "study[1].figure[3]": the n-th of an array of tables, from 1) and its
// file. A cheap view; it keeps its document alive.
class TomlTable {
 public:
  const std::string& file() const { return *file_; }
  // "" for the document's root table.
  const std::string& path() const { return path_; }
  // The full key of `key` in this table ("study.name"; "name" at the root).
  std::string KeyPath(const std::string& key) const;
  // "FILE:LINE" of `key`'s value, or of this table where it has no `key`.
  std::string Where(const std::string& key) const;
  // "FILE:LINE" of this table.
  std::string Where() const;

  // Throws for the first key (in file order) not in `allowed`, naming the
  // nearest allowed key and listing them all.
  void AllowKeys(const std::vector<std::string>& allowed) const;
  bool Has(const std::string& key) const;
  bool empty() const;

  // Optional keys: nullopt when absent; a wrong type or a value outside what
  // is allowed throws.
  std::optional<bool> GetBool(const std::string& key) const;
  std::optional<int64_t> GetInt(const std::string& key, const Range& range = Range::Any()) const;
  std::optional<double> GetDouble(const std::string& key,
                                  const Range& range = Range::Any()) const;
  std::optional<std::string> GetString(const std::string& key,
                                       const std::vector<std::string>& one_of = {}) const;
  std::optional<std::vector<std::string>> GetStringList(const std::string& key,
                                                        size_t min_size = 0,
                                                        size_t max_size = SIZE_MAX) const;
  std::optional<std::vector<int64_t>> GetIntList(const std::string& key,
                                                 const Range& range = Range::Any(),
                                                 size_t min_size = 0,
                                                 size_t max_size = SIZE_MAX) const;
  std::optional<std::vector<double>> GetDoubleList(const std::string& key,
                                                   const Range& range = Range::Any(),
                                                   size_t min_size = 0,
                                                   size_t max_size = SIZE_MAX) const;
  // A sub-table (`[a.b]`, `b = { ... }`); anything else throws.
  std::optional<TomlTable> GetTable(const std::string& key) const;
  // An array of tables (`[[a.b]]`, `b = [{ ... }, ...]`) of at least
  // `min_size`; absent: empty. Anything else throws.
  std::vector<TomlTable> GetTableArray(const std::string& key, size_t min_size = 0) const;

  // Required keys: a missing key throws, at this table's line, saying what
  // is allowed.
  std::string RequireString(const std::string& key,
                            const std::vector<std::string>& one_of = {}) const;
  TomlTable RequireTable(const std::string& key) const;

  // Every key of this table with its value, in file order (sub-tables
  // included, not flattened).
  std::vector<std::pair<std::string, const toml::node*>> Entries() const;
  // The leaves under this table in file order, nested tables flattened to
  // dotted keys relative to it ("dqn.n_step" for [t.dqn] n_step or
  // "dqn.n_step" = ...). Arrays are leaves.
  struct Leaf {
    std::string key;
    const toml::node* node;
    std::string where;  // FILE:LINE of the value
  };
  std::vector<Leaf> Leaves() const;
  // The raw value of `key`, or nullptr.
  const toml::node* Node(const std::string& key) const;

  // Throws "<Where(key)>: key '<KeyPath(key)>': <what>; allowed: <allowed>",
  // for a loader's own checks of a value.
  [[noreturn]] void Fail(const std::string& key, const std::string& what,
                         const std::string& allowed) const;

 private:
  friend class TomlDoc;
  TomlTable(std::shared_ptr<const toml::table> root, const toml::table* table,
            std::shared_ptr<const std::string> file, std::string path)
      : root_(std::move(root)), table_(table), file_(std::move(file)), path_(std::move(path)) {}
  std::shared_ptr<const toml::table> root_;
  const toml::table* table_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
};

// A parsed TOML file.
class TomlDoc {
 public:
  // Parses `text`, read from `file` (which names it in messages). Throws
  // Error "FILE:LINE:COL: invalid TOML: ..." for a syntax error.
  static TomlDoc Parse(const std::string& text, const std::string& file);
  // Reads and parses `path`. Throws Error when it does not exist or cannot be
  // read (`what` names the kind of file: "config file", "study file").
  static TomlDoc Load(const std::filesystem::path& path, const std::string& what);

  TomlTable Root() const;
  const std::string& file() const { return *file_; }

 private:
  TomlDoc() = default;
  std::shared_ptr<const toml::table> root_;
  std::shared_ptr<const std::string> file_;
};

}  // namespace qpole

#endif  // QPOLE_CONFIG_TOML_DOC_H_
