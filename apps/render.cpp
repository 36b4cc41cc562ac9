// PNG figures with OpenCV; see render.h for the contract.
#include "apps/render.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <system_error>

#include "core/error.h"

namespace fourd::render {
namespace {

namespace fs = std::filesystem;

// ---- Style ---------------------------------------------------------------------------

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTickFontScale = 0.5;   // ~11 px cap height
constexpr double kLabelFontScale = 0.6;
constexpr double kTitleFontScale = 0.75;
constexpr int kTitleThickness = 2;
constexpr int kPad = 12;                 // outer margin
constexpr int kTickLength = 5;
constexpr int kTickGap = 4;              // tick end to tick label
constexpr int kLabelGap = 10;            // tick labels to axis label
constexpr int kColorbarGap = 30;         // data area to colour bar (room for the last x label)
constexpr int kColorbarWidth = 22;
constexpr int kMinTickSpacingY = 32;     // px between vertical-axis ticks, at least
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kGridGrey(225, 225, 225);
const cv::Vec3b kNanGrey(210, 210, 210);
constexpr int kMinAutoHeight = 250;
constexpr int kMaxAutoHeight = 700;
constexpr double kTimeSectionAspect = 0.6;  // height / width when the vertical axis is time
constexpr double kRobustPercentile = 0.995;

// ---- Text ----------------------------------------------------------------------------

struct TextSize {
  int width = 0, height = 0, baseline = 0;  // height above the baseline, baseline below it
};

TextSize measure(const std::string& s, double scale, int thickness = 1) {
  if (s.empty()) return {};
  int baseline = 0;
  const cv::Size sz = cv::getTextSize(s, kFont, scale, thickness, &baseline);
  return {sz.width, sz.height, baseline};
}

enum class HAlign { left, center, right };
enum class VAlign { top, middle, bottom };

// Draws s so that `anchor` is at the given side of its bounding box (cap height, the
// descenders are below the box). Anti-aliased.
void put_text(cv::Mat& img, const std::string& s, cv::Point anchor, double scale,
              HAlign h, VAlign v, int thickness = 1) {
  if (s.empty()) return;
  const TextSize t = measure(s, scale, thickness);
  int x = anchor.x;
  if (h == HAlign::center) x -= t.width / 2;
  if (h == HAlign::right) x -= t.width;
  int y = anchor.y;  // baseline
  if (v == VAlign::top) y += t.height;
  if (v == VAlign::middle) y += t.height / 2;
  cv::putText(img, s, {x, y}, kFont, scale, kBlack, thickness, cv::LINE_AA);
}

// Text turned 90 degrees counter-clockwise (reads bottom to top), centred on `centre`.
// Drawn black on white, then blended with min() so it does not blank what is beneath.
void put_text_vertical(cv::Mat& img, const std::string& s, cv::Point centre, double scale) {
  if (s.empty()) return;
  const TextSize t = measure(s, scale);
  cv::Mat horizontal(t.height + t.baseline + 4, t.width + 4, CV_8UC3, kWhite);
  cv::putText(horizontal, s, {2, 2 + t.height}, kFont, scale, kBlack, 1, cv::LINE_AA);
  cv::Mat vertical;
  cv::rotate(horizontal, vertical, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Rect target(centre.x - vertical.cols / 2, centre.y - vertical.rows / 2, vertical.cols,
                  vertical.rows);
  const cv::Rect clipped = target & cv::Rect(0, 0, img.cols, img.rows);
  if (clipped.empty()) return;
  cv::Mat src = vertical(cv::Rect(clipped.x - target.x, clipped.y - target.y, clipped.width,
                                  clipped.height));
  cv::Mat dst = img(clipped);
  cv::min(dst, src, dst);
}

// ---- Ticks ---------------------------------------------------------------------------

// Smallest 1, 2, 5 x 10^n not below `raw` (raw > 0).
double nice_step_at_least(double raw) {
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * decade >= raw * (1 - 1e-9)) return m * decade;
  }
  return 10.0 * decade;
}

double next_nice_step(double step) { return nice_step_at_least(step * 1.0001); }

// A range narrower than 1e-9 of its magnitude (a constant curve or field up to rounding) widened
// to +/- 5 % of its centre (or +/- 0.5 about 0): tick steps then stay far above the doubles'
// resolution at that magnitude.
void widen_if_flat(double& lo, double& hi) {
  const double scale = std::max(std::abs(lo), std::abs(hi));
  if (hi - lo > 1e-9 * scale) return;
  const double centre = 0.5 * (lo + hi);
  const double half = centre != 0 ? 0.05 * std::abs(centre) : 0.5;
  lo = centre - half;
  hi = centre + half;
}

std::vector<double> ticks_with_step(double lo, double hi, double step) {
  std::vector<double> ticks;
  const double eps = 1e-9 * step;
  const double first = std::ceil((lo - eps) / step);
  const double last = std::floor((hi + eps) / step);
  // Guard: a step below the doubles' resolution of lo and hi would never advance n (callers
  // widen flat ranges first, widen_if_flat); more than 1e4 ticks is never what an axis wants.
  if (!(last - first < 1e4)) return ticks;
  const long count = static_cast<long>(last - first) + 1;
  for (long i = 0; i < count; ++i) {  // an integer count: first + i may not advance a double
    const double v = (first + static_cast<double>(i)) * step;
    ticks.push_back(std::abs(v) < eps ? 0.0 : v);
  }
  return ticks;
}

// Label text with as many decimals as the step needs ("0.25", "1500", "0").
std::string tick_label(double v, double step) {
  const double magnitude = std::max(std::abs(v), step);
  if (magnitude >= 1e6 || step < 1e-4) return fmt::format("{:.3g}", v);
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s.find_first_not_of("-0.") == std::string::npos) s = "0";  // no "-0.0"
  return s;
}

struct Axis {
  double lo = 0, hi = 1;  // value at the start and the end of the pixel span
  std::vector<double> ticks;
  std::vector<std::string> labels;
  double step = 1;
};

// Ticks for a horizontal axis of `pixels` px: the smallest nice step whose labels do not
// touch each other.
Axis horizontal_axis(double lo, double hi, int pixels) {
  Axis axis{lo, hi, {}, {}, 1};
  const double range = std::abs(hi - lo);
  double step = nice_step_at_least(range / std::max(2, pixels / 70));
  for (int attempt = 0; attempt < 20; ++attempt, step = next_nice_step(step)) {
    axis.ticks = ticks_with_step(std::min(lo, hi), std::max(lo, hi), step);
    axis.labels.clear();
    int widest = 0;
    for (double v : axis.ticks) {
      axis.labels.push_back(tick_label(v, step));
      widest = std::max(widest, measure(axis.labels.back(), kTickFontScale).width);
    }
    const double spacing_px = step / range * pixels;
    if (spacing_px >= widest + 16) break;
  }
  axis.step = step;
  return axis;
}

