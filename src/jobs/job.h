// The orchestration layer: one request and one function per job that `qpole`
// (src/cli/) and Python's qpole (python/src/) run. A front-end parses its
// arguments into a request, calls the job and prints or returns the outcome;
// every default, every check of the request and the order of the steps are
// here, once. A job checks its whole request before it writes anything.
//
// This header holds what the jobs share: how each front-end spells an option
// in a message (the same check names `--max-seeds` on the command line and
// `max_seeds` in Python), and the error for runs stopped by a numerical
// fault.
#ifndef QPOLE_JOBS_JOB_H_
#define QPOLE_JOBS_JOB_H_

#include <string>
#include <vector>

namespace qpole {

// Who asked for a job: messages name the options in its own words.
enum class FrontEnd { kCli, kPython };

// An option as `front_end` spells it, from its Python name: "--max-seeds" on
// the command line, "max_seeds" in Python.
std::string OptionName(FrontEnd front_end, const std::string& python_name);
// A flag as `front_end` spells it: "--decide" or "decide=True".
std::string FlagName(FrontEnd front_end, const std::string& python_name);

// Throws NumericalError listing `failed` ("<run>: <message>" each) when it is
// not empty; `report_written` adds that the report covers the other runs.
// Front-ends call it after printing the outcome, so that a study with a few
// faulted runs still shows what it finished.
void ThrowIfRunsFailed(const std::vector<std::string>& failed, bool report_written = false);

}  // namespace qpole

#endif  // QPOLE_JOBS_JOB_H_
