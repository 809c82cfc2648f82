#include "verdicts/verdict_simulation.h"

#include <cmath>
#include <thread>
#include <utility>

#include "core/error.h"
#include "core/portable_math.h"
#include "core/random.h"
#include "verdicts/sequential.h"

namespace qpole {

std::string FailureShapeName(FailureShape shape) {
  switch (shape) {
    case FailureShape::kSquared: return "squared";
    case FailureShape::kLow: return "low";
    case FailureShape::kExponential: return "exponential";
  }
  return "";
}

std::optional<FailureShape> ParseFailureShape(const std::string& name) {
  for (FailureShape s : {FailureShape::kSquared, FailureShape::kLow, FailureShape::kExponential}) {
    if (FailureShapeName(s) == name) return s;
  }
  return std::nullopt;
}

namespace {

// The first two moments of a failure.
double FailureMean(FailureShape s) {
  switch (s) {
    case FailureShape::kSquared: return 500.0 / 3.0;     // 500 E[U^2]
    case FailureShape::kLow: return 20.0;                // 10 + 20 E[U]
    case FailureShape::kExponential: return 1.0;
  }
  return 0.0;
}
double FailureSecondMoment(FailureShape s) {
  switch (s) {
    case FailureShape::kSquared: return 500.0 * 500.0 / 5.0;  // 500^2 E[U^4]
    case FailureShape::kLow: return 400.0 + 400.0 / 12.0;     // 20^2 + var(20 U)
    case FailureShape::kExponential: return 2.0;
  }
  return 0.0;
}

double Failure(FailureShape s, double u) {
  switch (s) {
    case FailureShape::kSquared: return 500.0 * u * u;
    case FailureShape::kLow: return 10.0 + 20.0 * u;
    case FailureShape::kExponential: return -Log(1.0 - u);
  }
  return 0.0;
}

}  // namespace

double PointShape::Mean() const {
  return scale * (solved * 500.0 + (1.0 - solved) * FailureMean(failures));
}

double PointShape::StdDev() const {
  const double second =
      scale * scale * (solved * 500.0 * 500.0 + (1.0 - solved) * FailureSecondMoment(failures));
  const double mean = Mean();
  return std::sqrt(std::max(0.0, second - mean * mean));
}

double SimulationResult::Rate(size_t count) const {
  return studies ? static_cast<double>(count) / static_cast<double>(studies) : 0.0;
}

double SimulationResult::StandardError(size_t count) const {
  const double p = Rate(count);
  return studies ? std::sqrt(p * (1 - p) / static_cast<double>(studies)) : 0.0;
}

std::vector<SimulationCase> StandardSimulationCases(double solved, FailureShape failures) {
  const auto at = [&](double q, double scale = 1.0) { return PointShape{q, failures, scale}; };
  std::vector<SimulationCase> cases;
  const auto make = [](std::string name, ClaimKind kind, std::vector<PointShape> points,
                       std::string wrong) {
    SimulationCase c;
    c.name = std::move(name);
    c.kind = kind;
    c.points = std::move(points);
    c.wrong = std::move(wrong);
    return c;
  };
  struct Effect {
    double a;
    const char* label;
    const char* wrong;
  };
  const Effect effects[] = {{0.5, "0.5 (no effect)", "holds"},
                            {0.56, "0.56 (the margin; small effect)", "no meaningful difference"},
                            {0.6, "0.6", ""},
                            {0.64, "0.64 (medium effect)", ""},
                            {0.71, "0.71 (large effect)", ""}};
  for (ClaimKind kind : {ClaimKind::kBetter, ClaimKind::kBest}) {
    const size_t points = kind == ClaimKind::kBetter ? 2 : 5;
    const std::string k = kind == ClaimKind::kBetter ? "better" : "best of 5";
    for (const Effect& e : effects) {
      const double named = solved + 2.0 * (e.a - 0.5);
      if (named > 1.0 + 1e-12) continue;
      SimulationCase c = make(k + ", A = " + e.label, kind, {at(std::min(1.0, named))}, e.wrong);
      for (size_t p = 1; p < points; ++p) c.points.push_back(at(solved));
      cases.push_back(c);
    }
  }
  // Best's least favourable null: tied with one point, far above the rest
  // (the same shape at a tenth of its scale).
  SimulationCase tied = make("best of 5, tied with one other, far above three",
                             ClaimKind::kBest, {at(solved), at(solved)}, "holds");
  for (int p = 0; p < 3; ++p) tied.points.push_back(at(solved, 0.1));
  cases.push_back(tied);
  SimulationCase worst_null =
      make("worst of 5, A = 0.5 (no effect)", ClaimKind::kWorst, {}, "holds");
  for (int p = 0; p < 5; ++p) worst_null.points.push_back(at(solved));
  cases.push_back(worst_null);
  if (solved - 0.12 >= 0) {
    SimulationCase worst_margin = make("worst of 5, A = 0.44 (the margin)", ClaimKind::kWorst,
                                       {at(solved - 0.12)}, "no meaningful difference");
    for (int p = 0; p < 4; ++p) worst_margin.points.push_back(at(solved));
    cases.push_back(worst_margin);
  }
  const PointShape one = at(solved);
  SimulationCase above_null =
      make("above, threshold = the true mean", ClaimKind::kAbove, {one}, "holds, does not hold");
  above_null.threshold = one.Mean();
  cases.push_back(above_null);
  SimulationCase above_margin = make("above, threshold = mean - 0.2 sd (the margin)",
                                     ClaimKind::kAbove, {one}, "no meaningful difference");
  above_margin.threshold = one.Mean() - 0.2 * one.StdDev();
  cases.push_back(above_margin);
  SimulationCase ratio_null = make("ratio in [0.75, 1.5], true ratio 0.75", ClaimKind::kRatio,
                                   {at(solved, 0.75), one}, "holds");
  ratio_null.ratio_low = 0.75;
  ratio_null.ratio_high = 1.5;
  cases.push_back(ratio_null);
  SimulationCase ratio_margin = make("ratio in [1.5, 2.5], true ratio 1.1 (the margin)",
                                     ClaimKind::kRatio, {at(solved, 1.1), one},
                                     "no meaningful difference");
  ratio_margin.ratio_low = 1.5;
  ratio_margin.ratio_high = 2.5;
  cases.push_back(ratio_margin);
  return cases;
}

std::vector<SimulationCase> RateSimulationCases(FailureShape failures) {
  std::vector<SimulationCase> cases;
  const auto one = [&](std::string name, double truth, double threshold, std::string wrong) {
    SimulationCase c;
    c.name = std::move(name);
    c.kind = ClaimKind::kRate;
    c.points = {PointShape{truth, failures}};
    c.threshold = threshold;
    c.wrong = std::move(wrong);
    cases.push_back(c);
  };
  const auto two = [&](std::string name, double x, double y, std::string wrong) {
    SimulationCase c;
    c.name = std::move(name);
    c.kind = ClaimKind::kRate;
    c.points = {PointShape{x, failures}, PointShape{y, failures}};
    c.wrong = std::move(wrong);
    cases.push_back(c);
  };
  one("rate > 0.5, true rate 0.5 (at the threshold)", 0.5, 0.5, "holds, does not hold");
  one("rate > 0.9, true rate 0.9 (at the threshold)", 0.9, 0.9, "holds, does not hold");
  one("rate > 0.8, true rate 0.9 (threshold + margin)", 0.9, 0.8, "no meaningful difference");
  one("rate > 0.9, true rate 1.0 (every run at 500)", 1.0, 0.9, "");
  two("rates 0.5 vs 0.5 (no effect)", 0.5, 0.5, "holds, does not hold");
  two("rates 0.9 vs 0.9 (no effect)", 0.9, 0.9, "holds, does not hold");
  two("rates 1.0 vs 1.0 (every run at 500)", 1.0, 1.0, "holds, does not hold");
  two("rates 0.6 vs 0.5 (the margin)", 0.6, 0.5, "no meaningful difference");
  two("rates 1.0 vs 0.9 (the margin, ties at 500)", 1.0, 0.9, "no meaningful difference");
  two("rates 1.0 vs 0.6", 1.0, 0.6, "");
  return cases;
}

namespace {

// One simulated study: its verdict and the seeds it took.
struct Outcome {
  Verdict verdict = Verdict::kInconclusive;
  size_t seeds = 0;
};

Finding JudgeCase(const SimulationCase& sim, const std::vector<PointSample>& samples,
                  const JudgeOptions& o) {
  switch (sim.kind) {
    case ClaimKind::kBetter: return JudgeBetter(samples[0], samples[1], true, o);
    case ClaimKind::kBest: return JudgeBest(samples, 0, true, o);
    case ClaimKind::kWorst: return JudgeWorst(samples, 0, true, o);
    case ClaimKind::kRatio:
      return JudgeRatio(samples[0], samples[1], sim.ratio_low, sim.ratio_high, o);
    case ClaimKind::kAbove: return JudgeAbove({samples[0]}, sim.threshold, o);
    case ClaimKind::kRate:
      return samples.size() == 1
                 ? JudgeRateThreshold(samples[0], sim.at, sim.threshold, true, o)
                 : JudgeRateDifference(samples[0], samples[1], sim.at, true, o);
  }
  return {};
}

Outcome SimulateOne(const SimulationCase& sim, const SimulationOptions& options,
                    const LookPlan& plan, size_t study) {
  const uint64_t path[] = {static_cast<uint64_t>(study)};
  const uint64_t seed = DeriveSeed(options.seed, path);
  std::vector<std::vector<double>> values(sim.points.size());
  for (size_t p = 0; p < sim.points.size(); ++p) {
    const PointShape& shape = sim.points[p];
    Pcg64 rng = MakeStream(seed, Stream::kAgent, p);
    for (size_t i = 0; i < options.max_seeds; ++i) {
      const bool tie = rng.NextDouble() < shape.solved;
      const double u = rng.NextDouble();
      values[p].push_back(shape.scale * (tie ? 500.0 : Failure(shape.failures, u)));
    }
  }
  auto judge_at = [&](size_t k) {
    const size_t n = plan.seeds[k];
    std::vector<PointSample> samples;
    for (size_t p = 0; p < sim.points.size(); ++p) {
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
    return JudgeCase(sim, samples, o);
  };
  const Finding f = plan.seeds.size() == 1
                        ? judge_at(0)
                        : JudgeSequential(plan, plan.seeds.size(), judge_at);
  return {f.verdict, f.seeds};
}

}  // namespace

SimulationResult SimulateVerdicts(const SimulationCase& sim, const SimulationOptions& options) {
  const bool one_point = sim.kind == ClaimKind::kAbove || sim.kind == ClaimKind::kRate;
  QPOLE_CHECK_GE(sim.points.size(), one_point ? size_t{1} : size_t{2});
  for (const PointShape& p : sim.points) QPOLE_CHECK(p.solved >= 0 && p.solved <= 1);
  QPOLE_CHECK_GE(options.studies, size_t{1});
  QPOLE_CHECK(options.first_seeds >= 1 && options.first_seeds <= options.max_seeds);
  const LookPlan plan = options.first_seeds == options.max_seeds
                            ? FixedSeedPlan(options.first_seeds)
                            : DoublingLookPlan(options.first_seeds, options.max_seeds);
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
