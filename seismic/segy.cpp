#include "seismic/segy.h"

#include <fmt/format.h>
#include <segyio/segy.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "core/error.h"
#include "seismic/resample.h"

namespace fourd::seismic {

namespace {

constexpr int ieee_format = SEGY_IEEE_FLOAT_4_BYTE;  // 5
constexpr int ibm_format = SEGY_IBM_FLOAT_4_BYTE;    // 1
constexpr int revision_1 = 0x0100;                   // SEG-Y rev 1.0, bytes 3501-3502
constexpr int sorting_stacked = 4;                   // horizontally stacked
constexpr int sorting_as_recorded = 1;               // as recorded (shot order)
constexpr int units_metres = 1;
constexpr int trace_id_seismic = 1;
constexpr int coordinate_units_length = 1;
const char* const units_tag = "AMPLITUDE UNITS: ";

// Closes a segyio handle on scope exit.
struct SegyFile {
  segy_file* fp = nullptr;
  explicit SegyFile(segy_file* f) : fp(f) {}
  ~SegyFile() {
    if (fp) segy_close(fp);
  }
  int close() {
    const int err = fp ? segy_close(fp) : 0;
    fp = nullptr;
    return err;
  }
};

// A 3200-character textual header of 40 card images "C nn ..." of 80 characters.
std::string textual_header(const Section& s, const std::vector<TraceHeader>* gathers) {
  const Grid2D& g = s.grid;
  std::vector<std::string> lines;
  if (!gathers) {
    lines = {"FourD 4D seismic forward modelling: 2D zero-offset time section", "SEG-Y REV 1, IEEE FLOAT32 SAMPLES (FORMAT 5), BIG-ENDIAN",
             fmt::format("TRACES: {}  X0 = {} M  DX = {} M (CDP X, BYTES 181-184, SCALAR 71-72)", g.nx, g.x0, g.dx)};
  } else {
    lines = {"FourD 4D seismic forward modelling: 2D prestack shot gathers", "SEG-Y REV 1, IEEE FLOAT32 SAMPLES (FORMAT 5), BIG-ENDIAN",
             fmt::format("TRACES: {}, SHOT ORDER: FIELD RECORD (9) = SHOT, CHANNEL (13) = RECEIVER", g.nx),
             "SOURCE X (73), GROUP X (81), CDP X (181) = MIDPOINT, SCALAR 71; OFFSET (37) M",
             "CDP (21) = MIDPOINT BIN OF HALF THE RECEIVER SPACING; SOURCE DEPTH (49) AND",
             "RECEIVER GROUP ELEVATION (41, = -DEPTH) SCALED BY THE ELEVATION SCALAR (69)"};
  }
  lines.push_back(fmt::format("SAMPLES: {}  T0 = {} S  DT = {} S (VERTICAL AXIS: {})", g.nz, g.z0, g.dz, gathers ? "TIME" : "TWO-WAY TIME"));
  lines.push_back(std::string(units_tag) + (s.units.empty() ? "1" : s.units));
  if (!gathers) lines.push_back("X TO THE RIGHT, TIME DOWNWARD; TRACE N AT X = X0 + (N-1) DX");
  std::string text;
  for (int card = 1; card <= 40; ++card) {
    std::string line = fmt::format("C{:2d} ", card);
    if (card <= static_cast<int>(lines.size())) line += lines[card - 1];
    if (card == 39) line += "SEG Y REV1";
    if (card == 40) line += "END TEXTUAL HEADER";
    line.resize(80, ' ');
    text += line;
  }
  return text;
}

// Negative scalar (a divisor) that keeps every |x| * divisor inside int32.
int coordinate_scalar(double x_max) {
  for (int divisor : {1000, 100, 10})
    if (x_max * divisor < 2.0e9) return -divisor;
  return 1;
}

double apply_scalar(int value, int scalar) {
  if (scalar < 0) return value / static_cast<double>(-scalar);
  if (scalar > 0) return value * static_cast<double>(scalar);
  return value;
}

void check(int err, const std::string& path, const char* what) {
  if (err != SEGY_OK)
    throw InputError(fmt::format("{}: SEG-Y {} failed (segyio error {})", path, what, err));
}

}  // namespace

// Writes s (traces along x) with one header per trace; gathers: prestack (sorting as recorded),
// otherwise a stacked section.
static void write_traces(const std::string& path, const Section& s, const std::vector<TraceHeader>& headers, bool gathers) {
  const Grid2D& g = s.grid;
  if (g.vertical != VerticalAxis::time)
    throw InputError(fmt::format("{}: cannot write a depth section as SEG-Y; FourD writes time "
                                 "sections (vertical axis time)", path));
  if (g.nx < 1 || g.nz < 1 || s.data.size() != g.size())
    throw InputError(fmt::format("{}: section of {} traces x {} samples with {} values cannot be "
                                 "written", path, g.nx, g.nz, s.data.size()));
  if (g.nz > 32767)
    throw InputError(fmt::format("{}: {} samples per trace; SEG-Y rev 1 (2-byte field) allows at "
                                 "most 32767: shorten the record", path, g.nz));
  const double dt_us = g.dz * 1e6;
  const long dt_int = std::lround(dt_us);
  if (!(dt_int >= 1 && dt_int <= 32767) || std::abs(dt_us - dt_int) > 1e-6 * dt_us)
    throw InputError(fmt::format("{}: sample interval {} s must be a whole number of "
                                 "microseconds in [1, 32767] us for SEG-Y", path, g.dz));
  const double t0_ms = g.z0 * 1e3;
  const long t0_int = std::lround(t0_ms);
  if (std::abs(t0_ms - t0_int) > 1e-6 || std::abs(t0_int) > 32767)
    throw InputError(fmt::format("{}: first sample time t0 = {} s must be a whole number of "
                                 "milliseconds in [-32.767, 32.767] s for SEG-Y", path, g.z0));

  const std::string tmp = path + ".tmp";
  {
    SegyFile file(segy_open(tmp.c_str(), "w+b"));
    if (!file.fp)
      throw InputError(fmt::format("{}: cannot open {} for writing ({})", path, tmp,
                                   std::strerror(errno)));
    try {
      std::string text = textual_header(s, gathers ? &headers : nullptr);
      check(segy_write_textheader(file.fp, 0, text.c_str()), path, "textual header write");

      char bin[SEGY_BINARY_HEADER_SIZE];
      std::memset(bin, 0, sizeof bin);
      int per_ensemble = 1;  // gathers: traces per shot record (the largest channel)
      if (gathers)
        for (const TraceHeader& h : headers) per_ensemble = std::max(per_ensemble, h.channel);
      check(segy_set_bfield(bin, SEGY_BIN_TRACES, per_ensemble), path, "binary header");
      check(segy_set_bfield(bin, SEGY_BIN_INTERVAL, static_cast<int>(dt_int)), path, "binary header");
      check(segy_set_bfield(bin, SEGY_BIN_INTERVAL_ORIG, static_cast<int>(dt_int)), path, "binary header");
      check(segy_set_bfield(bin, SEGY_BIN_SAMPLES, g.nz), path, "binary header");
      check(segy_set_bfield(bin, SEGY_BIN_SAMPLES_ORIG, g.nz), path, "binary header");
      check(segy_set_bfield(bin, SEGY_BIN_FORMAT, ieee_format), path, "binary header");
      check(segy_set_bfield(bin, SEGY_BIN_ENSEMBLE_FOLD, 1), path, "binary header");
      check(segy_set_bfield(bin, SEGY_BIN_SORTING_CODE, gathers ? sorting_as_recorded : sorting_stacked), path, "binary header");
      check(segy_set_bfield(bin, SEGY_BIN_MEASUREMENT_SYSTEM, units_metres), path, "binary header");
      check(segy_set_bfield(bin, SEGY_BIN_SEGY_REVISION, revision_1), path, "binary header");
      check(segy_set_bfield(bin, SEGY_BIN_TRACE_FLAG, 1), path, "binary header");
      check(segy_set_bfield(bin, SEGY_BIN_EXT_HEADERS, 0), path, "binary header");
      check(segy_write_binheader(file.fp, bin), path, "binary header write");
      check(segy_set_format(file.fp, ieee_format), path, "format");

      const long trace0 = segy_trace0(bin);
      const int trace_bsize = segy_trsize(ieee_format, g.nz);
      double x_max = 0, z_max = 0;
      for (const TraceHeader& h : headers) {
        x_max = std::max({x_max, std::abs(h.source_x), std::abs(h.group_x), std::abs(h.cdp_x)});
        z_max = std::max({z_max, std::abs(h.source_depth), std::abs(h.group_depth)});
      }
      const int scalar = coordinate_scalar(x_max), elev_scalar = coordinate_scalar(z_max);
      const double elev_multiplier = elev_scalar < 0 ? -elev_scalar : 1.0 / elev_scalar;
      const double multiplier = scalar < 0 ? -scalar : 1.0 / scalar;
      std::vector<float> samples(g.nz);
      for (int j = 0; j < g.nx; ++j) {
        char header[SEGY_TRACE_HEADER_SIZE];
        std::memset(header, 0, sizeof header);
        const TraceHeader& h = headers[j];
        auto scaled = [&](double v, double m) { return static_cast<int>(std::lround(v * m)); };
        check(segy_set_field(header, SEGY_TR_SEQ_LINE, j + 1), path, "trace header");
        check(segy_set_field(header, SEGY_TR_SEQ_FILE, j + 1), path, "trace header");
        check(segy_set_field(header, SEGY_TR_FIELD_RECORD, h.field_record), path, "trace header");
        check(segy_set_field(header, SEGY_TR_NUMBER_ORIG_FIELD, h.channel), path, "trace header");
        check(segy_set_field(header, SEGY_TR_ENSEMBLE, h.cdp), path, "trace header");
        check(segy_set_field(header, SEGY_TR_NUM_IN_ENSEMBLE, h.trace_in_cdp), path, "trace header");
        check(segy_set_field(header, SEGY_TR_TRACE_ID, trace_id_seismic), path, "trace header");
        check(segy_set_field(header, SEGY_TR_OFFSET, static_cast<int>(std::lround(h.offset))), path, "trace header");
        check(segy_set_field(header, SEGY_TR_ELEV_SCALAR, elev_scalar), path, "trace header");
        check(segy_set_field(header, SEGY_TR_RECV_GROUP_ELEV, scaled(-h.group_depth, elev_multiplier)), path, "trace header");
        check(segy_set_field(header, SEGY_TR_SOURCE_DEPTH, scaled(h.source_depth, elev_multiplier)), path, "trace header");
        check(segy_set_field(header, SEGY_TR_SOURCE_GROUP_SCALAR, scalar), path, "trace header");
        check(segy_set_field(header, SEGY_TR_SOURCE_X, scaled(h.source_x, multiplier)), path, "trace header");
        check(segy_set_field(header, SEGY_TR_GROUP_X, scaled(h.group_x, multiplier)), path, "trace header");
        check(segy_set_field(header, SEGY_TR_CDP_X, scaled(h.cdp_x, multiplier)), path, "trace header");
        check(segy_set_field(header, SEGY_TR_COORD_UNITS, coordinate_units_length), path,
              "trace header");
        check(segy_set_field(header, SEGY_TR_DELAY_REC_TIME, static_cast<int>(t0_int)), path,
              "trace header");
        check(segy_set_field(header, SEGY_TR_SAMPLE_COUNT, g.nz), path, "trace header");
        check(segy_set_field(header, SEGY_TR_SAMPLE_INTER, static_cast<int>(dt_int)), path,
              "trace header");
        check(segy_set_field(header, SEGY_TR_INLINE, 1), path, "trace header");
        check(segy_set_field(header, SEGY_TR_CROSSLINE, gathers ? h.cdp : j + 1), path, "trace header");
        check(segy_write_traceheader(file.fp, j, header, trace0, trace_bsize), path,
              "trace header write");
        for (int n = 0; n < g.nz; ++n) samples[n] = s(n, j);
        check(segy_from_native(ieee_format, g.nz, samples.data()), path, "sample conversion");
        check(segy_writetrace(file.fp, j, samples.data(), trace0, trace_bsize), path,
              "trace write");
      }
      check(file.close(), path, "close");
    } catch (...) {
      file.close();
      std::remove(tmp.c_str());
      throw;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp.c_str());
    throw InputError(fmt::format("{}: cannot rename {} to it ({})", path, tmp, reason));
  }
}

void write_segy(const std::string& path, const Section& s) {
  std::vector<TraceHeader> headers(s.grid.nx > 0 ? s.grid.nx : 0);
  for (int j = 0; j < s.grid.nx; ++j) {
    TraceHeader& h = headers[j];
    h.source_x = h.group_x = h.cdp_x = s.grid.x(j);
    h.field_record = 1, h.channel = j + 1, h.cdp = j + 1, h.trace_in_cdp = 1;
  }
  write_traces(path, s, headers, false);
}

void write_segy_gathers(const std::string& path, const Section& traces, const std::vector<TraceHeader>& headers) {
  if (headers.size() != static_cast<std::size_t>(std::max(traces.grid.nx, 0)))
    throw InputError(fmt::format("{}: {} trace headers for {} traces", path, headers.size(), traces.grid.nx));
  write_traces(path, traces, headers, true);
}

Section read_segy(const std::string& path, const SegyReadOptions& o) {
  const std::string& xf = o.x_from;
  if (xf != "cdp_x" && xf != "distance" && xf != "crossline" && xf != "trace")
    throw InputError(fmt::format("{}: x_from = \"{}\": must be cdp_x, distance, crossline or trace", path, xf));
  if ((xf == "crossline" || xf == "trace") && !(o.trace_spacing > 0))
    throw InputError(fmt::format("{}: x_from = {} needs a trace spacing > 0 (--trace-spacing), got {:g} m", path, xf,
                                 o.trace_spacing));
  SegyFile file(segy_open(path.c_str(), "rb"));
  if (!file.fp)
    throw InputError(fmt::format("{}: cannot open SEG-Y file ({})", path, std::strerror(errno)));
  char text[SEGY_TEXT_HEADER_SIZE + 1];
  check(segy_read_textheader(file.fp, text), path, "textual header read");
  text[SEGY_TEXT_HEADER_SIZE] = '\0';  // segyio does not terminate it (found by fuzz_segy)
  char bin[SEGY_BINARY_HEADER_SIZE];
  check(segy_binheader(file.fp, bin), path, "binary header read");
  const int format = segy_format(bin);
  if (format != ieee_format && format != ibm_format)
    throw InputError(fmt::format("{}: sample format code {} in the binary header (bytes "
                                 "3225-3226) is not supported; FourD reads 1 (IBM float) and 5 "
                                 "(IEEE float)", path, format));
  check(segy_set_format(file.fp, format), path, "format");
  const int n_samples = segy_samples(bin);
  if (n_samples < 1)
    throw InputError(fmt::format("{}: {} samples per trace in the binary header (bytes "
                                 "3221-3222); must be >= 1", path, n_samples));
  const long trace0 = segy_trace0(bin);
  const int trace_bsize = segy_trsize(format, n_samples);
  int n_traces = 0;
  if (segy_traces(file.fp, &n_traces, trace0, trace_bsize) != SEGY_OK)
    throw InputError(fmt::format("{}: the file is not a whole number of traces of {} samples ({} bytes with the "
                                 "240-byte header) after the {}-byte file header: truncated, or the binary header's "
                                 "sample count or format is wrong", path, n_samples, trace_bsize + SEGY_TRACE_HEADER_SIZE,
                                 trace0));
  if (n_traces < 1) throw InputError(fmt::format("{}: the file holds no traces", path));
  float dt_us = 0;
  check(segy_sample_interval(file.fp, 0.0f, &dt_us), path, "sample interval");
  if (!(dt_us > 0))
    throw InputError(fmt::format("{}: no sample interval in the binary (3217-3218) or first "
                                 "trace header (117-118)", path));

  auto field = [&](const char* header, int byte, const char* what, int j) {
    int v = 0;
    if (segy_get_field(header, byte, &v) != SEGY_OK)
      throw InputError(fmt::format("{}: trace {}: cannot read the {} at trace-header byte {}: no SEG-Y rev 1 field "
                                   "starts there", path, j + 1, what, byte));
    return v;
  };
  std::vector<double> x;
  std::vector<int> kept;  // file trace indices of the section's traces
  double x_first = 0, y_first = 0;
  int t0_ms = 0;
  for (int j = 0; j < n_traces; ++j) {
    char header[SEGY_TRACE_HEADER_SIZE];
    check(segy_traceheader(file.fp, j, header, trace0, trace_bsize), path, "trace header read");
    if (o.inline_number && field(header, o.inline_byte, "inline number", j) != *o.inline_number) continue;
    const int count = field(header, SEGY_TR_SAMPLE_COUNT, "sample count", j);
    if (count != 0 && count != n_samples)
      throw InputError(fmt::format("{}: trace {} declares {} samples (trace-header bytes 115-116), the binary header "
                                   "{} (bytes 3221-3222): FourD reads fixed-length traces", path, j + 1, count, n_samples));
    const int scalar = o.scalar_byte > 0 ? field(header, o.scalar_byte, "coordinate scalar", j) : 1;
    double xj = 0;
    if (xf == "cdp_x") {
      xj = apply_scalar(field(header, o.x_byte, "x coordinate", j), scalar);
    } else if (xf == "distance") {
      const double xc = apply_scalar(field(header, o.x_byte, "x coordinate", j), scalar);
      const double yc = apply_scalar(field(header, o.y_byte, "y coordinate", j), scalar);
      if (kept.empty()) x_first = xc, y_first = yc;
      xj = std::hypot(xc - x_first, yc - y_first);
    } else if (xf == "crossline") {
      xj = field(header, o.crossline_byte, "crossline number", j) * o.trace_spacing;
    } else {
      xj = static_cast<double>(kept.size()) * o.trace_spacing;
    }
    if (kept.empty()) t0_ms = field(header, SEGY_TR_DELAY_REC_TIME, "delay recording time", j);
    x.push_back(xj);
    kept.push_back(j);
  }
  if (kept.empty())
    throw InputError(fmt::format("{}: no trace has inline {} at trace-header byte {}", path, *o.inline_number,
                                 o.inline_byte));
  const int nx = static_cast<int>(kept.size());
  Grid2D g;
  g.vertical = VerticalAxis::time;
  g.nx = nx;
  g.nz = n_samples;
  g.x0 = x[0];
  // The mean spacing; each trace within 5 % of a spacing of its place on it (coordinates
  // rounded to the centimetre or decimetre, as files store them, stay inside).
  g.dx = nx > 1 ? (x[nx - 1] - x[0]) / (nx - 1) : 1.0;
  g.z0 = t0_ms * 1e-3;
  g.dz = dt_us * 1e-6;
  if (nx > 1 && !(std::abs(x[1] - x[0]) > 0))
    throw InputError(fmt::format("{}: the first two traces have the same x = {} m (x_from = {}, bytes {}): the "
                                 "coordinates may be elsewhere; set the byte positions or x_from = trace with a "
                                 "trace spacing", path, g.x0, xf, xf == "crossline" ? o.crossline_byte : o.x_byte));
  for (int j = 1; j < nx; ++j)
    if (std::abs(x[j] - (g.x0 + j * g.dx)) > 0.05 * std::abs(g.dx))
      throw InputError(fmt::format("{}: trace {} has x = {} m, {:.3g} m off the regular spacing x0 = {} m, dx = {} m "
                                   "(more than 5 % of dx); FourD sections need regular traces (x_from = {})", path,
                                   kept[j] + 1, x[j], x[j] - (g.x0 + j * g.dx), g.x0, g.dx, xf));

  std::string units = "1";
  const std::string header_text(text, strnlen(text, SEGY_TEXT_HEADER_SIZE));
  const std::size_t at = header_text.find(units_tag);
  if (header_text.find("FourD") != std::string::npos && at != std::string::npos) {
    const std::size_t begin = at + std::strlen(units_tag);
    const std::size_t card_end = (begin / 80 + 1) * 80;
    std::string u = header_text.substr(begin, card_end - begin);
    while (!u.empty() && u.back() == ' ') u.pop_back();
    if (!u.empty()) units = u;
  }

  Section s(g, units);
  std::vector<float> samples(n_samples);
  // The format code is checked against the data, on the raw words of the first 200 traces.
  // An IBM float is normalised: the first hex digit of its fraction (bits 20-23) is non-zero
  // for every non-zero value, while IEEE words have those bits (the low exponent bit and the
  // top three mantissa bits) zero in about 1 word in 16. So: declared IBM with more than 1 % of
  // the non-zero words unnormalised is IEEE data (no IBM writer leaves them); declared IEEE
  // with none unnormalised among >= 4000 non-zero words of >= 100 distinct values is IBM data
  // (for IEEE data with random mantissas that has probability (15/16)^4000 ~ 1e-112).
  long n_words = 0, n_unnormalised = 0;
  std::vector<std::uint32_t> distinct;
  std::vector<int> ieee_exponents;  // distinct IEEE exponent fields (bits 23-30) seen
  for (int j = 0; j < nx; ++j) {
    check(segy_readtrace(file.fp, kept[j], samples.data(), trace0, trace_bsize), path, "trace read");
    if (j < 200) {
      const auto* bytes = reinterpret_cast<const unsigned char*>(samples.data());
      for (int n = 0; n < n_samples; ++n) {
        const unsigned char* b = bytes + 4 * n;
        const std::uint32_t w = (std::uint32_t(b[0]) << 24) | (std::uint32_t(b[1]) << 16) | (std::uint32_t(b[2]) << 8) | b[3];
        if ((w & 0x7FFFFFFFu) == 0) continue;
        ++n_words;
        n_unnormalised += ((w >> 20) & 0xFu) == 0;
        if (distinct.size() < 100 && std::find(distinct.begin(), distinct.end(), w) == distinct.end()) distinct.push_back(w);
        const int ex = static_cast<int>((w >> 23) & 0xFFu);
        if (ieee_exponents.size() < 8 && std::find(ieee_exponents.begin(), ieee_exponents.end(), ex) == ieee_exponents.end())
          ieee_exponents.push_back(ex);
      }
    }
    check(segy_to_native(format, n_samples, samples.data()), path, "sample conversion");
    for (int n = 0; n < n_samples; ++n) s(n, j) = samples[n];
  }
  const bool ibm_looks_ieee = format == ibm_format && n_words >= 100 && n_unnormalised > 0.01 * n_words;
  // (IEEE data confined to one octave of odd exponent never has those bits zero: the words must
  // span at least 4 IEEE exponents, i.e. octaves, for the absence to mean IBM.)
  const bool ieee_looks_ibm = format == ieee_format && n_words >= 4000 && n_unnormalised == 0 && distinct.size() >= 100 &&
                              ieee_exponents.size() >= 4;
  if (ibm_looks_ieee || ieee_looks_ibm)
    throw InputError(fmt::format(
        "{}: the binary header says sample format {} ({}), but the samples are {}: {} of {} non-zero words of the "
        "first traces have a zero first fraction digit (IBM floats never do, IEEE floats in about 1 of 16); the "
        "format code (bytes 3225-3226) is wrong; correct it to {}",
        path, format, format == ieee_format ? "IEEE float" : "IBM float",
        format == ieee_format ? "IBM floats" : "IEEE floats", n_unnormalised, n_words,
        format == ieee_format ? ibm_format : ieee_format));
  for (std::size_t i = 0; i < s.data.size(); ++i)
    if (!std::isfinite(s.data[i]))
      throw InputError(fmt::format("{}: trace {} sample {} (t = {} s) is {}: SEG-Y samples must be finite", path,
                                   i % g.nx + 1, i / g.nx + 1, g.z0 + static_cast<double>(i / g.nx) * g.dz, s.data[i]));
  return s;
}

std::vector<std::string> section_warnings(const Section& s, const std::string& name) {
  std::vector<std::string> out;
  const Grid2D& g = s.grid;
  int n_zero = 0, first = -1;
  for (int j = 0; j < g.nx; ++j) {
    bool zero = true;
    for (int n = 0; n < g.nz && zero; ++n) zero = s(n, j) == 0.0f;
    if (zero) {
      ++n_zero;
      if (first < 0) first = j + 1;
    }
  }
  if (n_zero == g.nx)
    out.push_back(fmt::format("{}: every trace is all zero: nothing to measure, the time shifts will be NaN", name));
  else if (n_zero > 0)
    out.push_back(fmt::format("{}: {} of {} traces are all zero (the first is trace {}): their time shifts will be NaN",
                              name, n_zero, g.nx, first));
  return out;
}

std::pair<Section, Section> common_time_axis(const Section& base, const Section& monitor, const std::string& base_name,
                                             const std::string& monitor_name, std::vector<std::string>* notes) {
  const Grid2D& b = base.grid;
  const Grid2D& m = monitor.grid;
  const double t_end = std::min(b.z(b.nz - 1), m.z(m.nz - 1)) + 1e-9 * b.dz;
  const double t_begin = std::max(b.z0, m.z0) - 1e-9 * b.dz;
  const int first = static_cast<int>(std::ceil((t_begin - b.z0) / b.dz));
  const int last = static_cast<int>(std::floor((t_end - b.z0) / b.dz));
  if (last - first + 1 < 2)
    throw InputError(fmt::format("{} ({:g} to {:g} s) and {} ({:g} to {:g} s): the sections share fewer than 2 samples "
                                 "of time", base_name, b.z0, b.z(b.nz - 1), monitor_name, m.z0, m.z(m.nz - 1)));
  Grid2D g = b;
  g.z0 = b.z(first);
  g.nz = last - first + 1;
  Section bc(g, base.units);
  for (int i = 0; i < g.nz; ++i)
    for (int j = 0; j < g.nx; ++j) bc(i, j) = base(first + i, j);
  if (notes && (first != 0 || g.nz != b.nz))
    notes->push_back(fmt::format("{}: cut to {:g} - {:g} s, the times both sections cover", base_name, g.z0, g.z(g.nz - 1)));
  const bool same = std::abs(m.dz - b.dz) <= 1e-9 * b.dz && std::abs((m.z0 - g.z0) / b.dz - std::round((m.z0 - g.z0) / b.dz)) < 1e-6;
  Grid2D gm = g;
  gm.nx = m.nx;
  gm.x0 = m.x0;
  gm.dx = m.dx;
  Section mc(gm, monitor.units);
  if (same) {
    const int off = static_cast<int>(std::lround((g.z0 - m.z0) / m.dz));
    for (int i = 0; i < g.nz; ++i)
      for (int j = 0; j < gm.nx; ++j) mc(i, j) = monitor(off + i, j);
    if (notes && (m.nz != g.nz || off != 0))
      notes->push_back(fmt::format("{}: cut to {:g} - {:g} s, the times both sections cover", monitor_name, g.z0, g.z(g.nz - 1)));
  } else {
    ResampleSpec spec;
    spec.dt_in = m.dz;
    spec.t0_in = m.z0;
    spec.dt_out = g.dz;
    spec.f_pass = 0.8 * 0.5 / std::max(m.dz, g.dz);
    const Resampler r(spec);
    std::vector<double> t(g.nz);
    for (int i = 0; i < g.nz; ++i) t[i] = g.z(i);
    std::vector<float> col(m.nz);
    for (int j = 0; j < gm.nx; ++j) {
      for (int i = 0; i < m.nz; ++i) col[i] = monitor(i, j);
      const std::vector<double> v = r(col.data(), m.nz, t);
      for (int i = 0; i < g.nz; ++i) mc(i, j) = static_cast<float>(v[i]);
    }
    if (notes)
      notes->push_back(fmt::format("{}: resampled from {} samples of {:g} ms from {:g} s to the base's {} samples of {:g} ms "
                                   "from {:g} s (Kaiser-windowed sinc, passband {:.3g} Hz)", monitor_name, m.nz, m.dz * 1e3,
                                   m.z0, g.nz, g.dz * 1e3, g.z0, spec.f_pass));
    if (m.dz > g.dz * (1 + 1e-9)) {
      // The base is finer: low-pass it to the same band, so that what only the base can hold
      // (above the monitor's Nyquist) does not count as a difference.
      ResampleSpec bs;
      bs.dt_in = bs.dt_out = g.dz;
      bs.t0_in = g.z0;
      bs.f_pass = spec.f_pass;
      const Resampler lp(bs);
      std::vector<float> col(g.nz);
      for (int j = 0; j < g.nx; ++j) {
        for (int i = 0; i < g.nz; ++i) col[i] = bc(i, j);
        const std::vector<double> v = lp(col.data(), g.nz, t);
        for (int i = 0; i < g.nz; ++i) bc(i, j) = static_cast<float>(v[i]);
      }
      if (notes)
        notes->push_back(fmt::format("{}: low-passed to the monitor's band ({:.3g} Hz)", base_name, spec.f_pass));
    }
  }
  return {std::move(bc), std::move(mc)};
}

}  // namespace fourd::seismic
