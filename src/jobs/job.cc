#include "jobs/job.h"

#include "core/error.h"

namespace qpole {

std::string OptionName(FrontEnd front_end, const std::string& python_name) {
  if (front_end == FrontEnd::kPython) return python_name;
  std::string cli = "--" + python_name;
  for (char& c : cli) {
    if (c == '_') c = '-';
  }
  return cli;
}

std::string FlagName(FrontEnd front_end, const std::string& python_name) {
  return front_end == FrontEnd::kPython ? python_name + "=True"
                                        : OptionName(front_end, python_name);
}

void ThrowIfRunsFailed(const std::vector<std::string>& failed, bool report_written) {
  if (failed.empty()) return;
  std::string list;
  for (const std::string& f : failed) list += "\n  " + f;
  throw NumericalError(std::to_string(failed.size()) +
                       " run(s) stopped on a numerical fault (their directories are left "
                       "unfinished" +
                       (report_written ? "; the report covers the others" : "") + "):" + list);
}

}  // namespace qpole