Axis vertical_axis(double lo, double hi, int pixels) {
  Axis axis{lo, hi, {}, {}, 1};
  const double range = std::abs(hi - lo);
  const int max_count = std::max(2, pixels / kMinTickSpacingY + 1);
  axis.step = nice_step_at_least(range / max_count);
  while (ticks_with_step(std::min(lo, hi), std::max(lo, hi), axis.step).size() >
         static_cast<std::size_t>(max_count)) {
    axis.step = next_nice_step(axis.step);
  }
  axis.ticks = ticks_with_step(std::min(lo, hi), std::max(lo, hi), axis.step);
  for (double v : axis.ticks) axis.labels.push_back(tick_label(v, axis.step));
  return axis;
}

int widest_label(const Axis& axis) {
  int w = 0;
  for (const auto& s : axis.labels) w = std::max(w, measure(s, kTickFontScale).width);
  return w;
}

// Pixel coordinate of value v on an axis spanning [start, start + pixels) from axis.lo to
// axis.hi; pixel edges are at integers, so the centre of pixel p is p + 0.5.
int to_pixel(const Axis& axis, double v, int start, int pixels) {
  const double frac = (v - axis.lo) / (axis.hi - axis.lo);
  const int p = start + static_cast<int>(std::floor(frac * pixels));
  return std::clamp(p, start, start + pixels - 1);
}

// Frame, ticks, tick labels and axis labels around the data rectangle.
void draw_axes(cv::Mat& img, const cv::Rect& data, const Axis& x_axis, const Axis& y_axis,
               const std::string& x_label, const std::string& y_label, int y_label_centre_x) {
  cv::rectangle(img, {data.x - 1, data.y - 1}, {data.x + data.width, data.y + data.height},
                kBlack, 1, cv::LINE_8);
  const int x_tick_top = data.y + data.height;
  for (std::size_t n = 0; n < x_axis.ticks.size(); ++n) {
    const int px = to_pixel(x_axis, x_axis.ticks[n], data.x, data.width);
    cv::line(img, {px, x_tick_top}, {px, x_tick_top + kTickLength}, kBlack, 1, cv::LINE_8);
    put_text(img, x_axis.labels[n], {px, x_tick_top + kTickLength + kTickGap}, kTickFontScale,
             HAlign::center, VAlign::top);
  }
  const int y_tick_right = data.x - 1;
  for (std::size_t n = 0; n < y_axis.ticks.size(); ++n) {
    const int py = to_pixel(y_axis, y_axis.ticks[n], data.y, data.height);
    cv::line(img, {y_tick_right - kTickLength, py}, {y_tick_right, py}, kBlack, 1, cv::LINE_8);
    put_text(img, y_axis.labels[n], {y_tick_right - kTickLength - kTickGap, py},
             kTickFontScale, HAlign::right, VAlign::middle);
  }
  const int tick_label_height = measure("0", kTickFontScale).height;
  put_text(img, x_label,
           {data.x + data.width / 2,
            x_tick_top + kTickLength + kTickGap + tick_label_height + kLabelGap},
           kLabelFontScale, HAlign::center, VAlign::top);
  put_text_vertical(img, y_label, {y_label_centre_x, data.y + data.height / 2},
                    kLabelFontScale);
}

// Pixels needed left of the data area for y tick labels and the rotated y label.
int left_margin(const Axis& y_axis, const std::string& y_label) {
  const TextSize label = measure(y_label, kLabelFontScale);
  return kPad + (label.height + label.baseline) + kLabelGap + widest_label(y_axis) + kTickGap +
         kTickLength + 1;
}

int bottom_margin(const std::string& x_label) {
  const TextSize tick = measure("0", kTickFontScale);
  const TextSize label = measure(x_label, kLabelFontScale);
  return 1 + kTickLength + kTickGap + tick.height + tick.baseline + kLabelGap + label.height +
         label.baseline + kPad;
}

int top_margin(const std::string& title) {
  const TextSize t = measure(title, kTitleFontScale, kTitleThickness);
  // Room above the frame for half a tick label of the colour bar's top tick.
  return kPad + (title.empty() ? 0 : t.height + t.baseline + kPad) + 8;
}

void draw_title(cv::Mat& img, const std::string& title, const cv::Rect& data) {
  const TextSize t = measure(title, kTitleFontScale, kTitleThickness);
  int centre = data.x + data.width / 2;
  centre = std::clamp(centre, kPad + t.width / 2, std::max(kPad + t.width / 2,
                                                           img.cols - kPad - t.width / 2));
  put_text(img, title, {centre, kPad}, kTitleFontScale, HAlign::center, VAlign::top,
           kTitleThickness);
}

// ---- Colour maps ---------------------------------------------------------------------

enum class ColourMap { sequential, diverging, gray };

cv::Vec3b lerp(const cv::Vec3b& a, const cv::Vec3b& b, double f) {
  cv::Vec3b c;
  for (int ch = 0; ch < 3; ++ch) {
    c[ch] = cv::saturate_cast<uchar>(a[ch] + f * (b[ch] - a[ch]));
  }
  return c;
}

// OpenCV's viridis, 256 BGR entries (index 0 = low).
const std::vector<cv::Vec3b>& viridis_lut() {
  static const std::vector<cv::Vec3b> lut = [] {
    cv::Mat ramp(1, 256, CV_8UC1);
    for (int n = 0; n < 256; ++n) ramp.at<uchar>(0, n) = static_cast<uchar>(n);
    cv::Mat coloured;
    cv::applyColorMap(ramp, coloured, cv::COLORMAP_VIRIDIS);
    std::vector<cv::Vec3b> entries(256);
    for (int n = 0; n < 256; ++n) entries[n] = coloured.at<cv::Vec3b>(0, n);
    return entries;
  }();
  return lut;
}

