#include "config/schema.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <toml++/toml.h>

#include "core/error.h"
#include "core/io.h"

namespace qpole {

namespace {

enum class Kind { kBool, kInt64, kInt, kDouble, kString, kIntList, kDoubleList };

const char* KindName(Kind k) {
  switch (k) {
    case Kind::kBool: return "a boolean";
    case Kind::kInt64:
    case Kind::kInt: return "an integer";
    case Kind::kDouble: return "a number";
    case Kind::kString: return "a string";
    case Kind::kIntList: return "a list of integers";
    case Kind::kDoubleList: return "a list of numbers";
  }
  return "?";
}

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') { out += "\\n"; continue; }
    out += c;
  }
  return out + "\"";
}

std::string FormatInt(int64_t v) { return std::to_string(v); }

template <typename T, typename F>
std::string FormatList(const std::vector<T>& v, F f) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) s += ", ";
    s += f(v[i]);
  }
  return s + "]";
}

std::string DescribeNode(const toml::node& node) {
  std::ostringstream out;
  if (node.is_string()) {
    out << "string " << Quote(*node.value<std::string>());
  } else if (node.is_table()) {
    out << "a table";
  } else {
    node.visit([&](auto&& n) {
      using T = std::decay_t<decltype(n)>;
      if constexpr (toml::is_array<T>) {
        out << "array " << n;
      } else if constexpr (toml::is_value<T>) {
        out << node.type() << " " << n;
      } else {
        out << node.type();
      }
    });
  }
  return out.str();
}

}  // namespace

bool Range::Contains(double v) const {
  // No key takes inf or nan: a non-finite learning rate, Q-table bound or
  // initial value would only poison the run later.
  if (!std::isfinite(v)) return false;
  if (low_open ? !(v > low) : !(v >= low)) return false;
  if (high_open ? !(v < high) : !(v <= high)) return false;
  return true;
}

std::string Range::Describe() const {
  bool has_low = std::isfinite(low), has_high = std::isfinite(high);
  auto num = [](double v) {
    std::string s = FormatDouble(v);
    if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
    return s;
  };
  if (has_low && has_high) {
    return std::string("in ") + (low_open ? "(" : "[") + num(low) + ", " +
           num(high) + (high_open ? ")" : "]");
  }
  if (has_low) return (low_open ? "> " : ">= ") + num(low);
  if (has_high) return (high_open ? "< " : "<= ") + num(high);
  return "any finite number";
}

struct Schema::Entry {
  std::string key;
  Kind kind;
  void* field;
  Range range;
  std::vector<std::string> allowed;
  size_t min_size = 0, max_size = 0;
  std::string doc;
  std::string default_text;
  bool resume_safe = false;
};

Schema::Schema() = default;
Schema::~Schema() = default;

void Schema::Add(Entry entry) {
  QPOLE_CHECK(FindOrNull(entry.key) == nullptr);
  entries_.push_back(std::move(entry));
  entries_.back().default_text = ValueText(entries_.back().key);
}

void Schema::AddBool(const std::string& key, bool* field, const std::string& doc) {
  Add({key, Kind::kBool, field, {}, {}, 0, 0, doc, ""});
}
void Schema::AddInt(const std::string& key, int64_t* field, Range range,
                    const std::string& doc) {
  Add({key, Kind::kInt64, field, range, {}, 0, 0, doc, ""});
}
void Schema::AddInt(const std::string& key, int* field, Range range,
                    const std::string& doc) {
  Range r = range;
  r.low = std::max(r.low, double(std::numeric_limits<int>::min()));
  r.high = std::min(r.high, double(std::numeric_limits<int>::max()));
  Add({key, Kind::kInt, field, r, {}, 0, 0, doc, ""});
}
void Schema::AddDouble(const std::string& key, double* field, Range range,
                       const std::string& doc) {
  Add({key, Kind::kDouble, field, range, {}, 0, 0, doc, ""});
}
void Schema::AddString(const std::string& key, std::string* field,
                       std::vector<std::string> allowed, const std::string& doc) {
  Add({key, Kind::kString, field, {}, std::move(allowed), 0, 0, doc, ""});
}
void Schema::AddIntList(const std::string& key, std::vector<int64_t>* field,
                        Range range, size_t min_size, size_t max_size,
                        const std::string& doc) {
  Add({key, Kind::kIntList, field, range, {}, min_size, max_size, doc, ""});
}
void Schema::AddDoubleList(const std::string& key, std::vector<double>* field,
                           Range range, size_t min_size, size_t max_size,
                           const std::string& doc) {
  Add({key, Kind::kDoubleList, field, range, {}, min_size, max_size, doc, ""});
}
void Schema::MarkResumeSafe(const std::string& key) {
  Find(key, "").resume_safe = true;
}
bool Schema::IsResumeSafe(const std::string& key) const {
  const Entry* e = FindOrNull(key);
  return e != nullptr && e->resume_safe;
}
void Schema::AddCheck(std::function<void()> check) {
  checks_.push_back(std::move(check));
}

