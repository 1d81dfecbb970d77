// Command-line driver for the ORIGINAL HillVallEA (github.com/SCMaree/HillVallEA, GPL-3),
// used only by runners/benchmarks/hillvallea.py to time it beside the port. This file is
// rlns's own code and contains none of the original's: it calls the original's public
// API (hillvallea_t, its CEC2013 wrapper and how_many_goptima) and is compiled OUTSIDE
// rlns against a separate checkout of the original (docs/algorithms/hillvallea.md):
//
//   g++ -O3 -std=c++11 -I CHECKOUT -o hillvallea_driver hillvallea_original_driver.cpp \
//       CHECKOUT/HillVallEA/*.o CHECKOUT/CEC2013_niching_benchmark/*.o
//
// Usage: hillvallea_driver PROBLEM RUNS FIRST_SEED [full]   (run from CHECKOUT: the CEC2013
// code reads CEC2013_niching_benchmark/data/ relative to the working directory). The
// original stops restarting once its archive holds the problem's known number of optima,
// recognised by the fitness function's name; "full" renames the function so that shortcut
// is off and the run spends its budget like the port. One line per run:
// "seed evaluations seconds archive pr(1e-1) pr(1e-2) pr(1e-3) pr(1e-4) pr(1e-5)", seconds being
// the process's CPU time of the run (std::clock), as the benchmark takes the port's.
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include "HillVallEA/hillvallea.hpp"
#include "cec2013_fitness_function.h"

struct unnamed_cec2013_t : public hillvallea::cec2013_t
{
  explicit unnamed_cec2013_t(int problem) : hillvallea::cec2013_t(problem) {}
  std::string name() const { return "unnamed"; }
};

int main(int argc, char **argv)
{
  if (argc != 4 && argc != 5) { std::fprintf(stderr, "usage: %s PROBLEM RUNS FIRST_SEED [full]\n", argv[0]); return 2; }
  const int problem = std::atoi(argv[1]), runs = std::atoi(argv[2]), first = std::atoi(argv[3]);
  const bool full = argc == 5 && std::string(argv[4]) == "full";
  const double accuracies[5] = {1e-1, 1e-2, 1e-3, 1e-4, 1e-5};
  for (int run = 0; run < runs; ++run) {
    hillvallea::fitness_pt fitness = full ? std::make_shared<unnamed_cec2013_t>(problem)
                                          : std::make_shared<hillvallea::cec2013_t>(problem);
    hillvallea::vec_t lower, upper;
    fitness->get_param_bounds(lower, upper);
    hillvallea::hillvallea_t opt(fitness, (int)fitness->number_of_parameters, lower, upper,
                                 fitness->maximum_number_of_evaluations, first + run);
    std::clock_t t0 = std::clock();
    opt.run();
    double seconds = double(std::clock() - t0) / CLOCKS_PER_SEC;
    std::vector<std::vector<double>> found, seeds;
    for (auto &e : opt.elitist_archive) found.push_back(e->param);
    CEC2013 reference(problem);
    std::printf("%d %d %.6f %zu", first + run, opt.number_of_evaluations, seconds, found.size());
    for (double acc : accuracies) {
      int peaks = found.empty() ? 0 : how_many_goptima(found, seeds, &reference, acc, reference.get_rho());
      std::printf(" %.6f", (double)peaks / reference.get_no_goptima());
    }
    std::printf("\n");
    std::fflush(stdout);
  }
  return 0;
}