// Blue - white - red after ColorBrewer RdBu (reversed), with pure white at the centre so
// that zero is white. Anchors in RGB, converted to BGR below.
cv::Vec3b diverging_colour(double t) {
  static constexpr std::array<std::array<int, 3>, 11> rgb{{{5, 48, 97},
                                                           {33, 102, 172},
                                                           {67, 147, 195},
                                                           {146, 197, 222},
                                                           {209, 229, 240},
                                                           {255, 255, 255},
                                                           {253, 219, 199},
                                                           {244, 165, 130},
                                                           {214, 96, 77},
                                                           {178, 24, 43},
                                                           {103, 0, 31}}};
  const double pos = t * (rgb.size() - 1);
  const int n = std::clamp(static_cast<int>(std::floor(pos)), 0, static_cast<int>(rgb.size()) - 2);
  const auto bgr = [](const std::array<int, 3>& c) {
    return cv::Vec3b(static_cast<uchar>(c[2]), static_cast<uchar>(c[1]),
                     static_cast<uchar>(c[0]));
  };
  return lerp(bgr(rgb[n]), bgr(rgb[n + 1]), pos - n);
}

// t in [0, 1] (clamped) to BGR.
cv::Vec3b colour_at(ColourMap map, double t) {
  t = std::clamp(t, 0.0, 1.0);
  switch (map) {
    case ColourMap::diverging:
      return diverging_colour(t);
    case ColourMap::gray: {
      const auto g = cv::saturate_cast<uchar>(255.0 * (1.0 - t));  // positive black
      return {g, g, g};
    }
    case ColourMap::sequential:
    default: {
      const auto& lut = viridis_lut();
      const double pos = t * 255.0;
      const int n = std::min(static_cast<int>(std::floor(pos)), 254);
      return lerp(lut[n], lut[n + 1], pos - n);
    }
  }
}

// ---- Limits and resampling -----------------------------------------------------------

struct Limits {
  double lo = 0, hi = 1;
};

// The limit options of ImageOptions and MeshImageOptions.
struct LimitOptions {
  double value_scale = 1.0;
  std::optional<double> vmin, vmax;
};

template <typename T>
Limits colour_limits(const std::vector<T>& data, ColourMap map, const LimitOptions& opt) {
  std::vector<double> finite;
  finite.reserve(data.size());
  for (T v : data) {
    const double scaled = static_cast<double>(v) * opt.value_scale;
    if (std::isfinite(scaled)) finite.push_back(scaled);
  }
  if (map == ColourMap::sequential) {
    Limits lim{0, 1};
    if (!finite.empty()) {
      const auto [mn, mx] = std::minmax_element(finite.begin(), finite.end());
      lim = {*mn, *mx};
    }
    if (opt.vmin) lim.lo = *opt.vmin;
    if (opt.vmax) lim.hi = *opt.vmax;
    if (lim.hi < lim.lo) std::swap(lim.lo, lim.hi);
    widen_if_flat(lim.lo, lim.hi);  // constant field (to rounding): widen around it
    return lim;
  }
  double half_range = 0;
  if (opt.vmin || opt.vmax) {
    half_range = std::max(opt.vmin ? std::abs(*opt.vmin) : 0.0,
                          opt.vmax ? std::abs(*opt.vmax) : 0.0);
  } else if (!finite.empty()) {
    for (double& v : finite) v = std::abs(v);
    const auto rank = static_cast<std::ptrdiff_t>(
        std::floor(kRobustPercentile * static_cast<double>(finite.size() - 1)));
    std::nth_element(finite.begin(), finite.begin() + rank, finite.end());
    half_range = finite[rank];
    if (half_range == 0) half_range = *std::max_element(finite.begin(), finite.end());
  }
  if (!(half_range > 0)) half_range = 1;
  return {-half_range, half_range};
}

// For output pixel p of n_pixels over n_cells: the cells [first, last) it shows. Nearest
// cell when magnifying; every cell it covers when reducing (area averaging).
std::pair<int, int> covered_cells(int p, int n_pixels, int n_cells) {
  if (n_cells <= n_pixels) {
    const int cell = std::min(
        static_cast<int>((p + 0.5) * n_cells / static_cast<double>(n_pixels)), n_cells - 1);
    return {cell, cell + 1};
  }
  const auto first = static_cast<int>(static_cast<long long>(p) * n_cells / n_pixels);
  const auto last = static_cast<int>(static_cast<long long>(p + 1) * n_cells / n_pixels);
  return {first, std::max(last, first + 1)};
}

// Mean of the finite cells under each pixel, NaN where none is finite. Separable: sums
// and counts along x, then along z, which gives the exact mean over the covered block.
template <typename T>
std::vector<double> resample(const Field2D<T>& f, int width, int height) {
  const int nx = f.grid.nx, nz = f.grid.nz;
  std::vector<std::pair<int, int>> x_cells(width), z_cells(height);
  for (int p = 0; p < width; ++p) x_cells[p] = covered_cells(p, width, nx);
  for (int p = 0; p < height; ++p) z_cells[p] = covered_cells(p, height, nz);

  std::vector<double> row_sum(static_cast<std::size_t>(nz) * width, 0.0);
  std::vector<int> row_count(row_sum.size(), 0);
  for (int k = 0; k < nz; ++k) {
    for (int p = 0; p < width; ++p) {
      double sum = 0;
      int count = 0;
      for (int i = x_cells[p].first; i < x_cells[p].second; ++i) {
        const double v = static_cast<double>(f(k, i));
        if (std::isfinite(v)) {
          sum += v;
          ++count;
        }
      }
      row_sum[static_cast<std::size_t>(k) * width + p] = sum;
      row_count[static_cast<std::size_t>(k) * width + p] = count;
    }
  }
  std::vector<double> out(static_cast<std::size_t>(width) * height);
  for (int q = 0; q < height; ++q) {
    for (int p = 0; p < width; ++p) {
      double sum = 0;
      int count = 0;
      for (int k = z_cells[q].first; k < z_cells[q].second; ++k) {
        sum += row_sum[static_cast<std::size_t>(k) * width + p];
        count += row_count[static_cast<std::size_t>(k) * width + p];
      }
      out[static_cast<std::size_t>(q) * width + p] =
          count > 0 ? sum / count : std::numeric_limits<double>::quiet_NaN();
    }
  }
  return out;
}

// ---- Output --------------------------------------------------------------------------

