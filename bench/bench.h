#pragma once
// Benchmarks of fourd_bench. Each prints its tables to stdout and writes CSV (and PNG) files
// into the output directory.
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace fourd::bench {

// Shared by the benchmarks (bench_common.cpp):
double seconds_since(std::chrono::steady_clock::time_point t0);
// STREAM-like triad a[i] = b[i] + s c[i] over 3 x 64 MiB of doubles, best of 5, counted as
// 24 B per element (2 reads, 1 write; write-allocate not counted, as STREAM does). Bytes/s.
double triad_bandwidth();
// The triad bandwidth at 1 and (when there are two) 2 threads, printed with the limit in
// Mcell/s at bytes_per_update bytes per cell update; thread_counts receives {1} or {1, 2}.
std::vector<double> bandwidth_per_thread_count(double bytes_per_update, std::vector<int>& thread_counts);
// header and rows to path (via path.tmp, renamed), parent folders created; prints "wrote PATH".
void write_csv(const std::filesystem::path& path, const std::string& header, const std::vector<std::string>& rows);

// 2D acoustic FD solver on a few grid sizes (bench_acoustic.cpp). Returns 0 on success.
int run_acoustic(const std::string& csv_path);

// 2D elastic FD solver, orders 2/4/8 at 1 and 2 threads on 500^2 .. 4000^2 cells, beside the
// bandwidth bound of the same thread count (bench_elastic.cpp). Returns 0 on success.
int run_elastic(const std::string& csv_path);

// Run time against error of the elastic solver per order and spacing on one problem
// (bench_wave_error.cpp): wave_time_vs_error.csv and .png in out_dir. Returns 0 on success.
int run_wave_error(const std::string& out_dir);

// Modified-DEM engine: explicit-cycle throughput, convergence and run time against error per
// damping, FEM time against dofs (bench_mdem.cpp). Writes mdem_*.csv and
// mdem_time_vs_error.png into out_dir. Returns 0 on success.
int run_mdem(const std::string& out_dir);

// Progressive failure on the modified DEM: rounds, cycles and time per round over 10 schedule
// steps on 1e4-1e5 clusters (bench_failure.cpp). Writes mdem_failure.csv. Returns 0.
int run_failure(const std::string& out_dir);

// Time shifts: dynamic warping and cross-correlation run time at 1 and 2 threads with their
// error on synthetic pairs (bench_timeshift.cpp). Writes csv_path. Returns 0 on success.
int run_timeshift(const std::string& csv_path);

// Bonded-particle DEM cycle on the Table 2.1 model (31,250 disks), 2000 cycles at 1 and 2
// threads (OMP_NUM_THREADS alone when set), beside YADE and ESyS-Particle where installed
// (bench_dem.cpp). Writes csv_path. Returns 0 on success.
int run_dem(const std::string& csv_path);

}  // namespace fourd::bench
