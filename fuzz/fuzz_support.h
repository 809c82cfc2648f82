// Shared by the fuzz targets: a scratch directory per process, and the rule
// every target checks. A loader given any bytes must either succeed or throw
// qpole::Error (which the CLI reports with exit status 2); any other
// exception, a crash or a sanitizer report is a finding.
#ifndef QPOLE_FUZZ_FUZZ_SUPPORT_H_
#define QPOLE_FUZZ_FUZZ_SUPPORT_H_

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/error.h"

namespace qpole::fuzz {

// A directory of this process, removed at exit.
inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::filesystem::path d = std::filesystem::path(tmp && *tmp ? tmp : "/tmp") /
                              ("qpole-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(ScratchDir(), ec);
    });
    return d;
  }();
  return dir;
}

// Writes `contents` to ScratchDir()/name (plainly: the loaders under test
// read it) and returns the path.
inline std::filesystem::path WriteScratch(const std::string& name, std::string_view contents) {
  const std::filesystem::path p = ScratchDir() / name;
  std::FILE* f = std::fopen(p.c_str(), "wb");
  if (!f) std::abort();
  if (!contents.empty() && std::fwrite(contents.data(), 1, contents.size(), f) != contents.size()) {
    std::abort();
  }
  std::fclose(f);
  return p;
}

// Splits the input at the first line "--": the part before, and each line
// after it (e.g. a file, then --set overrides).
inline std::pair<std::string, std::vector<std::string>> SplitAtSeparator(std::string_view in) {
  std::string head(in), rest;
  const size_t at = in.find("\n--\n");
  if (at != std::string_view::npos) {
    head = std::string(in.substr(0, at + 1));
    rest = std::string(in.substr(at + 4));
  }
  std::vector<std::string> lines;
  size_t s = 0;
  while (s < rest.size()) {
    size_t e = rest.find('\n', s);
    if (e == std::string::npos) e = rest.size();
    lines.push_back(rest.substr(s, e - s));
    s = e + 1;
  }
  return {head, lines};
}

// Runs `f`; returns true when it finished, false when it threw qpole::Error
// whose message contains `where` (the file the loader read: its TOML
// messages say FILE:LINE, see config/toml_doc.h). Any other exception, or a
// message that does not name `where`, aborts with the message (a finding).
template <typename F>
bool AcceptsOrRejectsNaming(const std::string& where, F&& f) {
  try {
    f();
    return true;
  } catch (const Error& e) {
    if (std::string_view(e.what()).find(where) == std::string_view::npos) {
      std::fprintf(stderr, "fuzz: the message does not name '%s': %s\n", where.c_str(), e.what());
      std::abort();
    }
    return false;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: exception other than qpole::Error: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz: non-standard exception\n");
    std::abort();
  }
}

// As AcceptsOrRejectsNaming, without a required name.
template <typename F>
bool AcceptsOrRejects(F&& f) {
  return AcceptsOrRejectsNaming(std::string(), std::forward<F>(f));
}

// Aborts with `what` unless `ok` (a property the target checks).
inline void Require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz: property failed: %s\n", what);
    std::abort();
  }
}

}  // namespace qpole::fuzz

#endif  // QPOLE_FUZZ_FUZZ_SUPPORT_H_