void write_png(const std::string& path, const cv::Mat& img) {
  const fs::path target(path);
  const fs::path dir = target.parent_path();
  std::error_code ec;
  if (!dir.empty() && !fs::is_directory(dir, ec)) {
    throw InputError(fmt::format(
        "cannot write figure {}: directory {} does not exist; create it or choose another "
        "output path",
        path, dir.string()));
  }
  const std::string tmp = path + ".tmp.png";
  bool written = false;
  std::string detail;
  try {
    written = cv::imwrite(tmp, img);
  } catch (const cv::Exception& e) {
    detail = std::string(": ") + e.what();
  }
  if (!written) {
    fs::remove(tmp, ec);
    throw InputError(fmt::format(
        "cannot write figure {}: writing {} failed{}; check that the directory is writable "
        "and the disk is not full",
        path, tmp, detail));
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(fmt::format("cannot write figure {}: renaming {} to it failed ({})", path,
                                 tmp, ec.message()));
  }
}

// ---- Colour bar ----------------------------------------------------------------------

// Pixels right of the data area for the colour bar, its tick labels and its label.
int colour_bar_margin(const Axis& bar_axis, const std::string& label) {
  const TextSize t = measure(label, kLabelFontScale);
  return kColorbarGap + kColorbarWidth + 2 + kTickLength + kTickGap + widest_label(bar_axis) +
         kLabelGap + t.height + t.baseline + kPad;
}

// Colour bar right of `data`, as tall as it, one row per data row, high values at the top;
// its label is centred in the image's last kPad + label-height columns.
void draw_colour_bar(cv::Mat& img, const cv::Rect& data, ColourMap map, const Axis& bar_axis,
                     const std::string& label) {
  const TextSize bar_label = measure(label, kLabelFontScale);
  const cv::Rect bar(data.x + data.width + kColorbarGap, data.y, kColorbarWidth, data.height);
  for (int q = 0; q < bar.height; ++q) {
    const cv::Vec3b c = colour_at(map, 1.0 - (q + 0.5) / bar.height);
    auto* row = img.ptr<cv::Vec3b>(bar.y + q) + bar.x;
    for (int p = 0; p < bar.width; ++p) row[p] = c;
  }
  cv::rectangle(img, {bar.x - 1, bar.y - 1}, {bar.x + bar.width, bar.y + bar.height}, kBlack, 1,
                cv::LINE_8);
  const int bar_tick_left = bar.x + bar.width;
  for (std::size_t n = 0; n < bar_axis.ticks.size(); ++n) {
    const int py = to_pixel(bar_axis, bar_axis.ticks[n], bar.y, bar.height);
    cv::line(img, {bar_tick_left, py}, {bar_tick_left + kTickLength, py}, kBlack, 1, cv::LINE_8);
    put_text(img, bar_axis.labels[n], {bar_tick_left + kTickLength + kTickGap, py},
             kTickFontScale, HAlign::left, VAlign::middle);
  }
  put_text_vertical(img, label,
                    {img.cols - kPad - (bar_label.height + bar_label.baseline) / 2,
                     bar.y + bar.height / 2},
                    kLabelFontScale);
}

// ---- Images --------------------------------------------------------------------------

// Wiggle traces of s over the data rectangle (axes in plotted units: x * x_scale, t * y_scale).
void draw_wiggles(cv::Mat& img, const cv::Rect& data, const Section& s, int every, double x_scale, double y_scale,
                  double x_lo, double x_hi, double z_lo, double z_hi) {
  const Grid2D& g = s.grid;
  if (g.nx < 1 || g.nz < 2 || s.data.size() != g.size()) return;
  const double px_per_trace = data.width * std::abs(g.dx * x_scale) / (x_hi - x_lo);
  const int step = every > 0 ? every : std::max(1, static_cast<int>(std::lround(data.width / 40.0 / std::max(px_per_trace, 1e-9))));
  std::vector<float> mag;
  for (float v : s.data)
    if (std::isfinite(v)) mag.push_back(std::abs(v));
  if (mag.empty()) return;
  std::nth_element(mag.begin(), mag.begin() + static_cast<long>(0.995 * (mag.size() - 1)), mag.end());
  double a995 = mag[static_cast<std::size_t>(0.995 * (mag.size() - 1))];
  if (!(a995 > 0)) a995 = *std::max_element(mag.begin(), mag.end());  // sparse spikes: the largest
  if (!(a995 > 0)) return;
  const double swing = 0.9 * step * px_per_trace / a995;  // pixels per amplitude unit
  cv::Mat area = img(data);
  constexpr int kShift = 4;
  const double sub = 1 << kShift;
  for (int j = 0; j < g.nx; j += step) {
    const double px0 = (g.x(j) * x_scale - x_lo) / (x_hi - x_lo) * data.width - 0.5;
    std::vector<cv::Point> line;
    for (int i = 0; i < g.nz; ++i) {
      const double v = s(i, j);
      if (!std::isfinite(v)) continue;
      const double py = (g.z(i) * y_scale - z_lo) / (z_hi - z_lo) * data.height - 0.5;
      line.emplace_back(static_cast<int>(std::lround((px0 + v * swing) * sub)), static_cast<int>(std::lround(py * sub)));
    }
    if (line.size() >= 2) cv::polylines(area, line, false, cv::Scalar(40, 40, 40), 1, cv::LINE_AA, kShift);
  }
}