const Schema::Entry* Schema::FindOrNull(const std::string& key) const {
  for (const Entry& e : entries_) {
    if (e.key == key) return &e;
  }
  return nullptr;
}

std::vector<std::string> Schema::Keys() const {
  std::vector<std::string> keys;
  for (const Entry& e : entries_) keys.push_back(e.key);
  return keys;
}

bool Schema::HasKey(const std::string& key) const { return FindOrNull(key) != nullptr; }

Schema::Entry& Schema::Find(const std::string& key, const std::string& origin) {
  for (Entry& e : entries_) {
    if (e.key == key) return e;
  }
  std::string msg = "unknown config key '" + key + "'";
  if (!origin.empty()) msg += " (in " + origin + ")";
  std::string near = NearestKey(key, Keys());
  if (!near.empty()) msg += "; did you mean '" + near + "'?";
  msg += " 'qpole keys' lists every key";
  throw Error(msg);
}

namespace {

[[noreturn]] void TypeError(const std::string& key, Kind kind,
                            const toml::node& node, const std::string& origin) {
  std::string msg = "config key '" + key + "' must be " + KindName(kind) +
                    ", got " + DescribeNode(node);
  if (!origin.empty()) msg += " (in " + origin + ")";
  throw Error(msg);
}

void CheckRange(const std::string& key, double v, const Range& r,
                const std::string& text, const std::string& origin) {
  if (!r.Contains(v)) {
    const std::string allowed = r.Describe();
    std::string msg =
        "config key '" + key + "' = " + text +
        (std::isfinite(v) ? " is out of range: must be " + allowed
         : allowed == "any finite number"
             ? " is not finite: must be any finite number"
             : " is not finite: must be a finite number " + allowed);
    if (!origin.empty()) msg += " (in " + origin + ")";
    throw Error(msg);
  }
}

std::optional<int64_t> AsInt(const toml::node& n) {
  if (auto v = n.value_exact<int64_t>()) return *v;
  return std::nullopt;
}
std::optional<double> AsDouble(const toml::node& n) {
  if (n.is_integer()) return static_cast<double>(*n.value_exact<int64_t>());
  if (n.is_floating_point()) return *n.value_exact<double>();
  return std::nullopt;
}

void SetEntry(const std::string& key, Kind kind, void* field, const Range& range,
              const std::vector<std::string>& allowed, size_t min_size,
              size_t max_size, const toml::node& node, const std::string& origin) {
  auto where = [&] { return origin.empty() ? std::string() : " (in " + origin + ")"; };
  switch (kind) {
    case Kind::kBool: {
      auto v = node.value_exact<bool>();
      if (!v) TypeError(key, kind, node, origin);
      *static_cast<bool*>(field) = *v;
      return;
    }
    case Kind::kInt64:
    case Kind::kInt: {
      auto v = AsInt(node);
      if (!v) TypeError(key, kind, node, origin);
      CheckRange(key, static_cast<double>(*v), range, FormatInt(*v), origin);
      if (kind == Kind::kInt) *static_cast<int*>(field) = static_cast<int>(*v);
      else *static_cast<int64_t*>(field) = *v;
      return;
    }
    case Kind::kDouble: {
      auto v = AsDouble(node);
      if (!v) TypeError(key, kind, node, origin);
      CheckRange(key, *v, range, FormatDouble(*v), origin);
      *static_cast<double*>(field) = *v;
      return;
    }
    case Kind::kString: {
      auto v = node.value_exact<std::string>();
      if (!v) TypeError(key, kind, node, origin);
      if (!allowed.empty() &&
          std::find(allowed.begin(), allowed.end(), *v) == allowed.end()) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + Quote(a);
        throw Error("config key '" + key + "' = " + Quote(*v) +
                    " is not allowed: must be one of " + list + where());
      }
      *static_cast<std::string*>(field) = *v;
      return;
    }
    case Kind::kIntList:
    case Kind::kDoubleList: {
      const toml::array* arr = node.as_array();
      if (!arr) TypeError(key, kind, node, origin);
      if (arr->size() < min_size || arr->size() > max_size) {
        std::string allowed_size =
            min_size == max_size ? "exactly " + std::to_string(min_size)
            : max_size == SIZE_MAX ? "at least " + std::to_string(min_size)
            : "between " + std::to_string(min_size) + " and " + std::to_string(max_size);
        throw Error("config key '" + key + "' has " + std::to_string(arr->size()) +
                    " elements: must have " + allowed_size + where());
      }
      std::vector<int64_t> ints;
      std::vector<double> dbls;
      for (size_t i = 0; i < arr->size(); ++i) {
        const toml::node& el = *arr->get(i);
        std::string ekey = key + "[" + std::to_string(i) + "]";
        if (kind == Kind::kIntList) {
          auto v = AsInt(el);
          if (!v) TypeError(ekey, Kind::kInt64, el, origin);
          CheckRange(ekey, static_cast<double>(*v), range, FormatInt(*v), origin);
          ints.push_back(*v);
        } else {
          auto v = AsDouble(el);
          if (!v) TypeError(ekey, Kind::kDouble, el, origin);
          CheckRange(ekey, *v, range, FormatDouble(*v), origin);
          dbls.push_back(*v);
        }
      }
      if (kind == Kind::kIntList) *static_cast<std::vector<int64_t>*>(field) = ints;
      else *static_cast<std::vector<double>*>(field) = dbls;
      return;
    }
  }
}

