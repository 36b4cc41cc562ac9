#pragma once
// SEG-Y rev 1 output and input of 2D time sections through segyio's C API (segyio 1.8,
// <segyio/segy.h>). Layout written (SEG Technical Standards Committee, SEG-Y rev 1, 2002):
//  - 3200-byte textual header (EBCDIC): "FourD", the axes (x0, dx of the traces; t0, dt of the
//    samples), the amplitude units;
//  - 400-byte binary header: sample interval (us, bytes 3217-3218), samples per trace
//    (3221-3222), format code 5 = 4-byte IEEE float (3225-3226), sorting code 4 = horizontally
//    stacked, measurement system 1 = metres, SEG-Y revision 1 = 0x0100 (3501-3502), fixed
//    trace length flag 1;
//  - per trace 240-byte header: trace sequence number in line and file (bytes 1, 5), CDP
//    (ensemble) number (21), trace id 1, elevation scalar (69), coordinate scalar (71), source X (73), group X (81)
//    and CDP X (181) in metres times the scalar's inverse, coordinate units 1 = length,
//    delay recording time t0 in ms (109), number of samples (115), sample interval in us (117),
//    inline 1 and crossline = trace number (189, 193);
//  - samples as big-endian IEEE float32.
// The coordinate scalar is negative (a divisor): -1000 (mm) unless a coordinate would overflow
// 32 bits, then -100, -10 or 1.
// Files are written to path + ".tmp" and renamed when complete (CONVENTIONS.md).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/grid.h"

namespace fourd::seismic {

// s: vertical == time, dt a whole number of microseconds below 65.536 ms, at most 65535
// samples per trace; t0 a whole number of milliseconds. InputError naming the file otherwise,
// or when the file cannot be written.
void write_segy(const std::string& path, const Section& s);

// One trace's geometry in a prestack file (m; depths below the datum, positive down).
struct TraceHeader {
  double source_x = 0, group_x = 0, cdp_x = 0;  // cdp_x: the midpoint (source_x + group_x) / 2
  double offset = 0;                            // group_x - source_x, signed
  double source_depth = 0, group_depth = 0;
  int field_record = 1;   // shot number, from 1
  int channel = 1;        // receiver number in the shot, from 1
  int cdp = 1;            // midpoint bin number, from 1
  int trace_in_cdp = 1;   // the trace's number within its CDP ensemble, from 1
};

// Prestack shot gathers: traces.grid's columns are the traces in shot order (x0, dx unused),
// one header each. Beside write_segy's layout: sorting code 1 (as recorded); per trace field
// record (bytes 9-12), channel (13-16), CDP (21-24) and its trace number (25-28), offset in
// whole metres (37-40), receiver group elevation = -depth (41-44) and source depth (49-52) with
// the elevation scalar (69-70), source X (73), group X (81), CDP X (181) with the coordinate
// scalar (71), crossline (193) = CDP.
void write_segy_gathers(const std::string& path, const Section& traces, const std::vector<TraceHeader>& headers);

// Where a foreign file keeps its trace positions. Byte positions are 1-based trace-header
// positions of SEG-Y rev 1 fields (segyio knows each standard field's width; a position that
// starts no standard field is refused).
struct SegyReadOptions {
  // How x (m) along the section is found:
  //   cdp_x     the scaled x coordinate at x_byte (default: CDP X, 181);
  //   distance  the distance from the first trace's (x, y) at x_byte, y_byte (a straight 2D
  //             line whose azimuth is not along x);
  //   crossline the crossline number at crossline_byte times trace_spacing;
  //   trace     the trace's ordinal (from 0) times trace_spacing.
  std::string x_from = "cdp_x";
  int x_byte = 181, y_byte = 185;
  int scalar_byte = 71;     // coordinate scalar (rev 1: negative divides); 0: coordinates unscaled
  int inline_byte = 189, crossline_byte = 193;
  double trace_spacing = 0;  // m, for x_from = crossline | trace
  // Keep only the traces of this inline (one line out of a 3D file); unset: every trace.
  std::optional<int> inline_number;
};

// Reads a 2D SEG-Y (IBM or IEEE float) into a time section: x0 and dx from the trace
// positions (SegyReadOptions; x0 the first trace's, dx the mean spacing, each trace within 5 %
// of a spacing of its place; dx = 1 for a single trace), t0 from the delay recording time,
// dt from the sample interval, units from FourD's textual header ("1" otherwise). Irregular
// trace spacing is an InputError (a Section's x axis is regular); errors name the file.
// Refused, naming the file and the problem: a file that is not a whole number of traces
// (truncated), a sample format other than 1 (IBM) and 5 (IEEE), a trace whose header declares
// a different sample count (bytes 115-116) from the binary header, non-finite samples (naming
// the trace, sample and time), and a format code that disagrees with the data (IBM floats are
// normalised, IEEE words are not in about 1 of 16; segy.cpp states the test).
Section read_segy(const std::string& path, const SegyReadOptions& options = {});

// Base and monitor on one time axis: the base's sample interval, over the times both cover,
// on the base's sample grid. The base is cut to that window (its samples unchanged); the
// monitor, if its sampling differs, is resampled with the band-limited Kaiser-sinc of
// resample.h (passband 0.8 of the coarser Nyquist), and a base finer than the monitor is
// low-passed to the same band. Returns the pair and appends a line per
// change to `notes`. InputError (naming base_name and monitor_name) when the times do not
// overlap by at least 2 samples.
std::pair<Section, Section> common_time_axis(const Section& base, const Section& monitor, const std::string& base_name,
                                             const std::string& monitor_name, std::vector<std::string>* notes);

// Legal but odd content, one line each, e.g. "base.sgy: 12 of 201 traces are all zero: their
// time shift is undefined (NaN)". `name` labels the section in the messages.
std::vector<std::string> section_warnings(const Section& s, const std::string& name);

}  // namespace fourd::seismic
