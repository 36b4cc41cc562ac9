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
//    (ensemble) number (21), trace id 1, coordinate scalar (71), source X (73), group X (81)
//    and CDP X (181) in metres times the scalar's inverse, coordinate units 1 = length,
//    delay recording time t0 in ms (109), number of samples (115), sample interval in us (117),
//    inline 1 and crossline = trace number (189, 193);
//  - samples as big-endian IEEE float32.
// The coordinate scalar is negative (a divisor): -1000 (mm) unless a coordinate would overflow
// 32 bits, then -100, -10 or 1.
// Files are written to path + ".tmp" and renamed when complete (CONVENTIONS.md).
#include <string>
#include <vector>

#include "core/grid.h"

namespace fourd::seismic {

// s: vertical == time, dt a whole number of microseconds below 65.536 ms, at most 65535
// samples per trace; t0 a whole number of milliseconds. InputError naming the file otherwise,
// or when the file cannot be written.
void write_segy(const std::string& path, const Section& s);

// Reads a 2D SEG-Y (IBM or IEEE float) into a time section: x0 and dx from the scaled CDP X
// of the first two traces (dx = 1 for a single trace), t0 from the delay recording time,
// dt from the sample interval, units from FourD's textual header ("1" otherwise). Irregular
// trace spacing is an InputError (a Section's x axis is regular); errors name the file.
// Samples must be finite (an inf or NaN is an InputError naming the trace, sample and time),
// and the format code must agree with the data (IBM floats are normalised, IEEE words are not
// in about 1 of 16; segy.cpp states the test): a mismatch is refused naming the right code.
Section read_segy(const std::string& path);

// Legal but odd content, one line each, e.g. "base.sgy: 12 of 201 traces are all zero: their
// time shift is undefined (NaN)". `name` labels the section in the messages.
std::vector<std::string> section_warnings(const Section& s, const std::string& name);

}  // namespace fourd::seismic
