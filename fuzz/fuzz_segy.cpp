// libFuzzer harness: the SEG-Y reader (seismic/segy.h) and the time-shift checks on arbitrary
// bytes. Any file must be read or refused with an InputError, never crash or hang.
// FOURD_FUZZ_SEEDS=DIR writes small valid seed files (IEEE, 1-3 traces) into DIR and exits.
// Built by bench/fuzz.sh (clang, -fsanitize=fuzzer,address,undefined); not part of CI.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "seismic/segy.h"
#include "seismic/timeshift.h"

namespace {

std::string scratch_path() {
  static const std::string p = "/tmp/fourd_fuzz_segy_" + std::to_string(getpid()) + ".sgy";
  return p;
}

void write_seeds(const std::string& dir) {
  for (int nx : {1, 2, 3}) {
    fourd::Grid2D g;
    g.vertical = fourd::VerticalAxis::time;
    g.nx = nx;
    g.nz = 40;
    g.x0 = 12.5;
    g.dx = 25;
    g.dz = 0.004;
    fourd::Section s(g, "1");
    for (std::size_t i = 0; i < s.data.size(); ++i) s.data[i] = static_cast<float>(std::sin(0.37 * i) * (i % 5));
    fourd::seismic::write_segy(dir + "/seed_" + std::to_string(nx) + ".sgy", s);
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* dir = std::getenv("FOURD_FUZZ_SEEDS")) {
    write_seeds(dir);
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch_path();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    const fourd::Section s = fourd::seismic::read_segy(path);
    (void)fourd::seismic::section_warnings(s, "fuzz.sgy");
    if (s.grid.nz >= 8) {
      fourd::seismic::TimeshiftOptions o;
      o.window = 4 * s.grid.dz;
      o.max_shift = 1.5 * s.grid.dz;
      (void)fourd::seismic::timeshift_xcorr(s, s, o);
    }
  } catch (const fourd::Error&) {
  }
  return 0;
}
