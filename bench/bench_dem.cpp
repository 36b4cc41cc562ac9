// fourd_bench dem: the bonded-particle DEM cycle (geomech/particles.h) on the thesis's Table 2.1
// model (31,250 disks of radius 20 m in a hexagonal packing, 250 x 125, kn = 24 GN/m,
// ks = 12 GN/m, parallel bonds of 5 MPa tensile and shear strength, gravity, local damping 0.7,
// rigid walls on the sides and the bottom), 2000 cycles at half the critical step, at 1 and 2
// threads (or OMP_NUM_THREADS alone when it is set). Throughput = contacts x cycles / seconds.
// Peers (YADE, ESyS-Particle) run the same model where they are installed (bench/peers/).
#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bench/bench.h"
#include "geomech/particles.h"
#include "geomech/validation.h"

namespace fourd::bench {

namespace {

using namespace fourd::geomech::particles;

struct Row {
  int threads;
  std::size_t particles, pairs;
  long contacts, cycles;
  double seconds, rate;
  long broken;
  std::string code;
};

Row run_ours(int threads, long cycles) {
  omp_set_num_threads(threads);
  Model m = geomech::table_2_1_particles(true);
  m.cycle(20);  // warm-up: first touch of the arrays
  const long contacts = m.n_contacts();
  const auto t0 = std::chrono::steady_clock::now();
  m.cycle(cycles);
  const double s = seconds_since(t0);
  return {threads, m.n_disks(), m.n_pairs(), contacts, cycles, s, static_cast<double>(contacts) * cycles / s,
          static_cast<long>(m.broken_bonds().size()), "fourd"};
}

// A peer run: the script in bench/peers/ prints one line "PEER particles contacts cycles seconds"
// (its own timing of the cycles alone, after 20 warm-up cycles, as ours).
std::optional<Row> run_peer(const std::string& code, const std::string& command, int threads) {
  const std::string cmd = fmt::format("OMP_NUM_THREADS={} {} 2>/dev/null", threads, command);
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return std::nullopt;
  char line[512];
  std::optional<Row> row;
  while (std::fgets(line, sizeof line, pipe)) {
    long particles = 0, contacts = 0, cycles = 0;
    double seconds = 0;
    if (std::sscanf(line, "PEER %ld %ld %ld %lf", &particles, &contacts, &cycles, &seconds) == 4 && seconds > 0)
      row = Row{threads, static_cast<std::size_t>(particles), static_cast<std::size_t>(contacts), contacts, cycles,
                seconds, static_cast<double>(contacts) * cycles / seconds, 0, code};
  }
  pclose(pipe);
  return row;
}

bool on_path(const std::string& program) {
  return std::system(fmt::format("command -v {} >/dev/null 2>&1", program).c_str()) == 0;
}

}  // namespace

int run_dem(const std::string& csv_path) {
  const long cycles = 2000;
  std::vector<int> thread_counts;
  if (const char* env = std::getenv("OMP_NUM_THREADS"); env && std::atoi(env) > 0) thread_counts = {std::atoi(env)};
  else thread_counts = omp_get_num_procs() >= 2 ? std::vector<int>{1, 2} : std::vector<int>{1};
  fmt::print("particle DEM, Table 2.1 model: 31,250 bonded disks, {} cycles (working set ~{:.0f} MB: disks 120 B, "
             "contacts ~150 B)\n",
             cycles, (31250 * 120 + 94000 * 150) / 1e6);
  fmt::print("{:>8} {:>7} {:>9} {:>8} {:>9} {:>7} {:>9} {:>14}\n", "code", "threads", "particles", "pairs", "contacts",
             "cycles", "seconds", "pair-cycles/s");
  std::vector<Row> rows;
  auto show = [&](const Row& r) {
    fmt::print("{:>8} {:>7} {:>9} {:>8} {:>9} {:>7} {:>9.3f} {:>14.4g}\n", r.code, r.threads, r.particles, r.pairs,
               r.contacts, r.cycles, r.seconds, r.rate);
    std::fflush(stdout);
    rows.push_back(r);
  };
  const int before = omp_get_max_threads();
  for (int t : thread_counts) show(run_ours(t, cycles));
  omp_set_num_threads(before);
  const std::filesystem::path peers = std::filesystem::path(FOURD_SOURCE_DIR) / "bench" / "peers";
  // YADE takes its thread count from -j; ESyS-Particle runs a master and N worker ranks under
  // MPI (the master polls, so one worker already keeps two cores busy).
  const std::string yade_script = (peers / "yade_table_2_1.py").string(), esys_script = (peers / "esys_table_2_1.py").string();
  struct Peer {
    std::string code, package;
    bool installed;
  };
  const std::vector<Peer> list{{"yade", "yade", on_path("yade")},
                               {"esys", "esys-particle", on_path("esysparticle") && on_path("mpirun")}};
  for (const Peer& p : list) {
    if (!p.installed) {
      fmt::print("{:>8}  not installed (Debian package: apt-get install {})\n", p.code, p.package);
      continue;
    }
    for (int t : thread_counts) {
      const std::string command =
          p.code == "yade" ? fmt::format("cd \"$(mktemp -d)\" && timeout 3600 yade -j{} -n -x {} {}", t, yade_script, cycles)
                           : fmt::format("cd \"$(mktemp -d)\" && ESYS_WORKERS={} timeout 3600 mpirun --allow-run-as-root "
                                         "--oversubscribe -x ESYS_WORKERS -np {} esysparticle {} {}",
                                         t, t + 1, esys_script, cycles);
      if (auto row = run_peer(p.code, command, t)) show(*row);
      else fmt::print("{:>8} {:>7}  the peer script printed no result ({})\n", p.code, t, command);
    }
  }
  for (const Row& r : rows) {
    if (r.code == "fourd") continue;
    for (const Row& o : rows)
      if (o.code == "fourd" && o.threads == r.threads)
        fmt::print("fourd / {} at {} thread(s): {:.1f}x\n", r.code, r.threads, o.rate / r.rate);
  }
  std::vector<std::string> lines;
  for (const Row& r : rows)
    lines.push_back(fmt::format("{},{},{},{},{:.6g},{:.6g},{},{},{}", r.threads, r.particles, r.pairs, r.cycles, r.seconds,
                                r.rate, r.contacts, r.broken, r.code));
  write_csv(csv_path, "threads,particles,pairs,cycles,seconds,pair_cycles_per_s,contacts,bonds_broken,code", lines);
  return 0;
}

}  // namespace fourd::bench
