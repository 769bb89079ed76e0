// SPDX-License-Identifier: Apache-2.0
// A Google Benchmark reporter that prints, after the usual table, the speed ratios between each
// benchmark and its baseline in the same run.  Benchmarks declare pairs with add_ratio().
#ifndef POLYVOL_BENCH_RATIO_H
#define POLYVOL_BENCH_RATIO_H

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace polyvol_bench {

struct RatioSpec {
  std::string subject, baseline, meaning;
};

inline std::vector<RatioSpec>& ratios() {
  static std::vector<RatioSpec> r;
  return r;
}

// ratio = time(baseline) / time(subject): > 1 means the subject is faster.
inline void add_ratio(std::string subject, std::string baseline, std::string meaning) {
  ratios().push_back({std::move(subject), std::move(baseline), std::move(meaning)});
}

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Iteration || r.aggregate_name == "mean") {
        const std::string name = r.run_type == Run::RT_Iteration ? r.benchmark_name() : r.run_name.str();
        // Seconds per iteration, independent of each benchmark's display unit.
        per_item_[name] = r.real_accumulated_time / double(r.iterations > 0 ? r.iterations : 1);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\nratios (baseline time / subject time, same run):\n");
    for (const RatioSpec& s : ratios()) {
      auto a = per_item_.find(s.subject), b = per_item_.find(s.baseline);
      if (a == per_item_.end() || b == per_item_.end()) continue;
      std::printf("  %-58s %8.2f   %s\n", (s.baseline + " / " + s.subject).c_str(), b->second / a->second,
                  s.meaning.c_str());
    }
  }

 private:
  std::map<std::string, double> per_item_;
};

inline int run(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}

}  // namespace polyvol_bench

#endif
