#pragma once
// Benchmarks of fourd_bench. Each prints its tables to stdout and writes CSV (and PNG) files
// into the output directory.
#include <string>

namespace fourd::bench {

// 2D acoustic FD solver on a few grid sizes (bench_acoustic.cpp). Returns 0 on success.
int run_acoustic(const std::string& csv_path);

// Modified-DEM engine: explicit-cycle throughput, convergence and run time against error per
// damping, FEM time against dofs (bench_mdem.cpp). Writes mdem_*.csv and
// mdem_time_vs_error.png into out_dir. Returns 0 on success.
int run_mdem(const std::string& out_dir);

}  // namespace fourd::bench