template <typename T>
void image_png(const std::string& path, const Field2D<T>& f, const ImageOptions& opt) {
  const Grid2D& g = f.grid;
  if (g.nx <= 0 || g.nz <= 0 || f.data.empty()) {
    throw InputError(fmt::format(
        "cannot plot {}: the field is empty (nx = {}, nz = {}, {} values); plot a field with "
        "at least one cell",
        path, g.nx, g.nz, f.data.size()));
  }
  if (f.data.size() != g.size()) {
    throw InputError(fmt::format(
        "cannot plot {}: the field has {} values but its grid {} x {} (nz x nx) needs {}", path,
        f.data.size(), g.nz, g.nx, g.size()));
  }
  if (!(g.dx > 0) || !(g.dz > 0)) {
    throw InputError(fmt::format(
        "cannot plot {}: grid spacing dx = {}, dz = {}; both must be positive", path, g.dx,
        g.dz));
  }
  if (opt.plot_width < 16 || opt.plot_height < 0 || (opt.plot_height > 0 && opt.plot_height < 16)) {
    throw InputError(fmt::format(
        "cannot plot {}: plot_width = {}, plot_height = {}; use at least 16 px (plot_height 0 "
        "chooses it from the aspect ratio)",
        path, opt.plot_width, opt.plot_height));
  }
  const bool is_time = g.vertical == VerticalAxis::time;
  const double y_scale = opt.y_scale != 0 ? opt.y_scale : (is_time ? 1.0 : 1e-3);
  std::string y_label = opt.y_label;
  if (y_label.empty()) {
    const char* name = is_time ? "t" : "z";
    if (is_time && y_scale == 1.0) y_label = "t (s)";
    else if (is_time && y_scale == 1e3) y_label = "t (ms)";
    else if (!is_time && y_scale == 1e-3) y_label = "z (km)";
    else if (!is_time && y_scale == 1.0) y_label = "z (m)";
    else y_label = name;
  }

  const double x_lo = (g.x0 - 0.5 * g.dx) * opt.x_scale;
  const double x_hi = (g.x0 + (g.nx - 0.5) * g.dx) * opt.x_scale;
  const double z_lo = (g.z0 - 0.5 * g.dz) * y_scale;
  const double z_hi = (g.z0 + (g.nz - 0.5) * g.dz) * y_scale;

  const int width = opt.plot_width;
  int height = opt.plot_height;
  if (height == 0) {
    const double aspect = is_time ? kTimeSectionAspect : (g.nz * g.dz) / (g.nx * g.dx);
    height = std::clamp(static_cast<int>(std::lround(aspect * width)), kMinAutoHeight,
                        kMaxAutoHeight);
  }

  const ColourMap map = opt.seismic_gray ? ColourMap::gray
                        : opt.diverging  ? ColourMap::diverging
                                         : ColourMap::sequential;
  const Limits lim =
      colour_limits(f.data, map, LimitOptions{opt.value_scale, opt.vmin, opt.vmax});

  const Axis x_axis = horizontal_axis(x_lo, x_hi, width);
  const Axis y_axis = vertical_axis(z_lo, z_hi, height);
  Axis bar_axis = vertical_axis(lim.hi, lim.lo, height);  // top = high

  const int left = left_margin(y_axis, y_label);
  const int top = top_margin(opt.title);
  const int right = colour_bar_margin(bar_axis, opt.colorbar_label);
  const int bottom = bottom_margin(opt.x_label);
  cv::Mat img(top + height + bottom, left + width + right, CV_8UC3, kWhite);
  const cv::Rect data(left, top, width, height);

  // Data pixels.
  const std::vector<double> values = resample(f, width, height);
  const double span = lim.hi - lim.lo;
  for (int q = 0; q < height; ++q) {
    auto* row = img.ptr<cv::Vec3b>(top + q) + left;
    for (int p = 0; p < width; ++p) {
      const double v = values[static_cast<std::size_t>(q) * width + p] * opt.value_scale;
      row[p] = std::isfinite(v) ? colour_at(map, (v - lim.lo) / span) : kNanGrey;
    }
  }
  if (opt.wiggle) draw_wiggles(img, data, *opt.wiggle, opt.wiggle_every, opt.x_scale, y_scale, x_lo, x_hi, z_lo, z_hi);
  draw_axes(img, data, x_axis, y_axis, opt.x_label, y_label,
            kPad + (measure(y_label, kLabelFontScale).height +
                    measure(y_label, kLabelFontScale).baseline) / 2);

  draw_colour_bar(img, data, map, bar_axis, opt.colorbar_label);
  draw_title(img, opt.title, data);
  write_png(path, img);
}

// Distinct line colours (matplotlib "tab10"), BGR.
const std::array<cv::Scalar, 10> kLineColours{{{180, 119, 31},
                                               {14, 127, 255},
                                               {44, 160, 44},
                                               {40, 39, 214},
                                               {189, 103, 148},
                                               {75, 86, 140},
                                               {194, 119, 227},
                                               {127, 127, 127},
                                               {34, 189, 188},
                                               {207, 190, 23}}};

// ---- Meshes --------------------------------------------------------------------------

const cv::Scalar kEdgeGrey(70, 70, 70);
constexpr int kSubpixelShift = 4;           // fractional bits of polygon and line vertices
constexpr int kSwatchWidth = 22, kSwatchHeight = 14, kLegendRow = 22, kSwatchGap = 8;
constexpr int kArrowCaptionHeight = 22;     // extra bottom margin for the arrow caption
constexpr double kArrowTipFraction = 0.3;   // arrow head length / arrow length

// Colour of category n: matplotlib "tab10" for the first ten (distinct and colour-blind
// tolerable), then hues spaced by the golden angle (each new hue falls in the widest gap).
cv::Vec3b category_colour(std::size_t n) {
  if (n < kLineColours.size()) {
    const cv::Scalar& c = kLineColours[n];
    return {static_cast<uchar>(c[0]), static_cast<uchar>(c[1]), static_cast<uchar>(c[2])};
  }
  const double hue = std::fmod(static_cast<double>(n) * 0.6180339887498949, 1.0);  // [0, 1)
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue * 180.0, 190, n % 2 == 0 ? 215 : 175));
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr.at<cv::Vec3b>(0, 0);
}

int legend_margin(const std::vector<std::string>& names, const std::string& heading) {
  int widest = 0;
  for (const auto& name : names) widest = std::max(widest, measure(name, kTickFontScale).width);
  const int rows = kSwatchWidth + kSwatchGap + widest;
  return kColorbarGap + std::max(rows, measure(heading, kLabelFontScale).width) + kPad;
}

int legend_height(std::size_t n_names, const std::string& heading) {
  return (heading.empty() ? 0 : kLegendRow) + static_cast<int>(n_names) * kLegendRow;
}

// Swatches with their names, top-aligned with the data area, right of it.
void draw_legend(cv::Mat& img, const cv::Rect& data, const std::vector<std::string>& names,
                 const std::string& heading, const std::vector<std::array<unsigned char, 3>>& colours = {}) {
  const int x = data.x + data.width + kColorbarGap;
  int y = data.y;
  if (!heading.empty()) {
    put_text(img, heading, {x, y}, kLabelFontScale, HAlign::left, VAlign::top);
    y += kLegendRow;
  }
  for (std::size_t n = 0; n < names.size(); ++n, y += kLegendRow) {
    const cv::Vec3b c = n < colours.size() ? cv::Vec3b(colours[n][2], colours[n][1], colours[n][0]) : category_colour(n);
    cv::rectangle(img, cv::Rect(x, y, kSwatchWidth, kSwatchHeight), cv::Scalar(c[0], c[1], c[2]),
                  cv::FILLED);
    cv::rectangle(img, {x - 1, y - 1}, {x + kSwatchWidth, y + kSwatchHeight}, kBlack, 1,
                  cv::LINE_8);
    put_text(img, names[n], {x + kSwatchWidth + kSwatchGap, y + kSwatchHeight / 2},
             kTickFontScale, HAlign::left, VAlign::middle);
  }
}

