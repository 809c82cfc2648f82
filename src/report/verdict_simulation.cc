#include "report/verdict_simulation.h"

#include <cmath>
#include <thread>

#include "core/error.h"
#include "core/random.h"

namespace qpole {

double SimulationResult::Rate(size_t count) const {
  return studies ? static_cast<double>(count) / static_cast<double>(studies) : 0.0;
}

double SimulationResult::StandardError(size_t count) const {
  const double p = Rate(count);
  return studies ? std::sqrt(p * (1 - p) / static_cast<double>(studies)) : 0.0;
}

std::vector<SimulationCase> StandardSimulationCases() {
  std::vector<SimulationCase> cases;
  for (ClaimKind kind : {ClaimKind::kBetter, ClaimKind::kBest}) {
    const size_t points = kind == ClaimKind::kBetter ? 2 : 5;
    const std::string k = kind == ClaimKind::kBetter ? "better" : "best of 5";
    cases.push_back({k + ", A = 0.5 (no effect)", kind, points, 0.5});
    cases.push_back({k + ", A = 0.56 (the margin; small effect)", kind, points, 0.56});
    cases.push_back({k + ", A = 0.64 (medium effect)", kind, points, 0.64});
    cases.push_back({k + ", A = 0.71 (large effect)", kind, points, 0.71});
  }
  return cases;
}

namespace {

// One simulated study: its verdict and the seeds it took.
struct Outcome {
  Verdict verdict = Verdict::kInconclusive;
  size_t seeds = 0;
};

Outcome SimulateOne(const SimulationCase& sim, const SimulationOptions& options,
                    const LookPlan& plan, size_t study) {
  const uint64_t path[] = {static_cast<uint64_t>(study)};
  const uint64_t seed = DeriveSeed(options.seed, path);
  // Point 0 is the named point; the others share the reference shape.
  std::vector<std::vector<double>> values(sim.points);
  for (size_t p = 0; p < sim.points; ++p) {
    const double solved = p == 0 ? kBaseSolved + 2.0 * (sim.effect - 0.5) : kBaseSolved;
    Pcg64 rng = MakeStream(seed, Stream::kAgent, p);
    for (size_t i = 0; i < options.max_seeds; ++i) {
      const bool tie = rng.NextDouble() < solved;
      const double u = rng.NextDouble();
      values[p].push_back(tie ? 500.0 : 500.0 * u * u);
    }
  }
  const Finding f = JudgeSequential(plan, plan.seeds.size(), [&](size_t k) {
    const size_t n = plan.seeds[k];
    std::vector<PointSample> samples;
    for (size_t p = 0; p < sim.points; ++p) {
      PointSample s{"p" + std::to_string(p),
                    std::vector<double>(values[p].begin(), values[p].begin() + n)};
      // The mean's interval is only shown, never judged: a placeholder
      // spares its bootstrap.
      const double mean = Mean(s.values);
      s.mean = Estimate{mean, mean, mean};
      samples.push_back(std::move(s));
    }
    JudgeOptions o;
    o.alpha = plan.levels[k];
    o.margin = options.margin;
    o.bootstrap.resamples = options.resamples;
    o.bootstrap.seed = seed;
    o.bootstrap.stream_index = static_cast<uint64_t>(k) << 10;
    return sim.kind == ClaimKind::kBetter ? JudgeBetter(samples[0], samples[1], true, o)
                                          : JudgeBest(samples, 0, true, o);
  });
  return {f.verdict, f.seeds};
}

}  // namespace

SimulationResult SimulateVerdicts(const SimulationCase& sim, const SimulationOptions& options) {
  QPOLE_CHECK(sim.effect >= 0.5 - kBaseSolved / 2 && sim.effect <= 0.5 + (1 - kBaseSolved) / 2);
  QPOLE_CHECK_GE(sim.points, size_t{2});
  QPOLE_CHECK_GE(options.studies, size_t{1});
  const LookPlan plan = DoublingLookPlan(options.first_seeds, options.max_seeds);
  std::vector<Outcome> outcomes(options.studies);
  const size_t threads = static_cast<size_t>(std::max(1, options.threads));
  std::vector<std::thread> pool;
  for (size_t t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      for (size_t i = t; i < options.studies; i += threads) {
        outcomes[i] = SimulateOne(sim, options, plan, i);
      }
    });
  }
  for (std::thread& th : pool) th.join();
  SimulationResult r;
  r.sim = sim;
  r.studies = options.studies;
  double seeds = 0;
  for (const Outcome& o : outcomes) {
    switch (o.verdict) {
      case Verdict::kHolds: ++r.holds; break;
      case Verdict::kDoesNotHold: ++r.does_not_hold; break;
      case Verdict::kNoDifference: ++r.no_difference; break;
      default: ++r.inconclusive; break;
    }
    seeds += static_cast<double>(o.seeds);
  }
  r.mean_seeds = seeds / static_cast<double>(options.studies);
  return r;
}

}  // namespace qpole