void Flatten(const toml::table& table, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (const auto& [k, v] : table) {
    std::string key = prefix.empty() ? std::string(k.str())
                                     : prefix + "." + std::string(k.str());
    if (const toml::table* t = v.as_table()) {
      Flatten(*t, key, out);
    } else {
      out.emplace_back(key, &v);
    }
  }
}

}  // namespace

void Schema::SetFromText(const std::string& key, const std::string& text) {
  Entry& e = Find(key, "--set");
  toml::table doc;
  bool parsed = false;
  try {
    doc = toml::parse("v = " + text);
    parsed = doc.contains("v");
  } catch (const toml::parse_error&) {
  }
  if (!parsed) {
    if (e.kind == Kind::kString) {
      toml::value<std::string> raw(text);
      SetEntry(e.key, e.kind, e.field, e.range, e.allowed, e.min_size,
               e.max_size, raw, "--set");
      return;
    }
    throw Error("config key '" + key + "' must be " + KindName(e.kind) +
                ", got '" + text + "' (--set)");
  }
  SetEntry(e.key, e.kind, e.field, e.range, e.allowed, e.min_size, e.max_size,
           *doc.get("v"), "--set");
}

void Schema::SetAssignment(const std::string& assignment) {
  size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw Error("--set expects key=value, got '" + assignment + "'");
  }
  auto trim = [](std::string s) {
    size_t b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  };
  SetFromText(trim(assignment.substr(0, eq)), trim(assignment.substr(eq + 1)));
}

void Schema::ApplyToml(const std::string& toml_text, const std::string& origin) {
  toml::table doc;
  try {
    doc = toml::parse(toml_text, origin);
  } catch (const toml::parse_error& err) {
    std::ostringstream msg;
    msg << origin << ":" << err.source().begin.line << ":"
        << err.source().begin.column << ": invalid TOML: " << err.description();
    throw Error(msg.str());
  }
  std::vector<std::pair<std::string, const toml::node*>> leaves;
  Flatten(doc, "", leaves);
  for (const auto& [key, node] : leaves) {
    Entry& e = Find(key, origin);
    SetEntry(e.key, e.kind, e.field, e.range, e.allowed, e.min_size, e.max_size,
             *node, origin);
  }
}