void check_mesh_input(const std::string& path, const geomech::TriMesh& mesh,
                      const std::vector<double>& cell_values, const MeshImageOptions& opt) {
  if (mesh.nodes.empty() || mesh.triangles.empty()) {
    throw InputError(fmt::format(
        "cannot plot {}: the mesh is empty ({} nodes, {} triangles); plot a mesh with at least "
        "one triangle",
        path, mesh.nodes.size(), mesh.triangles.size()));
  }
  if (cell_values.size() != mesh.triangles.size()) {
    throw InputError(fmt::format(
        "cannot plot {}: {} cell values for a mesh of {} triangles; give one value per "
        "triangle",
        path, cell_values.size(), mesh.triangles.size()));
  }
  for (std::size_t n = 0; n < mesh.nodes.size(); ++n) {
    if (!std::isfinite(mesh.nodes[n][0]) || !std::isfinite(mesh.nodes[n][1])) {
      throw InputError(fmt::format("cannot plot {}: node {} is at ({}, {}); coordinates must "
                                   "be finite",
                                   path, n, mesh.nodes[n][0], mesh.nodes[n][1]));
    }
  }
  const auto n_nodes = static_cast<long long>(mesh.nodes.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int node : mesh.triangles[t]) {
      if (node < 0 || node >= n_nodes) {
        throw InputError(fmt::format(
            "cannot plot {}: triangle {} refers to node {}; the mesh has nodes 0 .. {}", path,
            t, node, n_nodes - 1));
      }
    }
  }
  if (!opt.category_names.empty()) {
    const double n_categories = static_cast<double>(opt.category_names.size());
    for (std::size_t t = 0; t < cell_values.size(); ++t) {
      const double v = cell_values[t];
      if (std::isfinite(v) && (v != std::floor(v) || v < 0 || v >= n_categories)) {
        throw InputError(fmt::format(
            "cannot plot {}: triangle {} has category value {}; with {} category names the "
            "values must be integers 0 .. {}",
            path, t, v, opt.category_names.size(), opt.category_names.size() - 1));
      }
    }
  }
  for (std::size_t n = 0; n < opt.arrows.size(); ++n) {
    const auto& a = opt.arrows[n];
    if (!std::isfinite(a[0]) || !std::isfinite(a[1]) || !std::isfinite(a[2]) ||
        !std::isfinite(a[3])) {
      throw InputError(fmt::format(
          "cannot plot {}: arrow {} is (x, z, ax, az) = ({}, {}, {}, {}); all four must be "
          "finite",
          path, n, a[0], a[1], a[2], a[3]));
    }
  }
  if (opt.plot_width < 16 || opt.plot_height < 0 ||
      (opt.plot_height > 0 && opt.plot_height < 16)) {
    throw InputError(fmt::format(
        "cannot plot {}: plot_width = {}, plot_height = {}; use at least 16 px (plot_height 0 "
        "chooses it from the aspect ratio)",
        path, opt.plot_width, opt.plot_height));
  }
  if (!(opt.axis_scale > 0)) {
    throw InputError(fmt::format("cannot plot {}: axis_scale = {}; it must be positive", path,
                                 opt.axis_scale));
  }
}

