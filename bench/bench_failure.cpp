// Progressive failure benchmark (issue 10, point 8): the thesis §5.2.1 injection
// (geomech::section_5_2_1_inputs) over 10 schedule steps of +1 MPa (to +10 MPa; the reservoir
// starts failing near +8.7 MPa at its top), on meshes of about 1e4, 3e4 and 1e5 clusters with
// the default rounds rule (the round's largest excess, 1000 rounds at most, rounds relaxed to 10
// times the tolerance), and the 1e5 mesh again with the rule's reach cut to 20 cluster sizes
// (failure_round_radius): per step the failure rounds, clusters failed, whether the step settled,
// relaxation cycles and seconds (the confirming relaxations included), those seconds per failing
// round, and per run the wall time, on this machine's threads.
#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <vector>

#include "bench/bench.h"
#include "geomech/engine.h"
#include "geomech/validation.h"

namespace fourd::bench {

int run_failure(const std::string& out_dir) {
  fmt::print("\n== modified DEM, progressive failure: thesis 5.2.1 injection, 10 steps of +1 MPa, {} threads\n",
             omp_get_max_threads());
  std::vector<double> dp;
  for (int k = 1; k <= 10; ++k) dp.push_back(k * 1e6);
  std::vector<std::string> rows;
  fmt::print("{:>9} {:>9} {:>6} {:>5} {:>7} {:>9} {:>8} {:>9} {:>10} {:>9} {:>12}\n", "clusters", "reservoir", "radius", "step", "rounds",
             "failed", "settled", "cycles", "seconds", "s/round", "first relax s");
  // Uniform sizes h in the reservoir and a background of 6 h: about 1e4, 3e4, 1e5 clusters;
  // radius 0: the round's largest excess over the whole model (the default).
  struct Case {
    double h, radius;
  };
  for (const Case& c : {Case{20.0, 0}, Case{11.0, 0}, Case{5.8, 0}, Case{5.8, 20}}) {
    geomech::GeomechInputs in = geomech::section_5_2_1_inputs(dp, c.h, 6 * c.h);
    in.failure.round_radius = c.radius;
    const auto t0 = std::chrono::steady_clock::now();
    const geomech::GeomechState st = geomech::run_engine("mdem", in);
    const double wall = seconds_since(t0);
    const geomech::MeshData& md = *st.mesh;
    std::size_t n_res = 0, rounds = 0;
    double round_seconds = 0;
    for (int k : md.mesh.compartment) n_res += k >= 0;
    for (const auto& f : md.failure) {
      const double per = f.rounds ? f.seconds / f.rounds : 0.0;
      const std::string settled = f.still_past ? fmt::format("no ({})", f.still_past) : "yes";
      fmt::print("{:>9} {:>9} {:>6g} {:>5} {:>7} {:>9} {:>8} {:>9} {:>10.3f} {:>9.3f} {:>12.3f}\n", md.mesh.triangles.size(), n_res,
                 c.radius, f.step, f.rounds, f.failed_total, settled, f.cycles, f.seconds, per, f.first_seconds);
      rows.push_back(fmt::format("{},{},{:g},{},{},{},{},{},{},{:.6g},{:.6g},{:.6g}", md.mesh.triangles.size(), n_res, c.radius, f.step,
                                 f.rounds, f.tensile + f.shear, f.failed_total, f.still_past, f.cycles, f.seconds, per, f.first_seconds));
      rounds += f.rounds;
      round_seconds += f.seconds;
    }
    fmt::print("{:>9} clusters, radius {:g}: the whole run (mesh, 10 steps, sampling) {:.1f} s; {} rounds, {:.3f} s per round\n",
               md.mesh.triangles.size(), c.radius, wall, rounds, rounds ? round_seconds / rounds : 0.0);
    rows.push_back(fmt::format("{},{},{:g},total,{},,,,,{:.6g},{:.6g},", md.mesh.triangles.size(), n_res, c.radius, rounds, wall,
                               rounds ? round_seconds / rounds : 0.0));
  }
  write_csv(std::filesystem::path(out_dir) / "mdem_failure.csv",
            "clusters,reservoir_clusters,round_radius,step,rounds,failed_in_step,failed_total,still_past,cycles,seconds,seconds_per_round,"
            "first_relax_seconds",
            rows);
  return 0;
}

}  // namespace fourd::bench
