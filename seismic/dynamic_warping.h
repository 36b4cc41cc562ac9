#pragma once
// Dynamic warping of one trace pair (Hale 2013, "Dynamic warping of seismic images",
// Geophysics 78(2), S105-S115), the first part of issue 8: whole-sample lags.
//
// Shifts u[i] (samples) with monitor(i + u[i]) ~ base(i), i.e. u = (t_monitor - t_base) / dt,
// positive when the monitor arrives later (CONVENTIONS.md), minimise the summed alignment
// errors  e[i][l] = (base[i] - monitor[i + l])^2,  |l| <= max_lag,
// subject to a strain limit |u[i] - u[i-1]| <= 1 / b (b = strain_step >= 1: the lag may change
// by one sample only every b samples; Hale's eq. 7-9):
//   accumulation, forward in i:
//     d[i][l] = e[i][l] + min( d[i-1][l],
//                              d[i-b][l-1] + sum_{k=1}^{b-1} e[i-k][l],
//                              d[i-b][l+1] + sum_{k=1}^{b-1} e[i-k][l] ),
//     with d[i][l] = sum_{k<=i} e[k][l] for i < b (no lag change yet possible);
//   backtracking from the smallest d[n-1][l], choosing at each step the predecessor that gave
//   the minimum (ties: the unchanged lag), so the shifts cannot jump a cycle: they change by
//   at most one sample per b samples.
// Samples of the monitor outside the trace count as zero (the error there is base[i]^2).
// Cost O(n (2 max_lag + 1)) time and memory per trace.
#include <vector>

namespace fourd::seismic {

struct WarpOptions {
  int max_lag = 10;     // samples, >= 1
  int strain_step = 1;  // b >= 1: |du/di| <= 1/b
};

// Alignment errors e[i * n_lags + (l + max_lag)] for i < n, |l| <= max_lag.
std::vector<double> alignment_errors(const std::vector<float>& base, const std::vector<float>& monitor, int max_lag);

// Whole-sample shifts u[i] (samples), size n. Throws InputError for traces of different or
// zero length, max_lag < 1 or strain_step < 1.
std::vector<int> dynamic_warp(const std::vector<float>& base, const std::vector<float>& monitor,
                              const WarpOptions& options);

}  // namespace fourd::seismic