void mesh_image(const std::string& path, const geomech::TriMesh& mesh,
                const std::vector<double>& cell_values, const MeshImageOptions& opt) {
  check_mesh_input(path, mesh, cell_values, opt);
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  double z_min = x_min, z_max = -x_min;
  for (const auto& node : mesh.nodes) {
    x_min = std::min(x_min, node[0]);
    x_max = std::max(x_max, node[0]);
    z_min = std::min(z_min, node[1]);
    z_max = std::max(z_max, node[1]);
  }
  if (!(x_max > x_min) || !(z_max > z_min)) {
    throw InputError(fmt::format(
        "cannot plot {}: the mesh spans x = {} .. {} m, z = {} .. {} m; it needs a positive "
        "width and depth",
        path, x_min, x_max, z_min, z_max));
  }
  if (opt.window) {
    const auto& w = *opt.window;
    if (!(w[1] > w[0]) || !(w[3] > w[2]) || !std::isfinite(w[0] + w[1] + w[2] + w[3]))
      throw InputError(fmt::format("cannot plot {}: window x = {} .. {} m, z = {} .. {} m must be finite with positive "
                                   "width and depth", path, w[0], w[1], w[2], w[3]));
    x_min = w[0], x_max = w[1], z_min = w[2], z_max = w[3];
  }
  const double scale = opt.axis_scale;
  const int width = opt.plot_width;
  int height = opt.plot_height;
  if (height == 0) {
    const double aspect = (z_max - z_min) / (x_max - x_min);
    height = std::clamp(static_cast<int>(std::lround(aspect * width)), kMinAutoHeight,
                        kMaxAutoHeight);
  }
  const Axis x_axis = horizontal_axis(x_min * scale, x_max * scale, width);
  const Axis y_axis = vertical_axis(z_min * scale, z_max * scale, height);

  const bool categorical = !opt.category_names.empty();
  const ColourMap map = opt.diverging ? ColourMap::diverging : ColourMap::sequential;
  const Limits lim = categorical ? Limits{}
                                 : colour_limits(cell_values, map,
                                                 LimitOptions{opt.value_scale, opt.vmin, opt.vmax});
  const Axis bar_axis = vertical_axis(lim.hi, lim.lo, height);  // top = high

  const int left = left_margin(y_axis, opt.y_label);
  const int top = top_margin(opt.title);
  const int right = categorical ? legend_margin(opt.category_names, opt.colorbar_label)
                                : colour_bar_margin(bar_axis, opt.colorbar_label);
  const int x_label_bottom = bottom_margin(opt.x_label);
  const int bottom = x_label_bottom + (opt.arrows.empty() ? 0 : kArrowCaptionHeight);
  int rows = top + height + bottom;
  if (categorical) {
    rows = std::max(rows, top + legend_height(opt.category_names.size(), opt.colorbar_label) +
                              kPad);
  }
  cv::Mat img(rows, left + width + right, CV_8UC3, kWhite);
  const cv::Rect data(left, top, width, height);
  cv::Mat area = img(data);  // drawing into it clips to the data area

  // Pixel p spans [p, p + 1) on the axis; OpenCV puts its centre at integer p.
  const double sub = 1 << kSubpixelShift;
  const auto to_image = [&](double x, double z) {
    const double px = (x * scale - x_axis.lo) / (x_axis.hi - x_axis.lo) * width - 0.5;
    const double py = (z * scale - y_axis.lo) / (y_axis.hi - y_axis.lo) * height - 0.5;
    return cv::Point(static_cast<int>(std::lround(px * sub)),
                     static_cast<int>(std::lround(py * sub)));
  };
  const double span = lim.hi - lim.lo;
  std::array<cv::Point, 3> corners;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const auto& node = mesh.nodes[static_cast<std::size_t>(mesh.triangles[t][k])];
      corners[k] = to_image(node[0], node[1]);
    }
    const double v = cell_values[t];
    cv::Vec3b c = kNanGrey;
    if (categorical && std::isfinite(v)) {
      const std::size_t cat = static_cast<std::size_t>(v);
      c = cat < opt.category_colours.size()
              ? cv::Vec3b(opt.category_colours[cat][2], opt.category_colours[cat][1], opt.category_colours[cat][0])
              : category_colour(cat);
    } else if (!categorical && std::isfinite(v * opt.value_scale)) {
      c = colour_at(map, (v * opt.value_scale - lim.lo) / span);
    }
    cv::fillConvexPoly(area, corners.data(), 3, cv::Scalar(c[0], c[1], c[2]), cv::LINE_8,
                       kSubpixelShift);
  }
  const bool edges = opt.draw_edges.value_or(mesh.triangles.size() < kMeshEdgesMaxTriangles);
  if (edges) {
    for (const auto& tri : mesh.triangles) {
      for (int k = 0; k < 3; ++k) {
        corners[k] = to_image(mesh.nodes[static_cast<std::size_t>(tri[k])][0],
                              mesh.nodes[static_cast<std::size_t>(tri[k])][1]);
      }
      cv::polylines(area, std::vector<cv::Point>(corners.begin(), corners.end()), true,
                    kEdgeGrey, 1, cv::LINE_AA, kSubpixelShift);
    }
  }

  for (const auto& sg : opt.segments)
    cv::line(area, to_image(sg.x0, sg.z0), to_image(sg.x1, sg.z1), cv::Scalar(sg.rgb[2], sg.rgb[1], sg.rgb[0]), 2, cv::LINE_AA,
             kSubpixelShift);

  // Arrows: the longest is kArrowLongestFraction of the plot width; (ax, az) keep their
  // direction on screen (az positive downward, as z).
  double longest = 0;
  for (const auto& a : opt.arrows) longest = std::max(longest, std::hypot(a[2], a[3]));
  const double longest_px = kArrowLongestFraction * width;
  if (longest > 0) {
    const double px_per_unit = longest_px / longest;
    for (const auto& a : opt.arrows) {
      const double length = std::hypot(a[2], a[3]);
      if (length == 0) continue;
      const cv::Point foot = to_image(a[0], a[1]);
      const cv::Point tip(foot.x + static_cast<int>(std::lround(a[2] * px_per_unit * sub)),
                          foot.y + static_cast<int>(std::lround(a[3] * px_per_unit * sub)));
      cv::arrowedLine(area, foot, tip, kBlack, 1, cv::LINE_AA, kSubpixelShift,
                      kArrowTipFraction);
    }
  }

  draw_axes(img, data, x_axis, y_axis, opt.x_label, opt.y_label,
            kPad + (measure(opt.y_label, kLabelFontScale).height +
                    measure(opt.y_label, kLabelFontScale).baseline) / 2);
  if (categorical) {
    draw_legend(img, data, opt.category_names, opt.colorbar_label, opt.category_colours);
  } else {
    draw_colour_bar(img, data, map, bar_axis, opt.colorbar_label);
  }
  if (!opt.arrows.empty()) {
    // Reference arrow of the longest arrow's length, under the x-axis label.
    const int y = top + height + x_label_bottom - kPad + kArrowCaptionHeight / 2;
    const int x0 = data.x;
    const int x1 = x0 + static_cast<int>(std::lround(longest_px));
    cv::arrowedLine(img, {x0, y}, {x1, y}, kBlack, 1, cv::LINE_AA, 0, kArrowTipFraction);
    const std::string caption =
        (opt.arrow_label.empty() ? std::string("arrows") : opt.arrow_label) +
        fmt::format(", longest arrow = {:.3g}", longest);
    put_text(img, caption, {x1 + kSwatchGap, y}, kTickFontScale, HAlign::left, VAlign::middle);
  }
  draw_title(img, opt.title, data);
  write_png(path, img);
}


}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int max_count) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || max_count < 2) {
    throw InputError(fmt::format(
        "nice_ticks: lo = {}, hi = {}, max_count = {}; need finite limits and max_count >= 2",
        lo, hi, max_count));
  }
  if (lo > hi) std::swap(lo, hi);
  if (lo == hi) return {lo};
  widen_if_flat(lo, hi);
  double step = nice_step_at_least((hi - lo) / max_count);
  while (ticks_with_step(lo, hi, step).size() > static_cast<std::size_t>(max_count)) {
    step = next_nice_step(step);
  }
  return ticks_with_step(lo, hi, step);
}

void field_png(const std::string& path, const Field& f, const ImageOptions& opt) {
  image_png(path, f, opt);
}

void section_png(const std::string& path, const Section& s, const ImageOptions& opt) {
  image_png(path, s, opt);
}

void mesh_png(const std::string& path, const geomech::TriMesh& mesh,
              const std::vector<double>& cell_values, const MeshImageOptions& opt) {
  mesh_image(path, mesh, cell_values, opt);
}