void Schema::ApplyTomlFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw Error("config file '" + path.string() + "' does not exist");
  }
  ApplyToml(ReadFile(path), path.string());
}

void Schema::Validate() const {
  for (const auto& check : checks_) check();
}

std::string Schema::ValueText(const std::string& key) const {
  const Entry* e = FindOrNull(key);
  QPOLE_CHECK(e != nullptr);
  switch (e->kind) {
    case Kind::kBool: return *static_cast<bool*>(e->field) ? "true" : "false";
    case Kind::kInt64: return FormatInt(*static_cast<int64_t*>(e->field));
    case Kind::kInt: return FormatInt(*static_cast<int*>(e->field));
    case Kind::kDouble: return FormatDouble(*static_cast<double*>(e->field));
    case Kind::kString: return Quote(*static_cast<std::string*>(e->field));
    case Kind::kIntList:
      return FormatList(*static_cast<std::vector<int64_t>*>(e->field), FormatInt);
    case Kind::kDoubleList:
      return FormatList(*static_cast<std::vector<double>*>(e->field), FormatDouble);
  }
  return "";
}

std::string Schema::ToToml() const {
  std::string out;
  std::vector<std::string> sections;
  for (const Entry& e : entries_) {
    std::string sec = e.key.substr(0, e.key.rfind('.') == std::string::npos
                                          ? 0 : e.key.rfind('.'));
    if (std::find(sections.begin(), sections.end(), sec) == sections.end()) {
      sections.push_back(sec);
    }
  }
  for (const std::string& sec : sections) {
    if (!sec.empty()) out += (out.empty() ? "" : "\n") + std::string("[") + sec + "]\n";
    for (const Entry& e : entries_) {
      size_t dot = e.key.rfind('.');
      std::string esec = dot == std::string::npos ? "" : e.key.substr(0, dot);
      if (esec != sec) continue;
      out += e.key.substr(dot == std::string::npos ? 0 : dot + 1) + " = " +
             ValueText(e.key) + "\n";
    }
  }
  return out;
}

std::string Schema::HelpText() const {
  std::string out;
  for (const Entry& e : entries_) {
    out += "  " + e.key + " (" + std::string(KindName(e.kind)).substr(KindName(e.kind)[1] == 'n' ? 3 : 2) + ", default " + e.default_text;
    switch (e.kind) {
      case Kind::kInt:
      case Kind::kInt64:
      case Kind::kDouble:
        out += ", " + e.range.Describe();
        break;
      case Kind::kIntList:
      case Kind::kDoubleList:
        out += ", each " + e.range.Describe();
        break;
      case Kind::kString:
        if (!e.allowed.empty()) {
          out += ", one of";
          for (const auto& a : e.allowed) out += " " + a;
        }
        break;
      default:
        break;
    }
    if (e.resume_safe) out += ", may change on --resume";
    out += ")\n      " + e.doc + "\n";
  }
  return out;
}

std::string FormatDouble(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, end);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string NearestKey(const std::string& key,
                       const std::vector<std::string>& candidates) {
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
      cur[0] = i;
      for (size_t j = 1; j <= b.size(); ++j) {
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1,
                           prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      }
      std::swap(prev, cur);
    }
    return prev[b.size()];
  };
  auto leaf = [](const std::string& k) {
    size_t dot = k.rfind('.');
    return dot == std::string::npos ? k : k.substr(dot + 1);
  };
  std::string best;
  size_t best_d = SIZE_MAX;
  for (const auto& c : candidates) {
    // A key in the wrong section, or with a typo: compare whole keys and
    // leaf names, take the better.
    size_t d = std::min(distance(key, c), distance(leaf(key), leaf(c)) + 1);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  size_t limit = std::max<size_t>(2, leaf(key).size() / 3 + 1);
  return best_d <= limit ? best : "";
}

}  // namespace qpole
