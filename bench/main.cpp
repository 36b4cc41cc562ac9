// fourd_bench [NAME...] [--out DIR]: throughput and run time against error of FourD's solvers
// on this machine, beside the machine's limit. NAME: acoustic, elastic, wave_error, mdem, failure, timeshift, dem [CSV] (default: all). CSV and
// PNG files go to DIR (default out/bench).
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "bench/bench.h"

namespace {

void usage(std::ostream& out) {
  out << "usage: fourd_bench [acoustic] [elastic] [wave_error] [mdem] [failure] [timeshift] [dem [CSV]] [--out DIR]   (default: all, DIR = out/bench)\n"
         "  acoustic  2D acoustic FD throughput against the memory-bandwidth limit (acoustic.csv)\n"
         "  elastic   2D elastic FD, orders 2/4/8, 1 and 2 threads, 500^2-4000^2 cells, against the bandwidth bound (elastic.csv)\n"
         "  wave_error  elastic FD run time against error per order and spacing, one problem (wave_time_vs_error.csv/.png)\n"
         "  mdem      modified DEM: cluster updates per second at 1 and 2 threads, cycles and time to converge\n"
         "            against cluster count per damping, run time against error, FEM time against dofs\n"
         "            (mdem_throughput.csv, mdem_convergence.csv, mdem_time_vs_error.csv/.png, mdem_fem.csv)\n"
         "  dem [CSV] bonded-particle DEM, the Table 2.1 model (31,250 disks), 2000 cycles: pair-cycles per second at\n"
         "            1 and 2 threads (OMP_NUM_THREADS alone when set), beside YADE and ESyS-Particle where installed\n"
         "            (CSV, default DIR/dem.csv)\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> names;
  std::string out = "out/bench";
  std::string dem_csv;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      usage(std::cout);
      return 0;
    }
    if (a == "--out") {
      if (i + 1 >= argc) {
        std::cerr << "fourd_bench: --out needs a directory\n";
        return 1;
      }
      out = argv[++i];
    } else if (a == "acoustic" || a == "elastic" || a == "wave_error" || a == "mdem" || a == "failure" || a == "timeshift") {
      names.push_back(a);
    } else if (a == "dem") {
      names.push_back(a);
      if (i + 1 < argc && std::string(argv[i + 1]).size() > 4 &&
          std::string(argv[i + 1]).substr(std::string(argv[i + 1]).size() - 4) == ".csv")
        dem_csv = argv[++i];
    } else {
      std::cerr << "fourd_bench: unknown benchmark \"" << a << "\"\n";
      usage(std::cerr);
      return 1;
    }
  }
  if (names.empty()) names = {"acoustic", "elastic", "wave_error", "mdem", "failure", "timeshift", "dem"};
  if (dem_csv.empty()) dem_csv = out + "/dem.csv";
  try {
    for (const auto& n : names) {
      const int rc = n == "acoustic"    ? fourd::bench::run_acoustic(out + "/acoustic.csv")
                     : n == "elastic"   ? fourd::bench::run_elastic(out + "/elastic.csv")
                     : n == "wave_error" ? fourd::bench::run_wave_error(out)
                     : n == "mdem"      ? fourd::bench::run_mdem(out)
                     : n == "failure"   ? fourd::bench::run_failure(out)
                     : n == "dem"       ? fourd::bench::run_dem(dem_csv)
                                        : fourd::bench::run_timeshift(out + "/timeshift.csv");
      if (rc != 0) return rc;
    }
  } catch (const std::exception& e) {
    std::cerr << "fourd_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