void curves_png(const std::string& path, const std::vector<Curve>& curves,
                const CurveOptions& opt) {
  if (opt.plot_width < 16 || opt.plot_height < 16) {
    throw InputError(fmt::format(
        "cannot plot {}: plot_width = {}, plot_height = {}; use at least 16 px", path,
        opt.plot_width, opt.plot_height));
  }
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  double y_min = x_min, y_max = -x_min;
  for (const Curve& c : curves) {
    if (c.x.size() != c.y.size()) {
      throw InputError(fmt::format(
          "cannot plot {}: curve \"{}\" has {} x values and {} y values; they must match", path,
          c.label, c.x.size(), c.y.size()));
    }
    for (std::size_t n = 0; n < c.x.size(); ++n) {
      const double x = c.x[n] * opt.x_scale, y = c.y[n];
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      x_min = std::min(x_min, x);
      x_max = std::max(x_max, x);
      y_min = std::min(y_min, y);
      y_max = std::max(y_max, y);
    }
  }
  if (!(x_max >= x_min)) {
    throw InputError(fmt::format(
        "cannot plot {}: the {} curve(s) have no finite (x, y) point; nothing to draw", path,
        curves.size()));
  }
  widen_if_flat(x_min, x_max);
  widen_if_flat(y_min, y_max);
  const double y_pad = 0.05 * (y_max - y_min);
  y_min -= y_pad;
  y_max += y_pad;

  const int width = opt.plot_width, height = opt.plot_height;
  const Axis x_axis = horizontal_axis(x_min, x_max, width);
  const Axis y_axis = opt.invert_y ? vertical_axis(y_min, y_max, height)
                                   : vertical_axis(y_max, y_min, height);
  const int left = left_margin(y_axis, opt.y_label);
  const int top = top_margin(opt.title);
  const int right = kPad + 20;  // room for the last x tick label
  const int bottom = bottom_margin(opt.x_label);
  cv::Mat img(top + height + bottom, left + width + right, CV_8UC3, kWhite);
  const cv::Rect data(left, top, width, height);

  for (double v : x_axis.ticks) {
    const int px = to_pixel(x_axis, v, data.x, data.width);
    cv::line(img, {px, data.y}, {px, data.y + data.height - 1}, kGridGrey, 1, cv::LINE_8);
  }
  for (double v : y_axis.ticks) {
    const int py = to_pixel(y_axis, v, data.y, data.height);
    cv::line(img, {data.x, py}, {data.x + data.width - 1, py}, kGridGrey, 1, cv::LINE_8);
  }

  // Lines, drawn into the data rectangle (which clips them) with 4 fractional bits.
  cv::Mat area = img(data);
  constexpr int kShift = 4;
  const double sub = 1 << kShift;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const cv::Scalar colour = kLineColours[c % kLineColours.size()];
    std::vector<cv::Point> run;
    const auto flush = [&] {
      if (run.size() >= 2) cv::polylines(area, run, false, colour, 2, cv::LINE_AA, kShift);
      if (run.size() == 1) cv::circle(area, run[0], 2 * static_cast<int>(sub), colour, -1,
                                      cv::LINE_AA, kShift);
      run.clear();
    };
    for (std::size_t n = 0; n < curves[c].x.size(); ++n) {
      const double x = curves[c].x[n] * opt.x_scale, y = curves[c].y[n];
      if (!std::isfinite(x) || !std::isfinite(y)) {
        flush();
        continue;
      }
      // Pixel p spans [p, p + 1) on the axis; OpenCV puts its centre at integer p.
      const double px = (x - x_axis.lo) / (x_axis.hi - x_axis.lo) * width - 0.5;
      const double py = (y - y_axis.lo) / (y_axis.hi - y_axis.lo) * height - 0.5;
      run.emplace_back(static_cast<int>(std::lround(px * sub)),
                       static_cast<int>(std::lround(py * sub)));
    }
    flush();
  }
  draw_axes(img, data, x_axis, y_axis, opt.x_label, opt.y_label,
            kPad + (measure(opt.y_label, kLabelFontScale).height +
                    measure(opt.y_label, kLabelFontScale).baseline) / 2);

  // Legend, inside the data area.
  int n_entries = 0, widest = 0;
  for (const Curve& c : curves) {
    if (c.label.empty()) continue;
    ++n_entries;
    widest = std::max(widest, measure(c.label, kTickFontScale).width);
  }
  if (n_entries > 0) {
    constexpr int kRow = 22, kSample = 28, kInner = 8;
    const int box_w = kInner * 3 + kSample + widest, box_h = kInner * 2 + kRow * n_entries - 6;
    // The corner (top right first) that hides the fewest drawn curve pixels.
    const int x_left = data.x + 10, x_right = data.x + data.width - box_w - 10;
    const int y_top = data.y + 10, y_bottom = data.y + data.height - box_h - 10;
    const std::array<cv::Point, 4> corners{
        {{x_right, y_top}, {x_left, y_top}, {x_right, y_bottom}, {x_left, y_bottom}}};
    cv::Rect box(corners[0].x, corners[0].y, box_w, box_h);
    long fewest = std::numeric_limits<long>::max();
    for (const cv::Point& corner : corners) {
      const cv::Rect candidate =
          cv::Rect(corner.x, corner.y, box_w, box_h) & cv::Rect(0, 0, img.cols, img.rows);
      long n_hidden = 0;
      for (int y = candidate.y; y < candidate.y + candidate.height; ++y) {
        for (int x = candidate.x; x < candidate.x + candidate.width; ++x) {
          const cv::Vec3b c = img.at<cv::Vec3b>(y, x);
          if (std::max({c[0], c[1], c[2]}) - std::min({c[0], c[1], c[2]}) > 40) ++n_hidden;
        }
      }
      if (n_hidden < fewest) {
        fewest = n_hidden;
        box = cv::Rect(corner.x, corner.y, box_w, box_h);
      }
    }
    cv::rectangle(img, box, kWhite, cv::FILLED);
    cv::rectangle(img, box, cv::Scalar(160, 160, 160), 1, cv::LINE_8);
    int row = 0;
    for (std::size_t c = 0; c < curves.size(); ++c) {
      if (curves[c].label.empty()) continue;
      const int cy = box.y + kInner + row * kRow + 8;
      cv::line(img, {box.x + kInner, cy}, {box.x + kInner + kSample, cy},
               kLineColours[c % kLineColours.size()], 2, cv::LINE_AA);
      put_text(img, curves[c].label, {box.x + 2 * kInner + kSample, cy}, kTickFontScale,
               HAlign::left, VAlign::middle);
      ++row;
    }
  }
  draw_title(img, opt.title, data);
  write_png(path, img);
}

void join_horizontally(const std::string& left, const std::string& right, const std::string& path) {
  cv::Mat a = cv::imread(left, cv::IMREAD_COLOR), b = cv::imread(right, cv::IMREAD_COLOR);
  if (a.empty() || b.empty()) throw InputError(fmt::format("{}: cannot read the panels {} and {} to join", path, left, right));
  if (a.rows != b.rows) cv::resize(b, b, cv::Size(std::max(1, b.cols * a.rows / b.rows), a.rows));
  cv::Mat both;
  cv::hconcat(a, b, both);
  write_png(path, both);
}

}  // namespace fourd::render
