// The verdict rules' error rates by simulation (verdicts/verdict_simulation.h):
// for each standard case, the rates of each verdict over --studies simulated
// studies with seeds chosen by the data, and the mean seeds per point used.
// Prints a Markdown table (docs/statistics.md's). Not a test: the test suite
// runs the same code at a small size (verdict_simulation_test.cc).
//
//   build/bench/verdict_sim [--studies 1000] [--first 10] [--max-seeds 320]
//                           [--resamples 10000] [--threads 2] [--seed 1]
//                           [--solved 0.3] [--failures squared|low|exponential]
//                           [--only TEXT] [--cases standard|rate]
//
// --solved is the reference point's fraction of runs at 500 (the tie mass),
// --failures the shape of the other runs (verdicts/verdict_simulation.h);
// --first N --max-seeds N judges once at N seeds, at 0.05 (a fixed-seed
// report). --only runs the cases whose name contains TEXT ("best",
// "A = 0.64"); each case's studies have the same seeds whatever else runs.
// --cases rate runs the rate claims' cases instead (RateSimulationCases:
// their true rates are their own, so --solved does not apply to them).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "verdicts/verdict_simulation.h"

int main(int argc, char** argv) {
  qpole::SimulationOptions o;
  o.threads = 2;
  std::string only;
  std::string cases = "standard";
  double solved = 0.3;
  qpole::FailureShape failures = qpole::FailureShape::kSquared;
  if (argc % 2 == 0) {
    std::fprintf(stderr, "verdict_sim: '%s' needs a value; usage: verdict_sim [--studies N] "
                 "[--first N] [--max-seeds N] [--resamples N] [--threads N] [--seed N] "
                 "[--solved Q] [--failures SHAPE] [--only TEXT] [--cases standard|rate]\n",
                 argv[argc - 1]);
    return 2;
  }
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--only") {
      only = argv[i + 1];
      continue;
    }
    if (flag == "--cases") {
      cases = argv[i + 1];
      if (cases != "standard" && cases != "rate") {
        std::fprintf(stderr, "verdict_sim: --cases %s: allowed: standard, rate\n", argv[i + 1]);
        return 2;
      }
      continue;
    }
    if (flag == "--solved") {
      char* end = nullptr;
      solved = std::strtod(argv[i + 1], &end);
      if (*end != '\0' || !(solved >= 0 && solved <= 1)) {
        std::fprintf(stderr, "verdict_sim: --solved %s: allowed: a number in [0, 1]\n",
                     argv[i + 1]);
        return 2;
      }
      continue;
    }
    if (flag == "--failures") {
      const auto shape = qpole::ParseFailureShape(argv[i + 1]);
      if (!shape) {
        std::fprintf(stderr, "verdict_sim: --failures %s: allowed: squared, low, exponential\n",
                     argv[i + 1]);
        return 2;
      }
      failures = *shape;
      continue;
    }
    const long long v = std::atoll(argv[i + 1]);
    if (v <= 0) {
      std::fprintf(stderr, "verdict_sim: %s %s: allowed: a positive integer\n", argv[i],
                   argv[i + 1]);
      return 2;
    }
    if (flag == "--studies") {
      o.studies = static_cast<size_t>(v);
    } else if (flag == "--first") {
      o.first_seeds = static_cast<size_t>(v);
    } else if (flag == "--max-seeds") {
      o.max_seeds = static_cast<size_t>(v);
    } else if (flag == "--resamples") {
      o.resamples = static_cast<int>(v);
    } else if (flag == "--threads") {
      o.threads = static_cast<int>(v);
    } else if (flag == "--seed") {
      o.seed = static_cast<uint64_t>(v);
    } else {
      std::fprintf(stderr, "verdict_sim: unknown option '%s'; allowed: --studies, --first, "
                   "--max-seeds, --resamples, --threads, --seed, --solved, --failures, --only, "
                   "--cases\n", argv[i]);
      return 2;
    }
  }
  if (o.first_seeds > o.max_seeds) {
    std::fprintf(stderr, "verdict_sim: --first %zu is above --max-seeds %zu\n", o.first_seeds,
                 o.max_seeds);
    return 2;
  }
  if (o.first_seeds == o.max_seeds) {
    std::printf("%zu simulated studies per case; one look at %zu seeds per point, at 0.05",
                o.studies, o.first_seeds);
  } else {
    std::printf("%zu simulated studies per case; looks at %zu, doubling, up to %zu seeds per "
                "point", o.studies, o.first_seeds, o.max_seeds);
  }
  if (cases == "rate") {
    std::printf("; rate claims (counts, no bootstrap): a run reaches at 500; failures %s\n\n",
                qpole::FailureShapeName(failures).c_str());
  } else {
    std::printf("; %d bootstrap resamples; reference point: %g of runs at 500, failures %s\n\n",
                o.resamples, solved, qpole::FailureShapeName(failures).c_str());
  }
  std::printf("| case | wrong verdict | holds | does not hold | no meaningful difference | "
              "inconclusive | mean seeds per point |\n|---|---|---|---|---|---|---|\n");
  const std::vector<qpole::SimulationCase> all =
      cases == "rate" ? qpole::RateSimulationCases(failures)
                      : qpole::StandardSimulationCases(solved, failures);
  for (const qpole::SimulationCase& c : all) {
    if (c.name.find(only) == std::string::npos) continue;
    const auto start = std::chrono::steady_clock::now();
    const qpole::SimulationResult r = qpole::SimulateVerdicts(c, o);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    auto cell = [&](size_t count) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.3f +- %.3f", r.Rate(count), r.StandardError(count));
      return std::string(buf);
    };
    std::printf("| %s | %s | %s | %s | %s | %s | %.1f |\n", c.name.c_str(),
                c.wrong.empty() ? "(power)" : c.wrong.c_str(), cell(r.holds).c_str(),
                cell(r.does_not_hold).c_str(), cell(r.no_difference).c_str(),
                cell(r.inconclusive).c_str(), r.mean_seeds);
    std::fprintf(stderr, "verdict_sim: %s: %.1f s\n", c.name.c_str(), seconds);
    std::fflush(stdout);
  }
  return 0;
}
